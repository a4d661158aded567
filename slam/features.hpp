#pragma once
// ORB features of one frame with their depth and undistorted rays, and a grid over their
// undistorted pixels for the search by projection.

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>
#include <opencv2/features2d.hpp>

#include "vkloco/camera/camera_model.hpp"
#include "vkloco/slam/map.hpp"

namespace vkloco::slam {

// Scale between ORB pyramid levels; a feature of octave o is measured with a standard
// deviation of kOrbScaleFactor^o pixels.
inline constexpr double kOrbScaleFactor = 1.2;
inline constexpr int kOrbLevels = 8;

struct FeatureOptions {
  int max_features = 1000;
  double min_depth_m = 0.1;
  double max_depth_m = 6.0;
};

// ORB with the SLAM's fixed settings and a grid that spreads the features over the image:
// cv::ORB alone keeps the strongest corners, which cluster on a few textured objects and
// leave the rest of the room unseen.
class FeatureExtractor {
 public:
  FeatureExtractor(const camera::Intrinsics& camera, const FeatureOptions& options);

  // Features of `gray` (CV_8UC1) with the depth of `depth_m` (CV_32FC1, same size) at their
  // pixel, 0 where it is missing or outside the options' range. When the depth was taken
  // at another instant, `depth_T_gray` is the camera's motion from the grey image's
  // instant to the depth's: each feature's depth is read where its point is at the depth's
  // instant, and given as z in the grey image's camera.
  std::vector<Feature> extract(const cv::Mat& gray, const cv::Mat& depth_m,
                               const Eigen::Isometry3d& depth_T_gray = Eigen::Isometry3d::Identity()) const;

  const camera::CameraModel<double>& model() const { return model_; }

 private:
  camera::CameraModel<double> model_;
  FeatureOptions options_;
  cv::Ptr<cv::ORB> orb_;
  cv::Ptr<cv::ORB> orb_low_threshold_;
};

// Features binned by their undistorted pixel (fx x + cx, fy y + cy), for the candidates
// around a projected map point.
class FeatureGrid {
 public:
  FeatureGrid(const std::vector<Feature>& features, double fx, double fy, double cx, double cy);

  // Indices of the features whose undistorted pixel lies within radius_px of uv and whose
  // octave is in [min_octave, max_octave], in index order.
  void candidates(const Eigen::Vector2d& uv, double radius_px, int min_octave, int max_octave,
                  std::vector<int>& out) const;

 private:
  static constexpr double kCellPx = 16.0;
  const std::vector<Feature>* features_;
  double fx_, fy_, cx_, cy_;
  int min_cell_x_ = 0, min_cell_y_ = 0, cells_x_ = 0, cells_y_ = 0;
  std::vector<std::vector<int>> cells_;
};

// Hamming distance of two ORB descriptors (0..256).
int descriptor_distance(const Descriptor& a, const Descriptor& b);

}  // namespace vkloco::slam
