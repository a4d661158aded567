#pragma once
// The dense model-based tracker of the paper (section IV) on Vulkan: for each captured
// wide-angle depth frame, every object is rendered at its predicted pose through the real
// camera's distortion, both pyramids are built, and a coarse-to-fine point-to-plane ICP
// in the distorted image aligns the render to the capture (DESIGN.md, "The tracker, step
// by step"). Each object gets a pose c_T_o and a state that says whether the data support
// it, so that a controller never acts on a confident wrong pose.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vkloco/camera/intrinsics.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/mesh/mesh.hpp"
#include "vkloco/track/options.hpp"

namespace vkloco::track {

// How a frame's work reaches the GPU.
enum class FrameSubmission {
  // The render and the pyramids in one submission, then one per ICP step of all objects,
  // each step's 6x6 system solved on the host: 6 submissions and waits per frame on
  // average, up to 20, each a host-device round trip.
  per_step,
  // The whole frame in one submission: the coarse-to-fine loop is recorded at its full
  // length, each step's system is solved on the GPU (shaders/include/icp_solve.glsl) in
  // double where the device has shaderFloat64 and in float otherwise, an object that has
  // stopped or failed turns its later steps into dispatches of no workgroups, and only the
  // final poses and figures are read back. The poses are per_step's within 1e-5 m and
  // 1e-5 rad (tests/track/one_submission_test.cpp).
  one,
};

// "per-step" or "one", as the command-line tools take it; nullopt for anything else.
std::optional<FrameSubmission> frame_submission_from(std::string_view name);

// The tracker's iterations, ICP and pyramid options, early stop, motion prediction,
// tracking-state thresholds and sensor range, shared by every object.
struct TrackerOptions {
  // ICP iterations per pyramid level, coarsest first (the paper's 10 / 5 / 4); the number
  // of entries is the number of levels (1 to 4).
  std::vector<int> iterations_coarse_to_fine{10, 5, 4};
  IcpOptions icp;
  PyramidOptions pyramid;
  // A level stops early once a step moves less than both of these, times 2^level (1 at
  // the finest level): a coarser level only has to bring the pose within the next one's
  // reach. 0.1 mm and 0.006 deg lie well below what the noisy frames allow (0.3-0.7 mm
  // RMSE on 300 synthetic frames, unchanged against 1e-5), and stopping there ran 20 %
  // fewer steps; scaled by level, the data-driven robust scale's steps fell from 11.3 to
  // 8.7 per frame on 12 noisy frames of the bobbin at the same accuracy.
  double stop_translation_m = 1e-4;
  double stop_rotation_rad = 1e-4;
  // Render each object at the pose its last two frames predict (constant velocity in the
  // camera) instead of at its last pose. ICP is then left the change of motion only,
  // which matters most along weakly constrained directions: on 300 noisy frames the
  // unwinder seen close on its side frames drifted 4-23 mm without it (RMSE 3.3 mm) and
  // stays within 1.3 mm with it (0.28 mm), with 6 instead of 8-11 ICP steps per frame.
  // Off: the last pose.
  bool predict_motion = true;
  // Tracking state from the final pose's inliers over the rendered silhouette's pixels
  // and the RMS point-to-plane residual.
  double tracking_min_inlier_ratio = 0.5;
  double degraded_min_inlier_ratio = 0.25;
  double tracking_max_rms_m = 0.01;
  // Measured on 300 noisy frames of the synthetic Kinect (2026-12-15): 0.046-0.055 for the
  // bobbin, 0.006-0.007 for the fuselage seen from inside (weak along its axis; tracked to
  // 0.7 mm RMSE), and 0.003-0.004 for the unwinder seen close on its long side frames,
  // where the pose drifted along them by 4-17 mm. Above 0.005 its error stayed within
  // 3 mm. Below this: degraded at best.
  double tracking_min_constraint = 0.005;
  int min_model_pixels = 200;  // fewer rendered pixels: too little to track (lost)
  // The depth sensor's range: model parts outside it are not rendered, since the camera
  // cannot see them and they would count against the inlier ratio. Default: the Azure
  // Kinect's WFOV 2x2 binned mode (0.25 - 2.88 m); set it for other modes and sensors.
  double sensor_min_m = 0.25;
  double sensor_max_m = 2.88;
  // GPU timestamps around every stage of every object (ObjectEstimate::gpu_times,
  // FrameTimings::gpu_regions_ms). Off by default: on lavapipe a timestamp waits for all
  // earlier work, which cost 10 ms per frame in `vkloco bench track`; on GPUs it is cheap.
  // A profiling context (gpu::Context::start_profiling) collects the same regions
  // whatever this says, each ICP level's as "icp <name> L<level>".
  bool gpu_stage_times = false;
  FrameSubmission submission = FrameSubmission::per_step;
  // With FrameSubmission::one, solve in float even where the device has doubles: the path
  // of devices without them, to test it anywhere.
  bool gpu_solve_in_float = false;
};

// uninitialized: no pose yet. initialized: a pose was given (Tracker::initialize) that no
// frame has confirmed yet; never acted on. tracking / degraded / lost: what the last
// frame's data said of the pose (ObjectEstimate's figures).
enum class TrackingState { uninitialized, initialized, tracking, degraded, lost };

// "uninitialized", "initialized", "tracking", "degraded" or "lost".
std::string_view to_string(TrackingState state);

// An object's pose in the depth camera after a frame, and how well it is supported.
struct ObjectEstimate {
  Eigen::Isometry3d c_T_o = Eigen::Isometry3d::Identity();
  TrackingState state = TrackingState::uninitialized;
  int model_pixels = 0;  // rendered pixels with a vertex and a normal (level 0)
  int inliers = 0;       // of those, pixels with a correspondence at the final pose
  double inlier_ratio = 0.0;
  double rms_m = 0.0;    // RMS point-to-plane residual of the inliers (unweighted)
  // The robust kernel's scale at the final pose (IcpOptions: from the data, or fixed).
  double robust_scale_m = 0.0;
  // How well the inliers pin the pose (constraint_ratio in icp.hpp), in [0, 1]; near 0
  // when a direction is free, e.g. a plane seen alone or a small corner of a machine. For
  // an object round about its rolling axis (ObjectOptions), of the pose without its roll
  // about that axis: the bobbin seen close from its side shows no spoke, and its shape, a body of
  // revolution there, leaves the roll free (full_constraint 0.0003, the five other
  // directions 0.044, in a mission's side view) while its pose on the floor is pinned.
  double constraint = 0.0;
  // Of all six directions, the roll included: below tracking_min_constraint, a round
  // object's roll is the prediction's, not the data's.
  double full_constraint = 0.0;
  int iterations = 0;    // ICP steps run over all levels
  // This object's GPU time in the last frame, from timestamps, with
  // TrackerOptions::gpu_stage_times only (zero otherwise; on lavapipe they are CPU times
  // and can be wrong: reference/lavapipe.md, pitfall 6).
  // (The render is one pass for all objects: FrameTimings::gpu_regions_ms, "render".)
  struct GpuTimes {
    double model_pyramid_ms = 0.0;  // its pixels of the render, its pyramid, its point lists
    double icp_ms = 0.0;            // every ICP step and the final evaluation
  } gpu_times;
};

// Where the time of one track() call went.
struct FrameTimings {
  // Wall clock. Per-step frames: the upload, renders and pyramids (one submission), then
  // every ICP step and the final evaluation. Frames of one submission: the host's part
  // (conversion, parameters, recording), then the submission, its wait and the readback.
  double prepare_ms = 0.0;
  double icp_ms = 0.0;
  double total_ms = 0.0;
  int submissions = 0;
  // With TrackerOptions::gpu_stage_times, GPU timestamps of the preparing submission's
  // regions: upload, captured pyramid, render (all objects in one pass, with the
  // download of its depth and ids), and per object "model pyramid <name>" (on lavapipe
  // they are CPU times and can be wrong: reference/lavapipe.md, pitfall 6).
  std::vector<std::pair<std::string, double>> gpu_regions_ms;
};

// An object's handle, as add_object() returns it.
using ObjectId = std::uint32_t;

// How one object is tracked beyond TrackerOptions: its rolling axis.
struct ObjectOptions {
  // The object's rolling axis in its own frame (the bobbin's axle, a wheelbarrow's wheel
  // axis). With gravity set (Tracker::set_gravity), every pose is turned by the smallest
  // rotation about the object's origin that makes this axis horizontal (paper, end of
  // section IV): a rolling object's axis cannot tilt, and the controller relies on it.
  std::optional<Eigen::Vector3d> rolling_axis_o;
  // The object is round about its rolling axis (a bobbin; not a wheelbarrow, whose turn
  // about its wheel's axis tips it): its shape may leave its roll free, and the tracking
  // state's constraint figure leaves the roll out (ObjectEstimate::constraint).
  bool round_about_axis = false;
};

// The model as the tracker should render it: one mesh, its creases split until the depth
// camera bends none of them by more than half a pixel anywhere from `nearest_m` on
// (DESIGN.md, step 3: distortion is applied per vertex, so long straight edges would be
// drawn as chords). nearest_m <= 0: the model's triangles as they are.
mesh::Mesh tracked_mesh(const mesh::Model& model, const camera::Intrinsics& depth_camera, double nearest_m = 0.5);

// c_T_o turned about the object's origin by the smallest rotation that makes the object's
// axis `axis_o` perpendicular to `gravity_c` (both directions); unchanged if the axis is
// vertical.
Eigen::Isometry3d with_horizontal_axis(const Eigen::Isometry3d& c_T_o, const Eigen::Vector3d& axis_o,
                                       const Eigen::Vector3d& gravity_c);

// The dense model-based tracker of several objects in one depth camera (DESIGN.md,
// "The tracker, step by step").
class Tracker {
 public:
  // Set-up for one depth camera: ray tables, pyramids and pipelines. Throws vkloco::Error
  // for invalid intrinsics or options.
  static Tracker create(const gpu::Context& context, const camera::Intrinsics& depth_camera,
                        const TrackerOptions& options = {});

  // Adds an object to track (model in metres, its own frame); it stays uninitialized until
  // initialize(). Throws vkloco::Error for an empty model.
  ObjectId add_object(const mesh::Mesh& model, const std::string& name, const ObjectOptions& options = {});

  // The direction of gravity in the depth camera (e.g. from the sensor's IMU), used from
  // the next frame on by objects with a rolling axis. Throws vkloco::Error if not finite
  // or zero.
  void set_gravity(const Eigen::Vector3d& gravity_c);

  // Sets (or resets, e.g. from the map after a loss) an object's pose in the camera. The
  // object is `initialized` until the next frame's data confirm the pose (tracking) or
  // not (degraded, lost).
  void initialize(ObjectId object, const Eigen::Isometry3d& c_T_o);

  // Tracks every initialized object in one captured depth frame (row-major, the camera's
  // size, `depth_scale` metres per unit, 0 = no measurement). An object whose final pose
  // is not supported by the data is reported lost and keeps its last good pose, from
  // which the next frames try again. A GPU fault throws gpu::DeviceLost or
  // gpu::SubmissionFailed (gpu/context.hpp) and leaves every estimate as the last frame
  // left it: after SubmissionFailed the next frame may go on, after DeviceLost recreate().
  const FrameTimings& track(std::span<const std::uint16_t> depth, double depth_scale);

  // The tracker made again on `context` (after gpu::DeviceLost, a new one): the same
  // camera, options and objects, each with its last estimate and motion, so that the
  // next frame goes on from the last good poses.
  void recreate(const gpu::Context& context);

  // How many objects were added.
  std::size_t object_count() const;
  // The name an object was added with.
  const std::string& name(ObjectId object) const;
  // The object's estimate after the last track().
  const ObjectEstimate& estimate(ObjectId object) const;

  // The last track()'s render of every object at once, for a mask at the final poses
  // without a second render (mask::RenderReuse). The id image: row-major, the camera's
  // size, ObjectId + 1 where an object was drawn (within the sensor's range), 0
  // elsewhere. Each call copies the drawn rectangle of the GPU's id image back and waits
  // for it; track() itself does no work for it.
  std::vector<std::uint32_t> rendered_ids() const;
  // The pose `object` was drawn at in that render (its prediction, before ICP moved it to
  // estimate().c_T_o); nullopt when it was not drawn (not initialized, or nowhere near
  // the image) or before the first track().
  std::optional<Eigen::Isometry3d> rendered_pose(ObjectId object) const;

  ~Tracker();
  // Movable, not copyable: it owns GPU images, buffers and pipelines.
  Tracker(Tracker&&) noexcept;
  Tracker& operator=(Tracker&&) noexcept;  // the same by assignment

 private:
  struct State;
  explicit Tracker(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace vkloco::track
