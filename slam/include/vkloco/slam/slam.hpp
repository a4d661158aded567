#pragma once
// The keyframe RGB-D SLAM (DESIGN.md, "SLAM"): ORB features with depth, tracked against a
// local map of recent keyframes (PnP RANSAC, then a pose refinement), keyframes after
// enough motion or when tracking thins, local bundle adjustment and loop closure with
// Ceres, relocalization after a loss. Three modes: mapping, localization in a read-only
// map, and mapping while localizing, where the prior map stays fixed and new keyframes form
// a temporary layer that forget_temporary() drops.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "vkloco/camera/intrinsics.hpp"
#include "vkloco/slam/map.hpp"

namespace vkloco::slam {

// What the SLAM does with the map: build one, localize in a loaded one, or localize in a
// loaded one while adding temporary keyframes.
enum class Mode { mapping, localization, map_localize };

// "mapping" / "localization" / "map-localize", the names of `vkloco slam --mode`.
std::string_view to_string(Mode mode);
// The mode named `name`; vkloco::Error listing the names otherwise.
Mode parse_mode(std::string_view name);

// The SLAM's mode, features, keyframe spacing, loop closure, determinism and depth ranges.
struct SlamOptions {
  Mode mode = Mode::mapping;
  int orb_features = 1000;       // per frame
  double keyframe_translation_m = 0.1;  // a keyframe after this much motion ...
  double keyframe_rotation_rad = 0.1;   // ... or this much rotation since the last one
  bool loop_closure = true;
  // Optimizations run in the calling thread, in frame order. Deterministic: Ceres uses one
  // thread, so that two runs on the same frames give identical results; otherwise it uses
  // two, whose sums may round differently run to run.
  bool deterministic = false;
  // Features deeper than this get a point but no depth row in the optimizations (their
  // depth is too noisy to weigh like a near one): 40 virtual baselines, as ORB-SLAM2.
  double close_depth_m = 3.0;
  // Depth outside [min, max] gives a feature no 3-D point (the sensor's reliable range).
  double min_depth_m = 0.1;
  double max_depth_m = 6.0;
  // Frames whose poses trajectory() keeps, the most recent; 0: all. Each costs about 280
  // bytes, so a long run that never asks for its whole trajectory (a robot localizing for
  // hours: 30 MB an hour at 30 Hz) bounds it.
  std::size_t trajectory_frames = 0;
};

// One RGB-D frame in the SLAM's camera (Slam::create's `camera`): the grey image the
// features are detected in and the depth registered to it pixel for pixel.
struct RgbdFrame {
  double timestamp_s = 0.0;  // the grey image's time: the instant the frame's pose is of
  cv::Mat gray;     // CV_8UC1, camera.width x camera.height
  cv::Mat depth_m;  // CV_32FC1, same size; z in metres, 0 = none (masked pixels are 0)
  // The depth image's time minus the grey image's. A Kinect v1's streams are not
  // synchronized (TUM RGB-D pairs them up to 20 ms apart): in a 170 deg/s turn, 15 ms move
  // the image 25 px. Each feature's depth is then read where the motion guess puts the
  // feature at the depth's time, and carried back to the grey image's.
  double depth_offset_s = 0.0;
  // Optional priors: the direction of gravity in the camera frame (unit vector, from an
  // IMU), and the camera's pose in the robot's odometry frame (its motion since the last
  // frame is the motion guess instead of the constant-velocity one).
  std::optional<Eigen::Vector3d> gravity_c;
  std::optional<Eigen::Isometry3d> odom_T_c;
};

// How a frame's pose was found, or that it was not.
enum class TrackingState {
  tracking,     // pose from tracking against the local map
  relocalized,  // pose from relocalization in the map after a loss (or at the start)
  lost,         // no pose: too few verified matches
};

// "tracking", "relocalized" or "lost".
std::string_view to_string(TrackingState state);

// What track() found for one frame.
struct TrackResult {
  TrackingState state = TrackingState::lost;
  std::optional<Eigen::Isometry3d> w_T_c;  // set unless lost
  int matches = 0;   // map points matched before the pose refinement
  int inliers = 0;   // matches kept by the refinement
  bool new_keyframe = false;
  bool loop_closed = false;
};

// Counts over the frames tracked so far.
struct SlamStats {
  std::size_t frames = 0;
  std::size_t tracked_frames = 0;  // tracking or relocalized
  std::size_t lost_frames = 0;
  std::size_t keyframes = 0;       // in the map now
  std::size_t loop_closures = 0;
  // Verified loops refused as beyond the drift of the walk between their keyframes: a
  // place that looks the same (a repeating texture), not the same place.
  std::size_t refused_loops = 0;
  std::size_t relocalizations = 0;
};

// A frame's pose in the map as the SLAM now knows it: the frame's pose relative to its
// reference keyframe, composed with that keyframe's optimized pose.
struct FramePose {
  double timestamp_s = 0.0;
  Eigen::Isometry3d w_T_c = Eigen::Isometry3d::Identity();
  TrackingState state = TrackingState::tracking;
};

// The CPU keyframe RGB-D SLAM (DESIGN.md, "SLAM"): tracks frames, builds or localizes
// in a map, closes loops.
class Slam {
 public:
  // `camera` is the camera of every frame's grey image (distortion allowed: features are
  // undistorted through camera::CameraModel). Localization and map-localize need a
  // `prior` map whose camera is the same (vkloco::Error otherwise, or for invalid options).
  static Slam create(const camera::Intrinsics& camera, const SlamOptions& options,
                     std::optional<Map> prior = {});
  ~Slam();
  // Movable, not copyable: it owns the map and the tracking state.
  Slam(Slam&&) noexcept;
  Slam& operator=(Slam&&) noexcept;  // the same by assignment

  // Tracks one frame; frames come in time order. vkloco::Error when the images do not
  // have the camera's size and types.
  TrackResult track(const RgbdFrame& frame);

  // A bundle adjustment of the whole map (the keyframes the mode lets move and all their
  // points), as a mapping run ends or after a loop closure; frames move with their
  // keyframes. Nothing in localization mode.
  void optimize();

  // Drops the temporary layer (map-localize): its keyframes, points and links.
  void forget_temporary();
  // Where the camera about is, in the map (e.g. a robot's start pose from its mission): the
  // next frame is tracked from there, against the keyframes nearest that pose in place and
  // view, before relocalization by place recognition is tried. Relocalization needs a view
  // like a keyframe's; a prior tolerates a camera farther from the keyframes, as a robot's
  // head is from a hand-held mapping walk. Nothing in an empty map.
  void set_pose_prior(const Eigen::Isometry3d& w_T_c);

  // Waits for pending optimizations, then: the map, every tracked frame's pose with the
  // optimized keyframes, and the counts.
  Map map() const;
  // Every tracked frame's pose in the map as the SLAM now knows it (FramePose), or the
  // last SlamOptions::trajectory_frames of them.
  std::vector<FramePose> trajectory() const;
  // The counts so far.
  SlamStats stats() const;

 private:
  struct Impl;
  explicit Slam(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace vkloco::slam
