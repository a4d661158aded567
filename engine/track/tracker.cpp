#include "vkloco/track/tracker.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "track_layout.h"
#include "vkloco/camera/camera_model.hpp"
#include "vkloco/error.hpp"
#include "vkloco/mesh/subdivide.hpp"
#include "vkloco/gpu/command_stream.hpp"
#include "vkloco/render/depth_renderer.hpp"
#include "camera_levels.hpp"
#include "gpu_icp.hpp"
#include "gpu_icp_solve.hpp"

namespace vkloco::track {
namespace {

namespace layout = vkloco::shader_layout;

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Points on the faces of the model's bounding box: their projections bound the model's
// pixels, so the pyramids and the gathering of model points visit a rectangle around the
// object instead of the whole image.
std::vector<Eigen::Vector3d> box_samples(const Eigen::AlignedBox3f& box) {
  constexpr int kPerEdge = 6;
  std::vector<Eigen::Vector3d> samples;
  const Eigen::Vector3d lo = box.min().cast<double>(), size = box.sizes().cast<double>();
  for (int i = 0; i <= kPerEdge; ++i) {
    for (int j = 0; j <= kPerEdge; ++j) {
      for (int k = 0; k <= kPerEdge; ++k) {
        const bool on_face = i == 0 || j == 0 || k == 0 || i == kPerEdge || j == kPerEdge || k == kPerEdge;
        if (on_face) {
          samples.push_back(lo + size.cwiseProduct(Eigen::Vector3d(i, j, k) / double(kPerEdge)));
        }
      }
    }
  }
  return samples;
}

// Captured pixels around the objects that an ICP step may match: the objects' rectangles
// grown by the largest expected image motion between frames (the model is rendered at the
// previous pose), in level-0 pixels. The WFOV binned camera has about 250 px per radian:
// the worst case, 2 cm and 2 deg of the bobbin per frame at 0.6 m, moves its rim
// by about 20 px, and a head turning at 60 deg/s adds 9 px.
constexpr int kCapturedMarginPx = 32;

// The data-driven robust scale (IcpOptions) is bounded below by this many times the
// motion of the object's rim in the last ICP step (before a frame's first step: the
// correction its prediction needed in the last frame): while the pose is still that far
// off, a correspondence that is right for the true pose is off by about that much. On
// noise-free frames the residuals' median is near zero, and without the bound a
// prediction 0.4 mm wrong along one face of the blocks was rejected with that face, frame
// after frame: 11 mm of drift. At convergence the steps vanish and the data alone set it.
constexpr double kScalePerStepMotion = 3.0;

// How far a motion T (in the camera) moves the points of an object whose centre is at
// centre_c: the centre itself, and the rim by up to its rotation angle times the radius.
double rim_motion_m(const Eigen::Isometry3d& T, const Eigen::Vector3d& centre_c, double radius_m) {
  return (T * centre_c - centre_c).norm() + Eigen::AngleAxisd(T.linear()).angle() * radius_m;
}

// The pose with its rotation made exactly orthonormal again. Isometry3d inverts by
// transposing, so a pose fed back into the next frame's prediction must be one: the
// rounding error of a non-orthonormal rotation doubled with every predicted frame and
// tore the pose apart after 35-45 frames.
Eigen::Isometry3d orthonormalized(const Eigen::Isometry3d& T) {
  Eigen::Isometry3d out = T;
  out.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();
  return out;
}

// The smallest rectangle holding both (an empty `a`, x0 > x1, holds nothing).
PixelRect united(const PixelRect& a, const PixelRect& b) {
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

PixelRect grown(const PixelRect& r, int margin_px) {
  return {r.x0 - margin_px, r.y0 - margin_px, r.x1 + margin_px, r.y1 + margin_px};
}

gpu::Rect to_gpu_rect(const PixelRect& r) {
  return {std::uint32_t(r.x0), std::uint32_t(r.y0), std::uint32_t(r.x1 - r.x0), std::uint32_t(r.y1 - r.y0)};
}

void validate(const TrackerOptions& o) {
  if (o.iterations_coarse_to_fine.empty() || o.iterations_coarse_to_fine.size() > 4) {
    throw Error("tracker iterations must list 1 to 4 pyramid levels, got " +
                std::to_string(o.iterations_coarse_to_fine.size()));
  }
  for (int n : o.iterations_coarse_to_fine) {
    if (n < 0 || n > 100) throw Error("tracker iterations per level must be 0 to 100, got " + std::to_string(n));
  }
  if (!(o.icp.delta_d_m > 0.0) || !(o.icp.delta_theta_rad > 0.0 && o.icp.delta_theta_rad <= M_PI)) {
    throw Error("ICP gates must be delta_d_m > 0 and 0 < delta_theta_rad <= pi");
  }
  if (!(o.sensor_min_m > 0.0 && o.sensor_max_m > o.sensor_min_m)) {
    throw Error("the sensor range must satisfy 0 < sensor_min_m < sensor_max_m, got " +
                std::to_string(o.sensor_min_m) + " and " + std::to_string(o.sensor_max_m));
  }
  if (o.icp.robust_scale_m && !(*o.icp.robust_scale_m > 0.0 && std::isfinite(*o.icp.robust_scale_m))) {
    throw Error("robust_scale_m must be > 0 metres (or unset: from the data), got " +
                std::to_string(*o.icp.robust_scale_m));
  }
  if (!(o.icp.robust_min_scale_m > 0.0 && o.icp.robust_min_scale_m < o.icp.delta_d_m)) {
    throw Error("robust_min_scale_m must be > 0 and < delta_d_m, got " + std::to_string(o.icp.robust_min_scale_m));
  }
  if (!(o.icp.robust_min_kept >= 0.0 && o.icp.robust_min_kept < 1.0)) {
    throw Error("robust_min_kept must be in [0, 1), got " + std::to_string(o.icp.robust_min_kept));
  }
  if (!(o.icp.depth_sigma_at_1m_m >= 0.0 && o.icp.depth_sigma_at_1m_m < o.icp.delta_d_m)) {
    throw Error("depth_sigma_at_1m_m must be >= 0 and < delta_d_m, got " + std::to_string(o.icp.depth_sigma_at_1m_m));
  }
  if (!(o.icp.depth_sigma_exponent >= 0.0 && o.icp.depth_sigma_exponent <= 4.0)) {
    throw Error("depth_sigma_exponent must be in [0, 4], got " + std::to_string(o.icp.depth_sigma_exponent));
  }
}

}  // namespace

mesh::Mesh tracked_mesh(const mesh::Model& model, const camera::Intrinsics& depth_camera, double nearest_m) {
  if (nearest_m <= 0.0) return mesh::merge_meshes(model);
  const camera::CameraModel<double> camera(depth_camera);
  const mesh::PixelProjection project = [&](const Eigen::Vector3d& p) { return camera.project(p); };
  const double max_edge_m = mesh::max_crease_edge_for_sagitta(project, nearest_m, 0.5);
  return mesh::merge_meshes(mesh::subdivide_creases(model, {.max_crease_edge_m = max_edge_m}));
}

Eigen::Isometry3d with_horizontal_axis(const Eigen::Isometry3d& c_T_o, const Eigen::Vector3d& axis_o,
                                       const Eigen::Vector3d& gravity_c) {
  const Eigen::Vector3d g = gravity_c.normalized();
  const Eigen::Vector3d axis = (c_T_o.linear() * axis_o).normalized();
  const Eigen::Vector3d horizontal = axis - axis.dot(g) * g;
  // An axis along gravity has no nearest horizontal direction: leave the pose as it is.
  if (horizontal.norm() < 1e-6) return c_T_o;
  Eigen::Isometry3d out = c_T_o;
  out.linear() = Eigen::Quaterniond::FromTwoVectors(axis, horizontal.normalized()).toRotationMatrix() * c_T_o.linear();
  return out;
}

std::optional<FrameSubmission> frame_submission_from(std::string_view name) {
  if (name == "per-step") return FrameSubmission::per_step;
  if (name == "one") return FrameSubmission::one;
  return std::nullopt;
}

std::string_view to_string(TrackingState state) {
  switch (state) {
    case TrackingState::uninitialized: return "uninitialized";
    case TrackingState::initialized: return "initialized";
    case TrackingState::tracking: return "tracking";
    case TrackingState::degraded: return "degraded";
    case TrackingState::lost: return "lost";
  }
  return "?";
}

struct Tracker::State {
  gpu::Context context;
  camera::Intrinsics intrinsics;
  camera::CameraModel<double> camera_model;  // for the objects' rectangles, each frame
  TrackerOptions options;
  CameraLevels cameras;
  PyramidKernels pyramid_kernels;
  // Every object in one render pass, mesh i being object i with id i + 1 (DESIGN.md, step
  // 3), downloaded into buffers from which each object takes its own visible pixels.
  render::DepthRenderer renderer;
  gpu::Buffer rendered_depth;
  gpu::Buffer rendered_ids;
  gpu::Buffer rendered_normals;
  gpu::Pipeline select_object;
  IcpKernels icp_kernels;
  std::optional<IcpSolveKernel> solve_kernel;  // FrameSubmission::one only
  GpuPyramid captured;
  gpu::Buffer captured_upload;  // float metres, written by the host each frame
  gpu::CommandStream prepare_stream;
  std::vector<gpu::CommandStream> level_streams;  // recorded once per set of objects
  bool level_streams_recorded = false;
  std::vector<float> depth_m;  // conversion scratch
  PixelRect captured_rect;     // level 0 captured pixels computed this frame
  FrameTimings timings;        // of the last frame
  // The pixels the last frame's render cleared and drew; nullopt when it drew nothing.
  // Outside them the renderer's images keep older frames' contents.
  std::optional<PixelRect> drawn_rect;
  // rendered_ids()'s copy of the id image, made on its first call.
  std::optional<gpu::Buffer> ids_readback;
  std::optional<gpu::CommandStream> ids_stream;

  std::optional<Eigen::Vector3d> gravity_c;  // unit

  struct Object {
    std::string name;
    mesh::Mesh mesh;  // kept for recreate()
    std::string pyramid_region, icp_region;  // timestamp region names
    ObjectOptions options;
    std::vector<Eigen::Vector3d> box_samples;
    Eigen::Vector3d centre_o;  // of the model's bounding box
    double radius_m;           // half its diagonal
    gpu::DescriptorSet select_set;  // its pixels of the frame's render
    GpuPyramid model;
    gpu::Buffer results;
    GpuIcp icp;
    std::optional<GpuIcpSolve> solve;  // FrameSubmission::one only
    ObjectEstimate estimate;
    // The last frame's motion in the camera, c_T_o(t-1) * c_T_o(t-2)^-1, when both poses
    // came from consecutive frames that were not lost (an initial pose is no frame's).
    std::optional<Eigen::Isometry3d> motion;
    bool pose_from_last_frame = false;
    // Per frame:
    bool active = false;
    Eigen::Isometry3d rendered_c_T_o = Eigen::Isometry3d::Identity();  // the predicted pose
    bool rendered = false;  // drawn at rendered_c_T_o in this frame's render
    PixelRect rect;  // level 0 pixels the model can cover
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();  // rendered camera into captured
    bool failed = false;
    // The rim's motion in the last ICP step of this frame.
    double last_step_m = 0.0;
    // How far the last frame's data moved the object's rim from its predicted pose; 0
    // before a first frame and after a loss, where the pose is either right or so far off
    // that most residuals, and so their median, are large. (A first step at delta_d, as
    // unweighted least squares, pulled the blocks 2.9 mm / 1.9 deg away from a true
    // initial pose into a minimum the weights then kept.)
    double last_correction_m = 0.0;
  };
  std::vector<Object> objects;

  int levels() const { return int(options.iterations_coarse_to_fine.size()); }
  bool one_submission() const { return options.submission == FrameSubmission::one; }
  // The levels of the frame's ICP steps at full length, coarsest first.
  std::vector<int> step_levels() const {
    std::vector<int> out;
    for (int l = levels() - 1; l >= 0; --l) {
      out.insert(out.end(), options.iterations_coarse_to_fine[std::size_t(levels() - 1 - l)], l);
    }
    return out;
  }
  // Timestamp regions of the stream that records the frame's preparation (upload, captured
  // pyramid, render, one per object), and with one submission its every step too.
  std::uint32_t frame_regions() const {
    const auto n = std::uint32_t(objects.size());
    return 3 + n + (one_submission() ? n * std::uint32_t(step_levels().size() + 1) : 0u);
  }
  // The ICP options of an object's next step: the data-driven scale's lower bound grows
  // with the last step's motion (kScalePerStepMotion).
  // The robust scale's lower bound of an object's next step: no tighter than its last
  // step moved the rims.
  double robust_min_scale_m(const Object& o) const {
    return std::max(options.icp.robust_min_scale_m, kScalePerStepMotion * o.last_step_m);
  }
  Eigen::Vector3d centre_c(const Object& o) const { return o.T * (o.rendered_c_T_o * o.centre_o); }
  PixelRect model_rect(const Object& o) const;
  // Regions timed on every frame only when asked for (on lavapipe each costs about
  // 0.1 ms), else only while the context profiles.
  gpu::RegionTiming region_timing() const {
    return options.gpu_stage_times ? gpu::RegionTiming::always : gpu::RegionTiming::when_profiling;
  }
  void record_prepare();
  void record_level_streams();
  void read_frame_times();
  void submit_level(int level);
  void run_level(int level, int iterations);
  void set_frame_steps();
  void run_steps_per_submission();
  void record_steps_on_gpu();
  void run_frame_in_one_submission();
  void decide();
};

PixelRect Tracker::State::model_rect(const Object& o) const {
  double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
  for (const Eigen::Vector3d& p : o.box_samples) {
    const auto uv = camera_model.project(o.rendered_c_T_o * p);
    // A sample behind the camera or beyond the metric radius: the object may reach the
    // image's rim, so visit the whole image.
    if (!uv) return {0, 0, intrinsics.width, intrinsics.height};
    x0 = std::min(x0, uv->x()), y0 = std::min(y0, uv->y());
    x1 = std::max(x1, uv->x()), y1 = std::max(y1, uv->y());
  }
  constexpr double kMarginPx = 2.0;
  return {std::clamp(int(std::floor(x0 - kMarginPx)), 0, intrinsics.width),
          std::clamp(int(std::floor(y0 - kMarginPx)), 0, intrinsics.height),
          std::clamp(int(std::ceil(x1 + kMarginPx)) + 1, 0, intrinsics.width),
          std::clamp(int(std::ceil(y1 + kMarginPx)) + 1, 0, intrinsics.height)};
}

void Tracker::State::record_prepare() {
  gpu::CommandStream& s = prepare_stream;
  s.begin();
  s.begin_region("upload");
  s.copy(captured_upload, captured.depth(0), captured_upload.size_bytes());
  s.end_region();
  s.begin_region("captured pyramid");
  captured.record(s, captured_rect);
  s.end_region();
  // All objects at once, so that each hides what it hides of the others.
  std::vector<render::MeshInstance> instances;
  PixelRect drawn{intrinsics.width, intrinsics.height, 0, 0};
  for (std::size_t i = 0; i < objects.size(); ++i) {
    Object& o = objects[i];
    o.rendered = o.active && o.rect.area() > 0;
    if (!o.rendered) continue;
    instances.push_back({.mesh = std::uint32_t(i), .c_T_o = o.rendered_c_T_o, .object_id = std::uint32_t(i + 1)});
    drawn = united(drawn, o.rect);
  }
  drawn_rect.reset();
  if (!instances.empty()) {
    drawn_rect = drawn;
    s.begin_region("render");
    renderer.record(s, instances, to_gpu_rect(drawn));
    s.barrier(gpu::Stage::graphics, gpu::Stage::transfer);
    s.copy(renderer.depth_image(), rendered_depth, to_gpu_rect(drawn));
    s.copy(renderer.id_image(), rendered_ids, to_gpu_rect(drawn));
    s.copy(renderer.normal_image(), rendered_normals, to_gpu_rect(drawn));
    s.barrier(gpu::Stage::transfer, gpu::Stage::compute);
    s.end_region();
  }
  // One region per object, so that each object reports its own GPU times.
  for (std::size_t i = 0; i < objects.size(); ++i) {
    Object& o = objects[i];
    if (!o.active) continue;
    s.begin_region(o.pyramid_region);
    if (o.rect.area() > 0) {
      const layout::SelectPush push{
          .size_id = {std::uint32_t(intrinsics.width), std::uint32_t(intrinsics.height), std::uint32_t(i + 1), 0},
          .rect = {o.rect.x0, o.rect.y0, o.rect.x1, o.rect.y1},
          .thresholds = {float(options.pyramid.depth_jump_m), 0.0f, 0.0f, 0.0f}};
      s.dispatch(select_object, o.select_set, push, context.grid_stride_groups(std::uint32_t(o.rect.area())));
    }
    o.model.record(s, o.rect);
    o.icp.record_model_points(s, o.rect);
    s.end_region();
  }
}

// The frame stream's region times: each object's pyramid and, with one submission, its
// steps ("icp <name> L<level>") go to its own figures, the others to the frame's.
void Tracker::State::read_frame_times() {
  for (const gpu::RegionTime& r : prepare_stream.region_times()) {
    bool own = false;
    for (Object& o : objects) {
      if (r.name == o.pyramid_region) o.estimate.gpu_times.model_pyramid_ms = r.ms;
      if (r.name.starts_with(o.icp_region + " L")) {
        o.estimate.gpu_times.icp_ms += r.ms;
        own = true;
      }
    }
    if (!own) timings.gpu_regions_ms.emplace_back(r.name, r.ms);
  }
}

void Tracker::State::record_level_streams() {
  level_streams.clear();
  for (int l = 0; l < levels(); ++l) {
    gpu::CommandStream& s = level_streams.emplace_back(
        gpu::CommandStream::create(context, std::uint32_t(objects.size()), region_timing()));
    s.begin();
    for (const Object& o : objects) {
      // Association and reduction of one step at one level; a frame runs it once per step.
      s.begin_region(o.icp_region + " L" + std::to_string(l));
      o.icp.record(s, l);
      s.end_region();
    }
    s.end();
  }
  level_streams_recorded = true;
}

// Runs the recorded steps of `level` and adds each object's GPU time (one region each, in
// object order) to its ICP time.
void Tracker::State::submit_level(int level) {
  gpu::CommandStream& stream = level_streams[std::size_t(level)];
  stream.submit_and_wait();
  ++timings.submissions;
  const std::vector<gpu::RegionTime>& times = stream.region_times();
  for (std::size_t i = 0; i < objects.size() && i < times.size(); ++i) objects[i].estimate.gpu_times.icp_ms += times[i].ms;
}

void Tracker::State::run_level(int level, int iterations) {
  std::vector<bool> moving(objects.size());
  for (std::size_t i = 0; i < objects.size(); ++i) moving[i] = objects[i].active && !objects[i].failed;
  for (int it = 0; it < iterations; ++it) {
    bool any = false;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      Object& o = objects[i];
      o.icp.set_step(o.T, robust_min_scale_m(o), moving[i]);
      any = any || moving[i];
    }
    if (!any) return;
    submit_level(level);
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (!moving[i]) continue;
      Object& o = objects[i];
      const auto xi = solve_increment(to_normal_equations(o.icp.step().sums));
      ++o.estimate.iterations;
      if (!xi) {
        o.failed = true;
        moving[i] = false;
        continue;
      }
      const Eigen::Isometry3d step = se3_exp(*xi);
      o.last_step_m = rim_motion_m(step, centre_c(o), o.radius_m);
      o.T = step * o.T;
      const double level_scale = std::ldexp(1.0, level);
      if (xi->head<3>().norm() < level_scale * options.stop_translation_m &&
          xi->tail<3>().norm() < level_scale * options.stop_rotation_rad) {
        moving[i] = false;
      }
    }
  }
}

// What every step of this frame matches, at each level: the options and the captured
// pixels around the objects.
void Tracker::State::set_frame_steps() {
  for (Object& o : objects) {
    for (int l = 0; l < levels(); ++l) {
      const camera::Intrinsics& at = cameras.intrinsics(l);
      o.icp.set_frame(l, level_rect(captured_rect, l, at.width, at.height), options.icp);
    }
  }
}

// After the preparing submission: each step a submission, solved on the host.
void Tracker::State::run_steps_per_submission() {
  for (int level = levels() - 1; level >= 0; --level) {
    run_level(level, options.iterations_coarse_to_fine[std::size_t(levels() - 1 - level)]);
  }
  // The final evaluation at level 0.
  for (Object& o : objects) {
    o.icp.set_step(o.T, robust_min_scale_m(o), o.active && !o.failed);
  }
  submit_level(0);
}

// Every step at full length, after the frame's preparation in the same recording: each
// object's step, its solve on the GPU, and a barrier to the next step, whose arguments
// the solve empties once the object has stopped at this level or failed; the final
// evaluation at level 0 last.
void Tracker::State::record_steps_on_gpu() {
  for (Object& o : objects) {
    o.icp.set_step(Eigen::Isometry3d::Identity(), robust_min_scale_m(o), o.active);
    o.solve->begin_frame({.centre_c = o.rendered_c_T_o * o.centre_o,
                          .radius_m = o.radius_m,
                          .stop_translation_m = options.stop_translation_m,
                          .stop_rotation_rad = options.stop_rotation_rad,
                          .robust_min_scale_m = options.icp.robust_min_scale_m,
                          .scale_per_step_motion = kScalePerStepMotion,
                          .active = o.active});
  }
  const std::vector<int> steps = step_levels();
  gpu::CommandStream& s = prepare_stream;
  s.barrier(gpu::Stage::compute, gpu::Stage::compute);
  for (std::size_t k = 0; k <= steps.size(); ++k) {
    const bool evaluation = k == steps.size();
    const int level = evaluation ? 0 : steps[k];
    for (const Object& o : objects) {
      if (!o.active) continue;
      s.begin_region(o.icp_region + " L" + std::to_string(level));
      const GpuIcpSolve& solve = *o.solve;
      o.icp.record(s, level, &solve.args(), evaluation ? solve.evaluation_args_offset() : solve.args_offset(level));
      if (!evaluation) {
        s.barrier(gpu::Stage::compute, gpu::Stage::compute);
        solve.record(s, level);
      }
      s.end_region();
    }
    if (!evaluation) s.barrier(gpu::Stage::compute, gpu::Stage::compute | gpu::Stage::indirect);
  }
}

void Tracker::State::run_frame_in_one_submission() {
  prepare_stream.submit_and_wait();
  ++timings.submissions;
  read_frame_times();
  for (Object& o : objects) {
    if (!o.active) continue;
    o.T = o.solve->correction();
    const GpuIcpSolve::Outcome outcome = o.solve->outcome();
    o.failed = outcome.failed;
    o.estimate.iterations = outcome.solves;
  }
}

void Tracker::State::decide() {
  for (Object& o : objects) {
    if (!o.active) continue;
    ObjectEstimate& e = o.estimate;
    e.model_pixels = o.icp.model_pixels();
    const IcpStep step = o.icp.step();
    const NormalEquations final_step = to_normal_equations(step.sums);
    e.robust_scale_m = step.robust_scale_m;
    e.inliers = o.failed ? 0 : int(final_step.count);
    e.inlier_ratio = e.model_pixels > 0 ? double(e.inliers) / double(e.model_pixels) : 0.0;
    e.rms_m = e.inliers > 0 ? std::sqrt(final_step.sum_r2 / final_step.count) : 0.0;
    e.full_constraint = e.inliers > 0 ? constraint_ratio(final_step, centre_c(o), o.radius_m) : 0.0;
    e.constraint = e.full_constraint;
    if (o.options.rolling_axis_o && o.options.round_about_axis && e.inliers > 0) {
      const Eigen::Vector3d axis_c = (o.T * o.rendered_c_T_o).linear() * *o.options.rolling_axis_o;
      e.constraint = constraint_ratio(final_step, centre_c(o), o.radius_m, axis_c);
    }
    const bool enough = !o.failed && e.model_pixels >= options.min_model_pixels;
    if (enough && e.inlier_ratio >= options.tracking_min_inlier_ratio && e.rms_m <= options.tracking_max_rms_m &&
        e.constraint >= options.tracking_min_constraint) {
      e.state = TrackingState::tracking;
    } else if (enough && e.inlier_ratio >= options.degraded_min_inlier_ratio && e.rms_m <= options.tracking_max_rms_m) {
      e.state = TrackingState::degraded;
    } else {
      e.state = TrackingState::lost;
    }
    // A lost object keeps its last good pose, and no motion: the data do not support the
    // new one.
    if (e.state == TrackingState::lost) {
      o.motion.reset();
      o.pose_from_last_frame = false;
      o.last_correction_m = 0.0;
      continue;
    }
    o.last_correction_m = rim_motion_m(o.T, o.rendered_c_T_o * o.centre_o, o.radius_m);
    Eigen::Isometry3d c_T_o = orthonormalized(o.T * o.rendered_c_T_o);
    if (o.options.rolling_axis_o && gravity_c) c_T_o = with_horizontal_axis(c_T_o, *o.options.rolling_axis_o, *gravity_c);
    // Without a pose from the last frame, motion was reset with it (initialize, lost).
    if (o.pose_from_last_frame) o.motion = orthonormalized(c_T_o * e.c_T_o.inverse());
    o.pose_from_last_frame = true;
    e.c_T_o = c_T_o;
  }
}

Tracker::Tracker(std::unique_ptr<State> state) : state_(std::move(state)) {}
Tracker::~Tracker() = default;
Tracker::Tracker(Tracker&&) noexcept = default;
Tracker& Tracker::operator=(Tracker&&) noexcept = default;

Tracker Tracker::create(const gpu::Context& context, const camera::Intrinsics& depth_camera,
                        const TrackerOptions& options) {
  validate(options);
  camera::validate(depth_camera, "depth camera");
  const int levels = int(options.iterations_coarse_to_fine.size());
  CameraLevels cameras = CameraLevels::create(context, depth_camera, levels);
  PyramidKernels pyramid_kernels = PyramidKernels::create(context);
  GpuPyramid captured = GpuPyramid::create(context, pyramid_kernels, cameras, options.pyramid);
  const std::size_t pixels = std::size_t(depth_camera.width) * std::size_t(depth_camera.height);
  render::DepthRenderer renderer = render::DepthRenderer::create(
      context, depth_camera, cameras.rays(0), {.near_m = options.sensor_min_m, .far_m = options.sensor_max_m});
  using gpu::BindingType;
  gpu::Pipeline select_object = gpu::Pipeline::create_compute(
      context, {.shader = "track/select_object_depth.comp",
                .bindings = {BindingType::storage_buffer, BindingType::storage_buffer, BindingType::storage_buffer,
                             BindingType::storage_buffer, BindingType::storage_buffer},
                .push_constant_bytes = sizeof(layout::SelectPush)});
  auto state = std::unique_ptr<State>(new State{
      .context = context,
      .intrinsics = depth_camera,
      .camera_model = camera::CameraModel<double>(depth_camera),
      .options = options,
      .cameras = std::move(cameras),
      .pyramid_kernels = pyramid_kernels,
      .renderer = std::move(renderer),
      .rendered_depth = gpu::Buffer::create(context, pixels * sizeof(float), gpu::BufferKind::device),
      .rendered_ids = gpu::Buffer::create(context, pixels * sizeof(std::uint32_t), gpu::BufferKind::device),
      .rendered_normals = gpu::Buffer::create(context, pixels * sizeof(std::uint32_t), gpu::BufferKind::device),
      .select_object = std::move(select_object),
      .icp_kernels = IcpKernels::create(context),
      .solve_kernel = {},
      .captured = std::move(captured),
      .captured_upload = gpu::Buffer::create(context, pixels * sizeof(float), gpu::BufferKind::upload),
      .prepare_stream = gpu::CommandStream::create(context),
      .level_streams = {},
      .depth_m = std::vector<float>(pixels),
      .captured_rect = {},
      .timings = {},
      .objects = {}});
  if (options.submission == FrameSubmission::one) {
    const bool in_double = context.device().shader_float64 && !options.gpu_solve_in_float;
    state->solve_kernel = IcpSolveKernel::create(context, in_double ? SolvePrecision::float64 : SolvePrecision::float32);
  }
  return Tracker(std::move(state));
}

ObjectId Tracker::add_object(const mesh::Mesh& model, const std::string& name, const ObjectOptions& options) {
  State& s = *state_;
  if (model.positions.empty() || model.indices.size() < 3) {
    throw Error("object '" + name + "': the model has no triangles");
  }
  if (options.rolling_axis_o && !(options.rolling_axis_o->allFinite() && options.rolling_axis_o->norm() > 0.0)) {
    throw Error("object '" + name + "': the rolling axis must be a finite, non-zero vector");
  }
  s.renderer.add_mesh(model.positions, model.indices);
  // Level 0's normals are the renderer's exact face normals (select_object_depth.comp).
  GpuPyramid pyramid = GpuPyramid::create(s.context, s.pyramid_kernels, s.cameras, s.options.pyramid,
                                          GpuPyramid::Level0Normals::given);
  gpu::Buffer results = gpu::Buffer::create(s.context, ICP_RESULT_FLOATS * sizeof(float), gpu::BufferKind::readback);
  GpuIcp icp = GpuIcp::create(s.context, s.icp_kernels, s.cameras, pyramid, s.captured, results, 0);
  std::optional<GpuIcpSolve> solve;
  if (s.solve_kernel) solve = GpuIcpSolve::create(s.context, *s.solve_kernel, icp);
  gpu::DescriptorSet select_set = gpu::DescriptorSet::create(s.context, s.select_object);
  select_set.bind(0, s.rendered_depth).bind(1, s.rendered_ids).bind(2, pyramid.depth(0))
      .bind(3, s.rendered_normals).bind(4, pyramid.normals(0));
  s.objects.push_back(State::Object{.name = name,
                                    .mesh = model,
                                    .pyramid_region = "model pyramid " + name,
                                    .icp_region = "icp " + name,
                                    .options = options,
                                    .box_samples = box_samples(mesh::bounding_box(model)),
                                    .centre_o = mesh::bounding_box(model).center().cast<double>(),
                                    .radius_m = 0.5 * double(mesh::bounding_box(model).diagonal().norm()),
                                    .select_set = std::move(select_set),
                                    .model = std::move(pyramid),
                                    .results = std::move(results),
                                    .icp = std::move(icp),
                                    .solve = std::move(solve)});
  s.level_streams_recorded = false;
  s.prepare_stream = gpu::CommandStream::create(s.context, s.frame_regions(), s.region_timing());
  return ObjectId(s.objects.size() - 1);
}

void Tracker::recreate(const gpu::Context& context) {
  const State& old = *state_;
  Tracker fresh = create(context, old.intrinsics, old.options);
  for (const State::Object& o : old.objects) fresh.add_object(o.mesh, o.name, o.options);
  State& s = *fresh.state_;
  s.gravity_c = old.gravity_c;
  for (std::size_t i = 0; i < old.objects.size(); ++i) {
    State::Object& o = s.objects[i];
    const State::Object& was = old.objects[i];
    o.estimate = was.estimate;
    o.motion = was.motion;
    o.pose_from_last_frame = was.pose_from_last_frame;
    o.last_correction_m = was.last_correction_m;
  }
  *this = std::move(fresh);
}

void Tracker::set_gravity(const Eigen::Vector3d& gravity_c) {
  if (!gravity_c.allFinite() || gravity_c.norm() == 0.0) throw Error("gravity must be a finite, non-zero vector");
  state_->gravity_c = gravity_c.normalized();
}

void Tracker::initialize(ObjectId object, const Eigen::Isometry3d& c_T_o) {
  if (object >= state_->objects.size()) throw Error("no tracked object " + std::to_string(object));
  if (!c_T_o.matrix().allFinite()) throw Error("initial pose of '" + state_->objects[object].name + "' is not finite");
  state_->objects[object].motion.reset();
  state_->objects[object].pose_from_last_frame = false;
  state_->objects[object].last_correction_m = 0.0;
  ObjectEstimate& e = state_->objects[object].estimate;
  e = ObjectEstimate{};
  e.c_T_o = c_T_o;
  e.state = TrackingState::initialized;
}

const FrameTimings& Tracker::track(std::span<const std::uint16_t> depth, double depth_scale) {
  State& s = *state_;
  FrameTimings& timings = s.timings;
  timings = {};
  const auto start = Clock::now();
  if (depth.size() != s.depth_m.size()) {
    throw Error("depth frame of " + std::to_string(depth.size()) + " pixels, expected " +
                std::to_string(s.intrinsics.width) + "x" + std::to_string(s.intrinsics.height));
  }
  if (!(depth_scale > 0.0) || !std::isfinite(depth_scale)) {
    throw Error("depth_scale must be > 0 metres per unit, got " + std::to_string(depth_scale));
  }
  for (std::size_t i = 0; i < depth.size(); ++i) s.depth_m[i] = float(double(depth[i]) * depth_scale);
  s.captured_upload.upload_span(std::span<const float>(s.depth_m));
  if (!s.one_submission() && !s.level_streams_recorded) s.record_level_streams();
  for (State::Object& o : s.objects) {
    o.active = o.estimate.state != TrackingState::uninitialized;
    o.failed = false;
    o.last_step_m = o.last_correction_m;
    o.T = Eigen::Isometry3d::Identity();
    o.estimate.iterations = 0;
    o.estimate.gpu_times = {};
    if (!o.active) continue;
    o.rendered_c_T_o = s.options.predict_motion && o.motion ? *o.motion * o.estimate.c_T_o : o.estimate.c_T_o;
    o.rect = s.model_rect(o);
  }
  s.captured_rect = {s.intrinsics.width, s.intrinsics.height, 0, 0};
  for (const State::Object& o : s.objects) {
    if (!o.active || o.rect.area() <= 0) continue;
    s.captured_rect = united(s.captured_rect, grown(o.rect, kCapturedMarginPx));
  }
  s.captured_rect = level_rect(s.captured_rect, 0, s.intrinsics.width, s.intrinsics.height);
  s.set_frame_steps();
  s.record_prepare();
  if (s.one_submission()) {
    s.record_steps_on_gpu();
    timings.prepare_ms = ms_since(start);
    const auto icp_start = Clock::now();
    s.run_frame_in_one_submission();
    s.decide();
    timings.icp_ms = ms_since(icp_start);
  } else {
    s.prepare_stream.submit_and_wait();
    ++timings.submissions;
    timings.prepare_ms = ms_since(start);
    s.read_frame_times();
    const auto icp_start = Clock::now();
    s.run_steps_per_submission();
    s.decide();
    timings.icp_ms = ms_since(icp_start);
  }
  timings.total_ms = ms_since(start);
  return timings;
}

std::vector<std::uint32_t> Tracker::rendered_ids() const {
  State& s = *state_;
  const auto width = std::size_t(s.intrinsics.width);
  std::vector<std::uint32_t> ids(width * std::size_t(s.intrinsics.height), 0u);
  if (!s.drawn_rect) return ids;
  const PixelRect& r = *s.drawn_rect;
  if (!s.ids_readback) {
    s.ids_readback = gpu::Buffer::create(s.context, ids.size() * sizeof(std::uint32_t), gpu::BufferKind::readback);
    s.ids_stream = gpu::CommandStream::create(s.context, 1);
  }
  // The renderer's image, not the tracker's buffer copy of it: the image is left alone
  // until the next frame's render, and the copy costs the frame nothing when no one asks.
  gpu::CommandStream& stream = *s.ids_stream;
  stream.begin();
  stream.begin_region("rendered ids readback");
  stream.copy(s.renderer.id_image(), *s.ids_readback, to_gpu_rect(r));
  stream.end_region();
  stream.submit_and_wait();
  // Only the drawn rows come back; outside the rectangle the readback holds older copies.
  const std::size_t first = std::size_t(r.y0) * width, count = std::size_t(r.y1 - r.y0) * width;
  s.ids_readback->download_span(std::span<std::uint32_t>(ids).subspan(first, count), first * sizeof(std::uint32_t));
  for (int y = r.y0; y < r.y1; ++y) {
    std::uint32_t* row = ids.data() + std::size_t(y) * width;
    std::fill(row, row + r.x0, 0u);
    std::fill(row + r.x1, row + width, 0u);
  }
  return ids;
}

std::optional<Eigen::Isometry3d> Tracker::rendered_pose(ObjectId object) const {
  const State::Object& o = state_->objects.at(object);
  if (!o.rendered) return std::nullopt;
  return o.rendered_c_T_o;
}

std::size_t Tracker::object_count() const { return state_->objects.size(); }
const std::string& Tracker::name(ObjectId object) const { return state_->objects.at(object).name; }
const ObjectEstimate& Tracker::estimate(ObjectId object) const { return state_->objects.at(object).estimate; }

}  // namespace vkloco::track
