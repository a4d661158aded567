// `vkloco bench track`: the whole tracking step on the chosen device, per stage, beside
// OpenCV contrib's ICPOdometry on the same frame pairs with the same levels and iterations.
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/rgbd.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/error.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/render/depth_renderer.hpp"
#include "vkloco/track/tracker.hpp"

namespace vkloco::cli {
namespace {

struct BenchOptions {
  int frames = 60;
  std::string calibration = VKLOCO_DEFAULT_CALIBRATION;
  std::string assets = VKLOCO_ASSETS_DIR;
};

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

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
};

VklocoRun run_tracker(const gpu::Context& context, const camera::Intrinsics& intrinsics,
                      const Captures& captures, const std::vector<const mesh::Mesh*>& models, bool stage_times) {
  track::Tracker tracker = track::Tracker::create(context, intrinsics, {.gpu_stage_times = stage_times});
  for (std::size_t m = 0; m < models.size(); ++m) {
    const track::ObjectId id = tracker.add_object(*models[m], m == 0 ? "bobbin" : "unwinder");
    tracker.initialize(id, m == 0 ? bobbin_pose(0) : unwinder_pose());
  }
  VklocoRun run;
  constexpr int kWarmUp = 3;
  for (std::size_t f = 1; f < captures.depth_mm.size(); ++f) {
    const track::FrameTimings& t = tracker.track(captures.depth_mm[f], 0.001);
    run.max_error_m = std::max(run.max_error_m,
                               (tracker.estimate(0).c_T_o.translation() - bobbin_pose(int(f)).translation()).norm());
    if (int(f) <= kWarmUp) continue;
    run.frame_ms.push_back(t.total_ms);
    run.icp_ms.push_back(t.icp_ms);
    run.prepare_ms.push_back(t.prepare_ms);
    std::vector<std::pair<std::string, double>> regions = t.gpu_regions_ms;
    for (track::ObjectId id = 0; id < tracker.object_count(); ++id) {
      regions.emplace_back("icp " + tracker.name(id), tracker.estimate(id).gpu_times.icp_ms);
    }
    for (std::size_t r = 0; r < regions.size(); ++r) {
      if (run.regions.size() <= r) run.regions.push_back({regions[r].first, {}});
      run.regions[r].second.push_back(regions[r].second);
    }
  }
  return run;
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
    if (f > 3) ms.push_back(elapsed_ms(start));
  }
  return ms;
}

int run_bench(const BenchOptions& o, const GlobalOptions& global) {
  if (o.frames < 8) throw Error("--frames must be at least 8, got " + std::to_string(o.frames));
  const gpu::Context context = gpu::Context::create({.device_selector = global.device});
  const camera::Intrinsics intrinsics = camera::read_calibration(o.calibration).depth;
  // Subdivided as `vkloco track` does by default (from 0.5 m), both for the frames and the
  // tracked models.
  const mesh::Mesh bobbin = track::tracked_mesh(mesh::load_model(o.assets + "/models/bobbin.glb"), intrinsics);
  const mesh::Mesh unwinder = track::tracked_mesh(mesh::load_model(o.assets + "/models/unwinder.glb"), intrinsics);
  std::fprintf(stderr, "bench track: rendering %d frames on %s\n", o.frames, context.device().name.c_str());
  const Captures captures = render_captures(context, intrinsics, bobbin, unwinder, o.frames);
  std::fprintf(stderr, "bench track: vkloco, one object\n");
  const VklocoRun one = run_tracker(context, intrinsics, captures, {&bobbin}, false);
  std::fprintf(stderr, "bench track: vkloco, two objects\n");
  const VklocoRun two = run_tracker(context, intrinsics, captures, {&bobbin, &unwinder}, false);
  // The stages apart, in a run of their own: timestamps cost time on CPU drivers.
  std::fprintf(stderr, "bench track: vkloco, one object, with GPU timestamps around each stage\n");
  const VklocoRun stages = run_tracker(context, intrinsics, captures, {&bobbin}, true);
  std::fprintf(stderr, "bench track: OpenCV ICPOdometry, default 7 %% of the points and all points\n");
  const double opencv_ms = median(run_opencv(intrinsics, captures, cv::rgbd::Odometry::DEFAULT_MAX_POINTS_PART()));
  const double opencv_dense_ms = median(run_opencv(intrinsics, captures, 1.0f));
  const double frame_ms = median(one.frame_ms);
  std::printf("vkloco bench track on %s (%dx%d, %zu timed frames, iterations 10/5/4, bobbin %zu triangles)\n",
              context.device().name.c_str(), intrinsics.width, intrinsics.height, one.frame_ms.size(),
              bobbin.indices.size() / 3);
  std::printf("  vkloco frame (median)        %8.2f ms  (prepare %.2f, ICP %.2f)\n", frame_ms,
              median(one.prepare_ms), median(one.icp_ms));
  std::printf("  stages, from GPU timestamps in a run of their own (frame %.2f ms there):\n", median(stages.frame_ms));
  for (const auto& [name, values] : stages.regions) std::printf("    %-28s %8.2f ms\n", name.c_str(), median(values));
  std::printf("  vkloco two objects (median)  %8.2f ms\n", median(two.frame_ms));
  std::printf("  OpenCV ICPOdometry 7 %%       %8.2f ms\n", opencv_ms);
  std::printf("  OpenCV ICPOdometry all points %7.2f ms  (vkloco speed-up %.2fx)\n", opencv_dense_ms, opencv_dense_ms / frame_ms);
  std::printf("  largest bobbin translation error %.2f mm\n", 1000.0 * one.max_error_m);
  const nlohmann::json summary{{"device", context.device().name},
                               {"width", intrinsics.width},
                               {"height", intrinsics.height},
                               {"frame_ms_median", frame_ms},
                               {"icp_ms_median", median(one.icp_ms)},
                               {"opencv_icp_ms_median", opencv_ms},
                               {"opencv_icp_dense_ms_median", opencv_dense_ms},
                               {"speedup_vs_opencv_dense", opencv_dense_ms / frame_ms},
                               {"two_objects_ms_median", median(two.frame_ms)}};
  std::printf("%s\n", summary.dump().c_str());
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app, const GlobalOptions& global, Run& run) {
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks that print figures and a JSON line");
  bench->require_subcommand(1);
  auto options = std::make_shared<BenchOptions>();
  CLI::App* track = bench->add_subcommand(
      "track", "The tracking step (render, pyramids, 10/5/4 ICP, readback) vs OpenCV ICPOdometry");
  track->add_option("--frames", options->frames, "frames to track (at least 8)")->capture_default_str();
  track->add_option("--calibration", options->calibration, "depth camera calibration.json")->capture_default_str();
  track->callback([&run, &global, options] { run = [&global, options] { return run_bench(*options, global); }; });
}

}  // namespace vkloco::cli
