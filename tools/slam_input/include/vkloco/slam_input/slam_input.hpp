#pragma once
// RGB-D frames as the SLAM reads them (DESIGN.md, "SLAM"; tracker step 7): a grey image and
// depth in metres registered to it pixel for pixel, in the SLAM's camera. Registered data
// (TUM: one camera for depth and colour) pass as they are, distortion included, since the
// SLAM undistorts its features itself; a depth camera with a colour camera of its own (the
// Azure Kinect) is rectified into an undistorted pinhole of the colour camera
// (engine/mask). CPU only: `vkloco slam`, `vkloco bench slam` and the mission loop share it.

#include <cstddef>
#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "vkloco/camera/calibration.hpp"
#include "vkloco/camera/ray_table.hpp"
#include "vkloco/io/image.hpp"
#include "vkloco/io/sequence.hpp"
#include "vkloco/mask/undistort_color.hpp"
#include "vkloco/slam/slam.hpp"

namespace vkloco::slam_input {

enum class Registration {
  registered,  // depth and colour share intrinsics, size and pose: used as they are
  rectified,   // depth forward-projected into an undistorted pinhole of the colour camera
};

// "registered" / "rectified", as summaries name them.
std::string_view to_string(Registration registration);

struct SlamInputOptions {
  // The pinhole's size for rectified data; 0 x 0: rectified_size()'s default.
  int rectified_width = 0;
  int rectified_height = 0;
};

// Whether `calibration` is registered: no colour camera, or one with the depth camera's
// intrinsics and a color_T_depth that is absent or the identity (to 1e-9).
bool is_registered(const camera::Calibration& calibration);

// The default pinhole size for rectified data, a colour resolution the depth covers: the
// colour image halved until it is at most 1.25 times as wide as the depth image (the
// Azure Kinect's 1280x720 colour over its 512x512 WFOV depth: 640x360).
// Throws vkloco::Error when the calibration has no colour camera.
struct ImageSize {
  int width = 0;
  int height = 0;
};
ImageSize default_rectified_size(const camera::Calibration& calibration);

// Turns one depth image and its colour image into a slam::RgbdFrame, set up once per
// calibration (ray table, colour resampling).
class SlamInput {
 public:
  // Throws vkloco::Error for an invalid calibration or rectified size.
  static SlamInput create(const camera::Calibration& calibration, const SlamInputOptions& options = {});

  Registration registration() const { return registration_; }
  // The camera of every frame make_frame() returns, which Slam::create takes.
  const camera::Intrinsics& camera() const { return camera_; }
  // The depth camera in the SLAM's camera: identity when registered, color_T_depth (or the
  // identity where the calibration has none) when rectified. Poses of the SLAM's camera
  // become poses of the depth camera by w_T_depth = w_T_c * c_T_depth.
  const Eigen::Isometry3d& c_T_depth() const { return c_T_depth_; }

  // The frame of depth image `depth` (units of the calibration's depth_scale; masked
  // pixels already 0) and colour image `rgb` (RGB or RGBA of the colour camera, or of the
  // depth camera where the calibration has no colour camera), each at its own time: the
  // frame is of the colour's instant, with the depth's offset from it. Throws
  // vkloco::Error when a size does not match its camera.
  slam::RgbdFrame make_frame(double depth_timestamp_s, const io::DepthImage& depth, double rgb_timestamp_s,
                             const io::ColorImage& rgb) const;

 private:
  SlamInput(const camera::Calibration& calibration, Registration registration, camera::Intrinsics camera,
            Eigen::Isometry3d c_T_depth);

  camera::Calibration calibration_;
  Registration registration_;
  camera::Intrinsics camera_;
  Eigen::Isometry3d c_T_depth_;
  std::optional<camera::RayTable> depth_rays_;                // rectified only
  std::optional<mask::ColorUndistortion> color_undistortion_;  // rectified only
};

// Throws vkloco::Error naming the folder when `sequence` is depth-only: the SLAM detects
// its features in the colour images.
void require_color(const io::Sequence& sequence);

// The frames of `sequence` that the SLAM gets: every depth frame with a colour frame within
// `max_difference_s` (io::associate_frames), in order, at most `max_frames` of them (0:
// all); `without_rgb` counts the depth frames among those considered that have none.
struct SlamFrames {
  std::vector<io::FramePair> pairs;  // each with its rgb index set
  std::size_t without_rgb = 0;
};
SlamFrames slam_frames(const io::Sequence& sequence, std::size_t max_frames = 0, double max_difference_s = 0.02);

}  // namespace vkloco::slam_input
