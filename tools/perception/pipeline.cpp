#include "vkloco/perception/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <string>
#include <utility>

#include "vkloco/camera/ray_table.hpp"
#include "vkloco/error.hpp"
#include "vkloco/mask/object_mask.hpp"
#include "vkloco/mask/render_reuse.hpp"
#include "vkloco/render/depth_renderer.hpp"
#include "vkloco/slam_input/slam_input.hpp"

namespace vkloco::perception {
namespace {

double milliseconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// The object as tracked, rendered and tiled: one mesh, subdivided for the lens.
struct TrackedObject {
  track::ObjectId tracker_id = 0;
  std::uint32_t renderer_mesh = 0;
  std::uint32_t reuse_model = 0;
  std::optional<Eigen::Isometry3d> pending_map_T_o;  // placed, waiting for a camera pose
};

}  // namespace

struct Pipeline::State {
  gpu::Context context;  // a new one after a lost device
  camera::Calibration calibration;
  PipelineOptions options;
  track::Tracker tracker;
  render::DepthRenderer renderer;
  std::vector<mesh::Mesh> renderer_meshes;  // in the renderer's order, to make it again
  mask::RenderReuse reuse;
  slam_input::SlamInput input;
  slam::Slam slam;
  std::vector<TrackedObject> objects;
  std::vector<std::uint32_t> robot_part_meshes;  // the renderer's, in the specs' order
  std::optional<Eigen::Isometry3d> last_map_T_depth;
  OdometryCheck odometry;

  void locate(const Frame& frame, FrameResult& result);
  // The tracker and the mask's renderer made again on a new device.
  void recover_from_lost_device();
  // The result of a frame the GPU failed (FrameResult::gpu_fault).
  FrameResult after_gpu_fault(const Frame& frame, const std::string& message);
};

void Pipeline::State::recover_from_lost_device() {
  context = context.recreated();
  tracker.recreate(context);
  renderer = render::DepthRenderer::create(context, calibration.depth, camera::RayTable(calibration.depth));
  for (const mesh::Mesh& mesh : renderer_meshes) renderer.add_mesh(mesh.positions, mesh.indices);
}

FrameResult Pipeline::State::after_gpu_fault(const Frame& frame, const std::string& message) {
  FrameResult result;
  result.gpu_fault = message;
  locate(frame, result);
  for (const TrackedObject& object : objects) {
    ObjectResult out{.estimate = tracker.estimate(object.tracker_id), .map_T_o = std::nullopt};
    if (out.estimate.state != track::TrackingState::uninitialized) out.estimate.state = track::TrackingState::lost;
    result.objects.push_back(out);
  }
  return result;
}

void Pipeline::State::locate(const Frame& frame, FrameResult& result) {
  std::optional<Eigen::Isometry3d> slam_pose;
  if (result.slam.w_T_c) slam_pose = *result.slam.w_T_c * input.c_T_depth();
  const Located located = odometry.locate(frame.depth_time_s, slam_pose, frame.odom_T_depth);
  result.localization = located.localization;
  result.refused_slam_pose = located.refused_slam_pose;
  result.map_T_depth = located.map_T_depth;
  if (located.map_T_depth) last_map_T_depth = located.map_T_depth;
  // The SLAM tracks the next frame from the prediction, against the keyframes nearest it.
  if (located.prior) slam.set_pose_prior(*located.prior * input.c_T_depth().inverse());
}

Pipeline::Pipeline(std::unique_ptr<State> state) : state_(std::move(state)) {}
Pipeline::~Pipeline() = default;
Pipeline::Pipeline(Pipeline&&) noexcept = default;
Pipeline& Pipeline::operator=(Pipeline&&) noexcept = default;

Pipeline Pipeline::create(const gpu::Context& context, const camera::Calibration& calibration,
                          const std::vector<TrackedObjectSpec>& objects, slam::Map prior,
                          const PipelineOptions& options, const std::vector<RobotPartSpec>& robot_parts) {
  if (options.mask_margin_px < 0) {
    throw Error("perception: the mask margin must be >= 0 pixels, got " + std::to_string(options.mask_margin_px));
  }
  if (objects.empty()) throw Error("perception: no object to track");
  const camera::Intrinsics& depth_camera = calibration.depth;
  const camera::RayTable rays(depth_camera);
  slam_input::SlamInput input = slam_input::SlamInput::create(calibration);
  // An empty map is none: the SLAM maps from scratch (mapping mode) or says it needs one.
  std::optional<slam::Map> prior_map;
  if (!prior.keyframes.empty()) prior_map = std::move(prior);
  slam::Slam slam = slam::Slam::create(input.camera(), options.slam, std::move(prior_map));
  const mask::RenderReuseOptions reuse_options{.margin_px = options.mask_margin_px,
                                               .near_m = options.tracker.sensor_min_m,
                                               .far_m = options.tracker.sensor_max_m};
  auto state = std::make_unique<State>(State{
      .context = context,
      .calibration = calibration,
      .options = options,
      .tracker = track::Tracker::create(context, depth_camera, options.tracker),
      .renderer = render::DepthRenderer::create(context, depth_camera, rays),
      .renderer_meshes = {},
      .reuse = mask::RenderReuse::create(depth_camera, reuse_options),
      .input = std::move(input),
      .slam = std::move(slam),
      .objects = {},
      .robot_part_meshes = {},
      .last_map_T_depth = std::nullopt,
      .odometry = OdometryCheck(options.odometry)});
  for (const TrackedObjectSpec& spec : objects) {
    const mesh::Mesh mesh = track::tracked_mesh(spec.model, depth_camera, options.subdivide_nearest_m);
    TrackedObject object;
    object.tracker_id = state->tracker.add_object(
        mesh, spec.name, {.rolling_axis_o = spec.rolling_axis_o, .round_about_axis = spec.round_about_axis});
    object.renderer_mesh = state->renderer.add_mesh(mesh.positions, mesh.indices);
    state->renderer_meshes.push_back(mesh);
    object.reuse_model = state->reuse.add_model(mesh.positions, mesh.indices);
    state->objects.push_back(object);
  }
  for (const RobotPartSpec& part : robot_parts) {
    const mesh::Mesh mesh = track::tracked_mesh(part.model, depth_camera, options.subdivide_nearest_m);
    if (mesh.indices.empty()) throw Error("perception: the robot part " + part.name + " has no triangles");
    state->robot_part_meshes.push_back(state->renderer.add_mesh(mesh.positions, mesh.indices));
    state->renderer_meshes.push_back(mesh);
  }
  return Pipeline(std::move(state));
}

void Pipeline::place_object(std::size_t index, const Eigen::Isometry3d& map_T_o) {
  if (index >= state_->objects.size()) {
    throw Error("perception: no object " + std::to_string(index) + " (" + std::to_string(state_->objects.size()) +
                " tracked)");
  }
  state_->objects[index].pending_map_T_o = map_T_o;
}

void Pipeline::set_camera_prior(const Eigen::Isometry3d& map_T_depth) {
  state_->slam.set_pose_prior(map_T_depth * state_->input.c_T_depth().inverse());
}

namespace {

// Zeroes `depth` on the mask; the valid depth pixels it removed.
std::size_t apply_counted(io::DepthImage& depth, const mask::Mask& mask) {
  std::size_t zeroed = 0;
  for (std::size_t p = 0; p < mask.pixels.size(); ++p) zeroed += (mask.pixels[p] != 0 && depth.pixels[p] != 0) ? 1 : 0;
  mask::apply_mask(depth, mask);
  return zeroed;
}

// Zeroes `depth` on the objects' silhouettes at their final poses, dilated by the margin
// (RenderReuse's decision carries it, widened where the tracker's render is reused).
MaskReport mask_objects(const track::Tracker& tracker, const render::DepthRenderer& renderer,
                        const mask::RenderReuse& reuse, const std::vector<TrackedObject>& objects,
                        io::DepthImage& depth) {
  std::vector<mask::ObjectMotion> motions;
  std::vector<render::MeshInstance> instances;
  for (const TrackedObject& object : objects) {
    const track::ObjectEstimate& estimate = tracker.estimate(object.tracker_id);
    if (estimate.state == track::TrackingState::uninitialized) continue;
    motions.push_back({.model = object.reuse_model,
                       .rendered_c_T_o = tracker.rendered_pose(object.tracker_id),
                       .final_c_T_o = estimate.c_T_o});
    instances.push_back({.mesh = object.renderer_mesh, .c_T_o = estimate.c_T_o, .object_id = object.tracker_id + 1});
  }
  MaskReport report{.objects = instances.size()};
  if (instances.empty()) return report;
  const mask::ReuseDecision decision = reuse.decide(motions);
  report.reused_render = decision.reuse;
  report.dilation_px = decision.dilation_px;
  const mask::Mask mask = decision.reuse
                              ? mask::object_mask(tracker.rendered_ids(), depth.width, depth.height, decision.dilation_px)
                              : mask::object_mask(renderer.render(instances).object_id, depth.width, depth.height,
                                                  decision.dilation_px);
  report.zeroed_pixels = apply_counted(depth, mask);
  return report;
}

// The robot's own parts, rendered on their own (the tracker's render has only the
// objects), dilated by the margin.
std::size_t mask_robot_parts(const render::DepthRenderer& renderer, const std::vector<std::uint32_t>& part_meshes,
                             const std::vector<RobotPartPose>& parts, int margin_px, io::DepthImage& depth) {
  std::vector<render::MeshInstance> instances;
  for (const RobotPartPose& part : parts) {
    if (part.part >= part_meshes.size()) {
      throw Error("perception: no robot part " + std::to_string(part.part) + " (" + std::to_string(part_meshes.size()) +
                  " given)");
    }
    instances.push_back({.mesh = part_meshes[part.part], .c_T_o = part.depth_T_part, .object_id = 1});
  }
  if (instances.empty()) return 0;
  const mask::Mask mask = mask::object_mask(renderer.render(instances).object_id, depth.width, depth.height, margin_px);
  return apply_counted(depth, mask);
}

}  // namespace

FrameResult Pipeline::process(const Frame& frame) {
  State& s = *state_;
  const camera::Intrinsics& depth_camera = s.calibration.depth;
  if (frame.depth.width != depth_camera.width || frame.depth.height != depth_camera.height) {
    throw Error("perception: the depth image is " + std::to_string(frame.depth.width) + "x" +
                std::to_string(frame.depth.height) + ", the depth camera is " + std::to_string(depth_camera.width) +
                "x" + std::to_string(depth_camera.height));
  }
  if (s.last_map_T_depth) {
    for (TrackedObject& object : s.objects) {
      if (!object.pending_map_T_o) continue;
      s.tracker.initialize(object.tracker_id, s.last_map_T_depth->inverse() * *object.pending_map_T_o);
      object.pending_map_T_o.reset();
    }
  }
  if (frame.gravity_depth) s.tracker.set_gravity(*frame.gravity_depth);

  FrameResult result;
  io::DepthImage masked = frame.depth;
  try {
    auto start = std::chrono::steady_clock::now();
    s.tracker.track(frame.depth.pixels, s.calibration.depth_scale);
    result.times_ms.track = milliseconds_since(start);
    start = std::chrono::steady_clock::now();
    result.mask = mask_objects(s.tracker, s.renderer, s.reuse, s.objects, masked);
    result.mask.zeroed_pixels +=
        mask_robot_parts(s.renderer, s.robot_part_meshes, frame.robot_parts, s.options.mask_margin_px, masked);
    result.mask.robot_parts = frame.robot_parts.size();
    result.times_ms.mask = milliseconds_since(start);
  } catch (const gpu::DeviceLost& e) {
    s.recover_from_lost_device();
    return s.after_gpu_fault(frame, e.what());
  } catch (const gpu::SubmissionFailed& e) {
    return s.after_gpu_fault(frame, e.what());
  }

  auto start = std::chrono::steady_clock::now();
  slam::RgbdFrame slam_frame = s.input.make_frame(frame.depth_time_s, masked, frame.color_time_s, frame.color);
  if (frame.gravity_depth) slam_frame.gravity_c = s.input.c_T_depth().linear() * frame.gravity_depth->normalized();
  if (frame.odom_T_depth) slam_frame.odom_T_c = *frame.odom_T_depth * s.input.c_T_depth().inverse();
  result.slam = s.slam.track(slam_frame);
  result.times_ms.slam = milliseconds_since(start);
  s.locate(frame, result);

  for (const TrackedObject& object : s.objects) {
    ObjectResult out{.estimate = s.tracker.estimate(object.tracker_id), .map_T_o = std::nullopt};
    if (out.estimate.state != track::TrackingState::uninitialized && result.map_T_depth) {
      out.map_T_o = *result.map_T_depth * out.estimate.c_T_o;
    }
    result.objects.push_back(out);
  }
  return result;
}

const camera::Intrinsics& Pipeline::slam_camera() const { return state_->input.camera(); }
const Eigen::Isometry3d& Pipeline::slam_T_depth() const { return state_->input.c_T_depth(); }
slam::Slam& Pipeline::slam() { return state_->slam; }

}  // namespace vkloco::perception
