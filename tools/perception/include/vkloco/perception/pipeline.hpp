#pragma once
// The perception of the mission loop, frame by frame (DESIGN.md, "The tracker, step by step"
// and "SLAM"; paper Fig. 2): the dense tracker follows every object in the captured
// wide-angle depth, the objects are masked out of that depth at their final poses (from
// the tracker's own id render when mask::RenderReuse allows, from a second render
// otherwise), the masked depth is rectified to the colour camera (tools/slam_input), and
// the SLAM localizes the camera in the enriched map while it maps a temporary layer. Each
// object's pose in the map is then w_T_c * c_T_o.
//
// Objects start unplaced: place_object() gives a pose in the map (from the enriched map or
// a mission file, or the last good pose after a loss), and the tracker starts from it,
// seen from the camera's latest pose, at the next frame that has one.

#include <Eigen/Geometry>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vkloco/camera/calibration.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/io/image.hpp"
#include "vkloco/mesh/mesh.hpp"
#include "vkloco/perception/odometry_check.hpp"
#include "vkloco/slam/map.hpp"
#include "vkloco/slam/slam.hpp"
#include "vkloco/track/tracker.hpp"

namespace vkloco::perception {

struct TrackedObjectSpec {
  std::string name;
  mesh::Model model;  // as loaded from its file; subdivided for the lens here
  // A rolling object's axis in its own frame (the bobbin's axle): its poses are kept with
  // the axis horizontal, given gravity (Frame::gravity_depth).
  std::optional<Eigen::Vector3d> rolling_axis_o;
  // Round about that axis (the bobbin): its roll is left out of the tracking state's
  // constraint test (track::ObjectOptions::round_about_axis).
  bool round_about_axis = false;
};

// A part of the robot that the head camera may see (an arm's segment, a hand): masked out
// of the SLAM's frames like the objects (DESIGN.md, the mask S), at the pose the robot's
// own kinematics give it each frame (Frame::robot_parts).
struct RobotPartSpec {
  std::string name;
  mesh::Model model;
};

struct RobotPartPose {
  std::size_t part = 0;  // index into the specs given to Pipeline::create
  Eigen::Isometry3d depth_T_part = Eigen::Isometry3d::Identity();
};

struct PipelineOptions {
  track::TrackerOptions tracker;
  OdometryOptions odometry;
  // The mask's margin around the silhouettes at the final poses, pixels of the depth image.
  int mask_margin_px = 8;
  slam::SlamOptions slam;  // its mode must suit the map: map-localize or localization with a map
  double subdivide_nearest_m = 0.5;  // the tracked meshes' subdivision (track::tracked_mesh)
};

// One capture of the head camera.
struct Frame {
  double depth_time_s = 0.0;
  io::DepthImage depth;  // the depth camera's size, the calibration's depth_scale
  double color_time_s = 0.0;
  io::ColorImage color;  // the colour camera's (the depth camera's where there is none)
  // Gravity (down) in the depth camera, from the IMU; without it rolling axes are not
  // levelled and the SLAM has no gravity prior.
  std::optional<Eigen::Vector3d> gravity_depth;
  // The depth camera in the robot's odometry frame (its legs' kinematics and its head's),
  // which drifts but never jumps: the SLAM's motion guess, the check of its poses and the
  // pose while it has none (odometry_check.hpp). Without it, the SLAM's poses are taken as
  // they come.
  std::optional<Eigen::Isometry3d> odom_T_depth;
  // The robot's parts in the depth camera this frame; none: nothing of the robot is masked.
  std::vector<RobotPartPose> robot_parts;
};


struct ObjectResult {
  track::ObjectEstimate estimate;  // in the depth camera
  // estimate.c_T_o in the map, when the object is tracked (any state but uninitialized)
  // and the SLAM has a pose for this frame.
  std::optional<Eigen::Isometry3d> map_T_o;
};

struct MaskReport {
  std::size_t objects = 0;          // objects masked (every one with a pose in the camera)
  std::size_t robot_parts = 0;      // parts of the robot masked (rendered on their own)
  bool reused_render = false;       // the tracker's id render, dilated by dilation_px
  int dilation_px = 0;
  std::size_t zeroed_pixels = 0;    // valid depth pixels the mask removed
};

struct FrameTimesMs {
  double track = 0.0;  // the tracker's whole frame
  double mask = 0.0;   // reuse decision, second render where needed, dilation, zeroing
  double slam = 0.0;   // rectification and the SLAM's frame
};

struct FrameResult {
  slam::TrackResult slam;
  Localization localization = Localization::lost;
  bool refused_slam_pose = false;  // the SLAM had a pose, away from the odometry's prediction
  std::optional<Eigen::Isometry3d> map_T_depth;  // the depth camera in the map (unless lost)
  std::vector<ObjectResult> objects;             // in the order of the specs
  MaskReport mask;
  FrameTimesMs times_ms;
  // Set when the GPU failed this frame (a lost device, a refused submission): the
  // message. The frame was then neither tracked nor given to the SLAM (its depth could
  // not be masked): every object with a pose is reported lost at its last good one, the camera is
  // located by the odometry's prediction alone, and the next frame goes on, on a new
  // device after a lost one, from the last good poses.
  std::optional<std::string> gpu_fault;
};

class Pipeline {
 public:
  // Set-up for one calibration (it must have a colour camera, or be registered), the objects
  // and the prior map the SLAM localizes in (its camera must be the rectified colour camera
  // of `calibration`; an empty map is none, for the SLAM's mapping mode), and the robot's
  // parts to mask. Throws vkloco::Error for invalid options, an empty model or a map
  // that does not fit.
  static Pipeline create(const gpu::Context& context, const camera::Calibration& calibration,
                         const std::vector<TrackedObjectSpec>& objects, slam::Map prior,
                         const PipelineOptions& options = {}, const std::vector<RobotPartSpec>& robot_parts = {});
  ~Pipeline();
  Pipeline(Pipeline&&) noexcept;
  Pipeline& operator=(Pipeline&&) noexcept;

  // The object `index` (of the specs) is at map_T_o: the tracker restarts from there at the
  // next frame with a camera pose. vkloco::Error for an index out of range.
  void place_object(std::size_t index, const Eigen::Isometry3d& map_T_o);

  // The depth camera is about at map_T_depth (a robot's start pose from its mission): the
  // SLAM tracks the next frame from there (slam::Slam::set_pose_prior).
  void set_camera_prior(const Eigen::Isometry3d& map_T_depth);

  // Tracks, masks and localizes one frame; frames come in time order. vkloco::Error for
  // images of the wrong size or a robot part that was not given to create().
  FrameResult process(const Frame& frame);

  // The camera of the SLAM (the rectified colour camera) and the depth camera in it.
  const camera::Intrinsics& slam_camera() const;
  const Eigen::Isometry3d& slam_T_depth() const;
  // The SLAM itself: its map, counts and forget_temporary() (when the object has reached
  // its target, as the paper forgets the layer).
  slam::Slam& slam();

 private:
  struct State;
  explicit Pipeline(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace vkloco::perception
