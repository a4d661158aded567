// `vkloco bench track`: the whole tracking step on the chosen device, per stage, beside two
// peers. OpenCV contrib's ICPOdometry runs on the same wide-angle frame pairs with the same
// levels and iterations; it is whole-frame odometry (camera motion between two frames, no
// model), given a pinhole K on distorted frames, so it compares time only. ViSP's dense
// depth model-based tracker solves the same problem as vkloco (one object's pose from its
// CAD model), on noisy pinhole frames of the same scene that vkloco tracks in the same run:
// accuracy and time side by side.
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/rgbd.hpp>

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>

#include "assets.hpp"
#include "bench_visp.hpp"
#include "commands.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/error.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/render/depth_renderer.hpp"
#include "vkloco/sensor/synthetic_kinect.hpp"
#include "vkloco/track/tracker.hpp"

namespace vkloco::cli {
namespace {

struct BenchOptions {
  int frames = 60;
  std::string calibration = default_calibration();
  std::string assets = assets_dir().string();
  VispOptions visp;
  // The bench runs ViSP twice: with these track() calls per frame and, as its API is mostly
  // used, with one.
  unsigned visp_passes = 3;
};

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

// The first tracked frames warm caches and allocate; timings leave them out.
constexpr std::size_t kWarmUpFrames = 3;

double elapsed_ms(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

Eigen::Isometry3d bobbin_pose(int frame) {
  const double axle = (30.0 + 0.8 * frame) * M_PI / 180.0;
  Eigen::Matrix3d R;
  R.col(1) = Eigen::Vector3d(std::cos(axle), 0, std::sin(axle));
  R.col(2) = Eigen::Vector3d(0, -1, 0);
  R.col(0) = R.col(1).cross(R.col(2));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R * Eigen::AngleAxisd(1.5 * frame * M_PI / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(-0.3 + 0.01 * frame, 0.35, 1.3);
  return T;
}

Eigen::Isometry3d unwinder_pose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 1, 0, 0, 0, -1, -1, 0, 0;
  T.translation() = Eigen::Vector3d(0.4, 1.0, 2.6);
  return T;
}

// A floor 1 m below the camera's bobbin, 8 m square, seen from above at a slant.
mesh::Mesh floor_mesh() {
  mesh::Mesh floor;
  constexpr int kCells = 40;
  for (int j = 0; j <= kCells; ++j) {
    for (int i = 0; i <= kCells; ++i) floor.positions.emplace_back(-4.0f + 8.0f * float(i) / kCells, 1.0f, 0.2f + 6.0f * float(j) / kCells);
  }
  for (std::uint32_t j = 0; j < kCells; ++j) {
    for (std::uint32_t i = 0; i < kCells; ++i) {
      const std::uint32_t a = j * (kCells + 1) + i;
      floor.indices.insert(floor.indices.end(), {a, a + kCells + 1, a + 1, a + 1, a + kCells + 1, a + kCells + 2});
    }
  }
  // Normals too: the ray-cast depth source checks for a complete mesh.
  mesh::compute_normals(floor);
  return floor;
}

struct Captures {
  std::vector<std::vector<std::uint16_t>> depth_mm;
  std::vector<cv::Mat> depth_m;  // CV_32FC1 for OpenCV
};

Captures render_captures(const gpu::Context& context, const camera::Intrinsics& intrinsics,
                         const mesh::Mesh& bobbin, const mesh::Mesh& unwinder, int frames) {
  const camera::RayTable rays(intrinsics);
  render::DepthRenderer renderer = render::DepthRenderer::create(context, intrinsics, rays);
  const mesh::Mesh floor = floor_mesh();
  renderer.add_mesh(bobbin.positions, bobbin.indices);
  renderer.add_mesh(unwinder.positions, unwinder.indices);
  renderer.add_mesh(floor.positions, floor.indices);
  Captures out;
  for (int f = 0; f < frames; ++f) {
    const std::vector<render::MeshInstance> scene{{.mesh = 0, .c_T_o = bobbin_pose(f), .object_id = 1},
                                                  {.mesh = 1, .c_T_o = unwinder_pose(), .object_id = 2},
                                                  {.mesh = 2, .c_T_o = Eigen::Isometry3d::Identity(), .object_id = 3}};
    const render::DepthFrame frame = renderer.render(scene);
    std::vector<std::uint16_t> mm(frame.depth_m.size());
    cv::Mat metres(frame.height, frame.width, CV_32FC1);
    for (std::size_t i = 0; i < mm.size(); ++i) {
      mm[i] = std::uint16_t(std::lround(frame.depth_m[i] * 1000.0f));
      metres.at<float>(int(i) / frame.width, int(i) % frame.width) = float(mm[i]) * 0.001f;
    }
    out.depth_mm.push_back(std::move(mm));
    out.depth_m.push_back(metres);
  }
  return out;
}

struct VklocoRun {
  std::vector<double> frame_ms, icp_ms, prepare_ms;
  std::vector<std::pair<std::string, std::vector<double>>> regions;
  double max_error_m = 0.0;
  double submissions = 0.0;  // per timed frame, mean
};

// Trackers with these options side by side on the same frames, each frame through all of
// them in turn, so that a loaded machine's slow spells fall on every one alike.
std::vector<VklocoRun> run_trackers(const gpu::Context& context, const camera::Intrinsics& intrinsics,
                                    const Captures& captures, const std::vector<const mesh::Mesh*>& models,
                                    const std::vector<track::TrackerOptions>& options) {
  std::vector<track::Tracker> trackers;
  for (const track::TrackerOptions& o : options) {
    track::Tracker& tracker = trackers.emplace_back(track::Tracker::create(context, intrinsics, o));
    for (std::size_t m = 0; m < models.size(); ++m) {
      const track::ObjectId id = tracker.add_object(*models[m], m == 0 ? "bobbin" : "unwinder");
      tracker.initialize(id, m == 0 ? bobbin_pose(0) : unwinder_pose());
    }
  }
  std::vector<VklocoRun> runs(trackers.size());
  for (std::size_t f = 1; f < captures.depth_mm.size(); ++f) {
    for (std::size_t k = 0; k < trackers.size(); ++k) {
      track::Tracker& tracker = trackers[k];
      VklocoRun& run = runs[k];
      const track::FrameTimings& t = tracker.track(captures.depth_mm[f], 0.001);
      run.max_error_m = std::max(run.max_error_m,
                                 (tracker.estimate(0).c_T_o.translation() - bobbin_pose(int(f)).translation()).norm());
      if (f <= kWarmUpFrames) continue;
      run.frame_ms.push_back(t.total_ms);
      run.icp_ms.push_back(t.icp_ms);
      run.prepare_ms.push_back(t.prepare_ms);
      run.submissions += t.submissions;
      std::vector<std::pair<std::string, double>> regions = t.gpu_regions_ms;
      for (track::ObjectId id = 0; id < tracker.object_count(); ++id) {
        regions.emplace_back("icp " + tracker.name(id), tracker.estimate(id).gpu_times.icp_ms);
      }
      for (std::size_t r = 0; r < regions.size(); ++r) {
        if (run.regions.size() <= r) run.regions.push_back({regions[r].first, {}});
        run.regions[r].second.push_back(regions[r].second);
      }
    }
  }
  for (VklocoRun& run : runs) run.submissions /= double(std::max<std::size_t>(run.frame_ms.size(), 1));
  return runs;
}

std::vector<double> run_opencv(const camera::Intrinsics& in, const Captures& captures, float points_part) {
  const cv::Mat K = (cv::Mat_<float>(3, 3) << float(in.fx), 0, float(in.cx), 0, float(in.fy), float(in.cy), 0, 0, 1);
  // OpenCV indexes iterations from the finest level: our 10 / 5 / 4 coarse to fine.
  const std::vector<int> iterations{4, 5, 10};
  const cv::Ptr<cv::rgbd::ICPOdometry> odometry = cv::rgbd::ICPOdometry::create(
      K, 0.0f, 4.0f, cv::rgbd::Odometry::DEFAULT_MAX_DEPTH_DIFF(), points_part, iterations);
  std::vector<double> ms;
  for (std::size_t f = 1; f < captures.depth_m.size(); ++f) {
    cv::Mat Rt;
    const cv::Mat none;
    const auto start = std::chrono::steady_clock::now();
    odometry->compute(none, captures.depth_m[f - 1], none, none, captures.depth_m[f], none, Rt);
    if (f > kWarmUpFrames) ms.push_back(elapsed_ms(start));
  }
  return ms;
}

// The same-problem comparison's camera: 640x480 pinhole with a field of view of 74.6 x 59.5
// deg (the Azure Kinect's narrow mode: 75 x 65), at the wide-angle camera's place and
// pitched down 15 deg towards the bobbin's path; the bobbin then fills most of the image,
// the tops and bottoms of its rims just outside, and late in the roll its right end too.
// ViSP models no lens distortion, so both trackers get these frames.
camera::Calibration pinhole_calibration() {
  camera::Calibration calibration;
  calibration.depth = {.model = camera::LensModel::pinhole, .width = 640, .height = 480,
                       .fx = 420.0, .fy = 420.0, .cx = 319.5, .cy = 239.5};
  return calibration;
}

Eigen::Isometry3d pinhole_w_T_c() {
  Eigen::Isometry3d w_T_c = Eigen::Isometry3d::Identity();
  w_T_c.linear() = Eigen::AngleAxisd(-15.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return w_T_c;
}

// The synthetic Kinect behind the accuracy frames, with its default depth noise: the
// unsubdivided assets ray-cast on the CPU, so that neither tracker is scored on frames
// drawn by vkloco's own renderer.
sensor::SensorOptions accuracy_sensor_options() {
  return {.seed = 7, .depth_source = sensor::DepthSource::ray_cast, .color = false};
}

struct PinholeFrames {
  camera::Calibration calibration;
  std::vector<std::vector<std::uint16_t>> depth;
  std::vector<Eigen::Isometry3d> bobbin_c_T_o;  // ground truth per frame
};

// The bench's scene (the bobbin rolling in front of the unwinder, over the floor; its
// poses are in the wide-angle camera's frame, here the world) through the pinhole camera.
PinholeFrames capture_pinhole_frames(const gpu::Context& context, const mesh::Model& bobbin,
                                     const mesh::Model& unwinder, int frames) {
  PinholeFrames out{.calibration = pinhole_calibration()};
  sensor::SyntheticKinect kinect = sensor::SyntheticKinect::create(context, out.calibration, accuracy_sensor_options());
  const std::uint32_t bobbin_model = kinect.add_model(bobbin);
  const std::uint32_t unwinder_model = kinect.add_model(unwinder);
  const std::uint32_t floor_model = kinect.add_model(mesh::Model{.meshes = {floor_mesh()}});
  for (int f = 0; f < frames; ++f) {
    const std::vector<sensor::Placement> scene{{.model = bobbin_model, .w_T_o = bobbin_pose(f), .name = "bobbin"},
                                               {.model = unwinder_model, .w_T_o = unwinder_pose()},
                                               {.model = floor_model}};
    sensor::SensorFrame frame = kinect.capture(std::uint64_t(f), pinhole_w_T_c(), scene);
    out.depth.push_back(std::move(frame.depth.pixels));
    out.bobbin_c_T_o.push_back(frame.objects.front().c_T_o);
  }
  return out;
}

// ViSP models no lens distortion: it only ever gets the pinhole camera.
PinholeCamera visp_camera(const camera::Intrinsics& in) {
  assert(in.model == camera::LensModel::pinhole);
  return {.width = in.width, .height = in.height, .fx = in.fx, .fy = in.fy, .cx = in.cx, .cy = in.cy};
}

struct PoseRun {
  std::vector<Eigen::Isometry3d> c_T_o;  // per tracked frame (the frames after the first)
  std::vector<double> frame_ms;
  int lost_frames = 0;
};

PoseRun track_pinhole_with_vkloco(const gpu::Context& context, const PinholeFrames& frames, const mesh::Mesh& model) {
  track::Tracker tracker = track::Tracker::create(context, frames.calibration.depth);
  const track::ObjectId id = tracker.add_object(model, "bobbin");
  tracker.initialize(id, frames.bobbin_c_T_o.front());
  PoseRun run;
  for (std::size_t f = 1; f < frames.depth.size(); ++f) {
    run.frame_ms.push_back(tracker.track(frames.depth[f], frames.calibration.depth_scale).total_ms);
    run.c_T_o.push_back(tracker.estimate(id).c_T_o);
    run.lost_frames += tracker.estimate(id).state == track::TrackingState::lost ? 1 : 0;
  }
  return run;
}

// Errors against each frame's ground truth: translation in metres, rotation as the
// geodesic angle in degrees (as `vkloco track` reports them).
struct PoseErrors {
  double rmse_t_m = 0.0, rmse_r_deg = 0.0, max_t_m = 0.0, max_r_deg = 0.0;
};

PoseErrors pose_errors(const std::vector<Eigen::Isometry3d>& c_T_o, const PinholeFrames& frames) {
  PoseErrors e;
  for (std::size_t f = 0; f < c_T_o.size(); ++f) {
    const Eigen::Isometry3d d = frames.bobbin_c_T_o[f + 1].inverse() * c_T_o[f];
    const double t_m = d.translation().norm();
    const double r_deg = Eigen::AngleAxisd(d.linear()).angle() * 180.0 / M_PI;
    e.rmse_t_m += t_m * t_m;
    e.rmse_r_deg += r_deg * r_deg;
    e.max_t_m = std::max(e.max_t_m, t_m);
    e.max_r_deg = std::max(e.max_r_deg, r_deg);
  }
  const double n = double(std::max<std::size_t>(c_T_o.size(), 1));
  e.rmse_t_m = std::sqrt(e.rmse_t_m / n);
  e.rmse_r_deg = std::sqrt(e.rmse_r_deg / n);
  return e;
}

double median_after_warm_up(const std::vector<double>& ms) {
  return median(std::vector<double>(ms.begin() + std::ptrdiff_t(std::min(kWarmUpFrames, ms.size())), ms.end()));
}

struct WideAngleFigures {
  std::string device;
  int width = 0, height = 0;
  double frame_ms = 0.0, prepare_ms = 0.0, icp_ms = 0.0, stages_frame_ms = 0.0, two_objects_ms = 0.0;
  // FrameSubmission::one, in the same runs
  double one_submission_ms = 0.0, two_objects_one_submission_ms = 0.0;
  double submissions = 0.0, one_submission_submissions = 0.0;  // per frame
  double one_submission_max_error_m = 0.0;
  std::vector<std::pair<std::string, double>> stages_ms;
  double opencv_ms = 0.0, opencv_all_points_ms = 0.0;
  double max_error_m = 0.0;
  std::size_t timed_frames = 0, triangles = 0;
};

struct VispFigures {
  VispRun run;
  unsigned passes = 0;
  double ms = 0.0, point_cloud_ms = 0.0;
  PoseErrors errors;
};

struct SameProblemFigures {
  camera::Intrinsics pinhole;
  std::size_t frames = 0, triangles = 0;
  double frame_ms = 0.0;
  PoseErrors errors;
  int lost_frames = 0;
  std::optional<VispFigures> visp, visp_one_pass;  // without ViSP at build time: none
  std::size_t visp_faces = 0;
  double visp_setup_ms = 0.0;
  unsigned visp_sampling_step_px = 0;
};

WideAngleFigures measure_wide_angle(const gpu::Context& context, const BenchOptions& o) {
  const camera::Intrinsics intrinsics = camera::read_calibration(o.calibration).depth;
  // Subdivided as `vkloco track` does by default (from 0.5 m), both for the frames and the
  // tracked models.
  const mesh::Mesh bobbin = track::tracked_mesh(mesh::load_model(o.assets + "/models/bobbin.glb"), intrinsics);
  const mesh::Mesh unwinder = track::tracked_mesh(mesh::load_model(o.assets + "/models/unwinder.glb"), intrinsics);
  std::fprintf(stderr, "bench track: rendering %d wide-angle frames on %s\n", o.frames, context.device().name.c_str());
  const Captures captures = render_captures(context, intrinsics, bobbin, unwinder, o.frames);
  // Today's path and the frame in one submission, side by side.
  const std::vector<track::TrackerOptions> paths{{}, {.submission = track::FrameSubmission::one}};
  std::fprintf(stderr, "bench track: vkloco, one object, a submission per ICP step and one per frame\n");
  const std::vector<VklocoRun> one = run_trackers(context, intrinsics, captures, {&bobbin}, paths);
  std::fprintf(stderr, "bench track: vkloco, two objects, both paths\n");
  const std::vector<VklocoRun> two = run_trackers(context, intrinsics, captures, {&bobbin, &unwinder}, paths);
  // The stages apart, in a run of their own: timestamps cost time on CPU drivers.
  std::fprintf(stderr, "bench track: vkloco, one object, with GPU timestamps around each stage\n");
  const VklocoRun stages = run_trackers(context, intrinsics, captures, {&bobbin}, {{.gpu_stage_times = true}}).front();
  std::fprintf(stderr, "bench track: OpenCV ICPOdometry (whole-frame odometry), default 7 %% of the points and all points\n");
  WideAngleFigures w{.device = context.device().name, .width = intrinsics.width, .height = intrinsics.height,
                     .frame_ms = median(one[0].frame_ms), .prepare_ms = median(one[0].prepare_ms),
                     .icp_ms = median(one[0].icp_ms), .stages_frame_ms = median(stages.frame_ms),
                     .two_objects_ms = median(two[0].frame_ms),
                     .one_submission_ms = median(one[1].frame_ms), .two_objects_one_submission_ms = median(two[1].frame_ms),
                     .submissions = one[0].submissions, .one_submission_submissions = one[1].submissions,
                     .one_submission_max_error_m = one[1].max_error_m,
                     .opencv_ms = median(run_opencv(intrinsics, captures, cv::rgbd::Odometry::DEFAULT_MAX_POINTS_PART())),
                     .opencv_all_points_ms = median(run_opencv(intrinsics, captures, 1.0f)),
                     .max_error_m = one[0].max_error_m, .timed_frames = one[0].frame_ms.size(),
                     .triangles = bobbin.indices.size() / 3};
  for (const auto& [name, values] : stages.regions) w.stages_ms.emplace_back(name, median(values));
  return w;
}

VispFigures track_pinhole_with_visp(VispDepthTracker& visp, const PinholeFrames& frames, unsigned passes) {
  std::fprintf(stderr, "bench track: ViSP %s dense depth tracker on the pinhole frames, %u track() %s a frame\n",
               visp_version().c_str(), passes, passes == 1 ? "call" : "calls");
  VispFigures v{.run = visp.track(frames.depth, frames.calibration.depth_scale, frames.bobbin_c_T_o.front(), passes),
                .passes = passes};
  v.ms = median_after_warm_up(v.run.track_ms);
  v.point_cloud_ms = median_after_warm_up(v.run.point_cloud_ms);
  v.errors = pose_errors(v.run.c_T_o, frames);
  return v;
}

SameProblemFigures measure_same_problem(const gpu::Context& context, const BenchOptions& o) {
  const mesh::Model bobbin = mesh::load_model(o.assets + "/models/bobbin.glb");
  const mesh::Model unwinder = mesh::load_model(o.assets + "/models/unwinder.glb");
  std::fprintf(stderr, "bench track: %d noisy pinhole frames from the synthetic Kinect\n", o.frames);
  const PinholeFrames frames = capture_pinhole_frames(context, bobbin, unwinder, o.frames);
  // `vkloco track`'s model for this camera; a pinhole bends no edge, so it is nearly the asset.
  const mesh::Mesh model = track::tracked_mesh(bobbin, frames.calibration.depth);
  std::fprintf(stderr, "bench track: vkloco on the pinhole frames\n");
  const PoseRun vkloco = track_pinhole_with_vkloco(context, frames, model);
  SameProblemFigures s{.pinhole = frames.calibration.depth, .frames = vkloco.c_T_o.size(),
                       .triangles = model.indices.size() / 3, .frame_ms = median_after_warm_up(vkloco.frame_ms),
                       .errors = pose_errors(vkloco.c_T_o, frames), .lost_frames = vkloco.lost_frames};
  if (!visp_built_in()) return s;
  std::fprintf(stderr, "bench track: ViSP %s loads the model\n", visp_version().c_str());
  VispDepthTracker visp(visp_camera(frames.calibration.depth), model.positions, model.indices, o.visp);
  s.visp = track_pinhole_with_visp(visp, frames, o.visp_passes);
  s.visp_one_pass = track_pinhole_with_visp(visp, frames, 1);
  s.visp_faces = visp.faces();
  s.visp_setup_ms = visp.setup_ms();
  s.visp_sampling_step_px = o.visp.sampling_step_px;
  return s;
}

void print_wide_angle(const WideAngleFigures& w) {
  std::printf("vkloco bench track on %s (%dx%d wide-angle, %zu timed frames, iterations 10/5/4, bobbin %zu triangles)\n",
              w.device.c_str(), w.width, w.height, w.timed_frames, w.triangles);
  std::printf("  vkloco frame (median)        %8.2f ms  (prepare %.2f, ICP %.2f)\n", w.frame_ms, w.prepare_ms, w.icp_ms);
  std::printf("  stages, from GPU timestamps in a run of their own (frame %.2f ms there):\n", w.stages_frame_ms);
  for (const auto& [name, ms] : w.stages_ms) std::printf("    %-28s %8.2f ms\n", name.c_str(), ms);
  std::printf("  vkloco two objects (median)  %8.2f ms\n", w.two_objects_ms);
  std::printf("  the frame in one submission (GPU solve), in the same runs: one object %.2f ms (%.2fx today's),\n"
              "  two objects %.2f ms (%.2fx); %.1f submissions per frame against %.1f; largest bobbin error %.2f mm\n",
              w.one_submission_ms, w.one_submission_ms / w.frame_ms, w.two_objects_one_submission_ms,
              w.two_objects_one_submission_ms / w.two_objects_ms, w.one_submission_submissions, w.submissions,
              1000.0 * w.one_submission_max_error_m);
  std::printf("  OpenCV ICPOdometry: whole-frame odometry between frame pairs (no model), given a pinhole K\n"
              "  on these distorted frames; a time reference only\n");
  std::printf("    7 %% of the points         %8.2f ms\n", w.opencv_ms);
  std::printf("    all points                 %8.2f ms  (vkloco speed-up %.2fx)\n", w.opencv_all_points_ms,
              w.opencv_all_points_ms / w.frame_ms);
  std::printf("  largest bobbin translation error %.2f mm (noise-free renders of the tracked mesh itself)\n",
              1000.0 * w.max_error_m);
}

void print_errors(const std::string& name, double ms, const PoseErrors& e, int lost_frames) {
  std::printf("    %-21s %8.2f ms  RMSE %.3f mm %.4f deg, max %.3f mm %.4f deg, lost %d frames\n", name.c_str(), ms,
              1000.0 * e.rmse_t_m, e.rmse_r_deg, 1000.0 * e.max_t_m, e.max_r_deg, lost_frames);
}

void print_visp(const VispFigures& v) {
  print_errors("ViSP, " + std::to_string(v.passes) + (v.passes == 1 ? " track()" : " track()s"), v.ms, v.errors,
               v.run.lost_frames);
}

void print_same_problem(const SameProblemFigures& s) {
  std::printf("  same problem on noisy pinhole frames (%dx%d, fx = fy = %.0f, ray-cast, synthetic Kinect noise), bobbin\n"
              "  model %zu triangles, both started at the first frame's ground truth, %zu tracked frames:\n",
              s.pinhole.width, s.pinhole.height, s.pinhole.fx, s.triangles, s.frames);
  print_errors("vkloco", s.frame_ms, s.errors, s.lost_frames);
  if (!s.visp) {
    std::printf("    ViSP                  not built in (install libvisp-dev and configure again): skipped\n");
    return;
  }
  print_visp(*s.visp);
  print_visp(*s.visp_one_pass);
  std::printf("    (ViSP on the CPU: dense depth tracker, %zu faces, sampling step %u px; time of its track() calls,\n"
              "    each matching points to faces once; the point cloud from the depth %.2f ms more a frame;\n"
              "    loading its model took %.1f s)\n",
              s.visp_faces, s.visp_sampling_step_px, s.visp->point_cloud_ms, 0.001 * s.visp_setup_ms);
}

// The errors' JSON fields, each name after `prefix` (e.g. "visp_rmse_t_m").
void add_errors(nlohmann::json& j, const std::string& prefix, const PoseErrors& e, int lost_frames) {
  j[prefix + "rmse_t_m"] = e.rmse_t_m;
  j[prefix + "rmse_r_deg"] = e.rmse_r_deg;
  j[prefix + "max_t_m"] = e.max_t_m;
  j[prefix + "max_r_deg"] = e.max_r_deg;
  j[prefix + "lost_frames"] = lost_frames;
}

nlohmann::json summary_json(const WideAngleFigures& w, const SameProblemFigures& s) {
  nlohmann::json j{{"device", w.device},
                   {"width", w.width},
                   {"height", w.height},
                   {"frame_ms_median", w.frame_ms},
                   {"icp_ms_median", w.icp_ms},
                   {"two_objects_ms_median", w.two_objects_ms},
                   {"submissions_per_frame", w.submissions},
                   {"one_submission_frame_ms_median", w.one_submission_ms},
                   {"one_submission_two_objects_ms_median", w.two_objects_one_submission_ms},
                   {"one_submission_submissions_per_frame", w.one_submission_submissions},
                   {"opencv_odometry", "cv::rgbd::ICPOdometry: whole-frame odometry, not model tracking; "
                                       "pinhole K on the distorted wide-angle frames"},
                   {"opencv_odometry_ms_median", w.opencv_ms},
                   {"opencv_odometry_all_points_ms_median", w.opencv_all_points_ms},
                   {"speedup_vs_opencv_odometry_all_points", w.opencv_all_points_ms / w.frame_ms},
                   {"pinhole_width", s.pinhole.width},
                   {"pinhole_height", s.pinhole.height},
                   {"pinhole_fx", s.pinhole.fx},
                   {"accuracy_frames", s.frames},
                   {"pinhole_frame_ms_median", s.frame_ms},
                   {"visp_built_in", s.visp.has_value()}};
  add_errors(j, "", s.errors, s.lost_frames);
  if (!s.visp) return j;
  const VispFigures& v = *s.visp;
  const VispFigures& one = *s.visp_one_pass;
  j.update({{"visp_version", visp_version()},
            {"visp_faces", s.visp_faces},
            {"visp_sampling_step_px", s.visp_sampling_step_px},
            {"visp_passes", v.passes},
            {"visp_ms_median", v.ms},
            {"visp_point_cloud_ms_median", v.point_cloud_ms},
            {"visp_setup_ms", s.visp_setup_ms},
            {"visp_one_pass_ms_median", one.ms}});
  add_errors(j, "visp_", v.errors, v.run.lost_frames);
  add_errors(j, "visp_one_pass_", one.errors, one.run.lost_frames);
  return j;
}

int run_bench(const BenchOptions& o, const GlobalOptions& global) {
  if (o.frames < 8) throw Error("--frames must be at least 8, got " + std::to_string(o.frames));
  const gpu::Context context = gpu::Context::create({.device_selector = global.device});
  const WideAngleFigures wide = measure_wide_angle(context, o);
  const SameProblemFigures same = measure_same_problem(context, o);
  print_wide_angle(wide);
  print_same_problem(same);
  std::printf("%s\n", summary_json(wide, same).dump().c_str());
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app, const GlobalOptions& global, Run& run) {
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks that print figures and a JSON line");
  bench->require_subcommand(1);
  auto options = std::make_shared<BenchOptions>();
  CLI::App* track = bench->add_subcommand(
      "track", "The tracking step (render, pyramids, 10/5/4 ICP, readback) beside OpenCV's ICPOdometry and ViSP");
  track->footer(
      "Part 1, time: the bobbin rolling in front of the unwinder over a floor, noise-free renders through\n"
      "the wide-angle calibration; vkloco with one and two objects and per stage, and OpenCV contrib's\n"
      "cv::rgbd::ICPOdometry on the same frame pairs. ICPOdometry is whole-frame odometry (the camera's\n"
      "motion between two frames, no model), given a pinhole K on distorted frames: a time reference,\n"
      "not a tracker of the same problem.\n"
      "Part 2, accuracy and time: the same scene through a 640x480 pinhole (fx = fy = 420), ray-cast\n"
      "on the CPU from the unsubdivided models with the synthetic Kinect's depth noise (frames that\n"
      "vkloco's renderer did not draw); vkloco and ViSP's dense depth model-based tracker\n"
      "(vpMbGenericTracker, DEPTH_DENSE_TRACKER; ViSP models no lens distortion) track the bobbin from\n"
      "the first frame's ground truth, with the same model, intrinsics and frames. ViSP matches points\n"
      "to faces once per track() call, at the pose the call starts from: it runs with --visp-passes\n"
      "calls per frame (JSON visp_*) and with one, as its API is mostly used (visp_one_pass_*). Errors\n"
      "against each frame's ground truth: rmse_t_m, rmse_r_deg (geodesic), max_*, lost_frames.\n"
      "Without ViSP at build time part 2 runs vkloco alone and the JSON says \"visp_built_in\": false.\n"
      "Ends with one JSON line.\n");
  track->add_option("--frames", options->frames, "frames of each part (at least 8)")->capture_default_str();
  track->add_option("--calibration", options->calibration, "wide-angle depth camera calibration.json (part 1)")
      ->capture_default_str();
  track->add_option("--visp-step", options->visp.sampling_step_px,
                    "ViSP's dense sampling: every n-th pixel along x and y")
      ->check(CLI::Range(1u, 16u))
      ->capture_default_str();
  track->add_option("--visp-passes", options->visp_passes,
                    "ViSP's track() calls per frame, each matching points to faces again (the bench also runs 1)")
      ->check(CLI::Range(1u, 10u))
      ->capture_default_str();
  track->callback([&run, &global, options] { run = [&global, options] { return run_bench(*options, global); }; });
  add_bench_slam_command(*bench, global, run);
}

}  // namespace vkloco::cli
