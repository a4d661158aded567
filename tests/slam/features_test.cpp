// The SLAM's features: each feature's depth where its point is at the depth image's
// instant, when the depth was taken at another time than the grey image (Kinect v1).
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include <opencv2/core.hpp>

#include "features.hpp"

namespace vkloco::slam {
namespace {

camera::Intrinsics pinhole() {
  return {.model = camera::LensModel::pinhole, .width = 640, .height = 480, .fx = 525.0, .fy = 525.0, .cx = 319.5,
          .cy = 239.5};
}

// Squares of 16 px in pseudo-random greys: corners everywhere.
cv::Mat texture() {
  cv::Mat gray(480, 640, CV_8UC1);
  for (int v = 0; v < gray.rows; ++v) {
    for (int u = 0; u < gray.cols; ++u) {
      const unsigned cell = unsigned(u / 16) * 7919u + unsigned(v / 16) * 104729u;
      gray.at<std::uint8_t>(v, u) = std::uint8_t(40 + (cell * 2654435761u >> 24) % 180);
    }
  }
  return gray;
}

// The scene in the grey image's camera: a plane at z = 1 m left of the optical axis and
// one at 2 m right of it, so that a depth read at a pixel the camera turned away from is
// the other plane's near the step, and a tilted plane's elsewhere.
double scene_z(double x_over_z) { return x_over_z < 0.0 ? 1.0 : 2.0; }

// The depth image (z in the depth camera) after the camera moved by depth_T_gray.
cv::Mat depth_after(const Eigen::Isometry3d& depth_T_gray) {
  const camera::Intrinsics in = pinhole();
  const Eigen::Isometry3d gray_T_depth = depth_T_gray.inverse();
  cv::Mat depth(in.height, in.width, CV_32FC1);
  for (int v = 0; v < in.height; ++v) {
    for (int u = 0; u < in.width; ++u) {
      const Eigen::Vector3d ray((u - in.cx) / in.fx, (v - in.cy) / in.fy, 1.0);
      const Eigen::Vector3d dir = gray_T_depth.linear() * ray;
      std::optional<double> nearest;
      for (double z : {1.0, 2.0}) {
        const double s = (z - gray_T_depth.translation().z()) / dir.z();
        const Eigen::Vector3d p = dir * s + gray_T_depth.translation();
        if (scene_z(p.x() / p.z()) == z && (!nearest || s < *nearest)) nearest = s;
      }
      depth.at<float>(v, u) = float(*nearest);
    }
  }
  return depth;
}

struct DepthErrors {
  int checked = 0;
  int wrong = 0;  // off by more than 2 mm, or missing while in view
};

DepthErrors errors_of(const std::vector<Feature>& features) {
  DepthErrors e;
  for (const Feature& f : features) {
    // Features within 3 px of the step may see either plane.
    if (std::abs(f.xy.x() * 525.0) < 3.0) continue;
    ++e.checked;
    // The turn takes the right edge's last 24 px out of the depth's view: no depth there.
    if (f.depth_m == 0.0f && f.uv_px.x() > 640.0f - 24.0f - 8.0f) continue;
    if (!(std::abs(f.depth_m - scene_z(f.xy.x())) <= 0.002)) ++e.wrong;
  }
  return e;
}

TEST(FeatureExtractor, ReadsEachFeaturesDepthWhereItsPointIsAtTheDepthsInstant) {
  // 15 ms of a 170 deg/s turn (2.6 deg, 24 px) with 3 mm of head motion.
  Eigen::Isometry3d depth_T_gray = Eigen::Isometry3d::Identity();
  depth_T_gray.linear() = Eigen::AngleAxisd(2.6 * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  depth_T_gray.translation() = Eigen::Vector3d(0.003, 0.0, 0.001);
  const FeatureExtractor extractor(pinhole(), {});
  const cv::Mat gray = texture();
  const cv::Mat depth = depth_after(depth_T_gray);

  const DepthErrors moved = errors_of(extractor.extract(gray, depth, depth_T_gray));
  EXPECT_GT(moved.checked, 500);
  EXPECT_EQ(moved.wrong, 0);
  // Read at the grey image's own pixels, most depths are of the tilted view or of the
  // other plane: the test sees the difference.
  const DepthErrors still = errors_of(extractor.extract(gray, depth));
  EXPECT_GT(still.wrong, still.checked / 2);
}

}  // namespace
}  // namespace vkloco::slam
