// `vkloco bench slam`: vkloco's keyframe SLAM beside OpenCV contrib's frame-to-frame
// cv::rgbd::RgbdICPOdometry (photometric + ICP odometry between consecutive frames,
// chained into a trajectory) on the same frames in the same run: ATE against the
// sequence's ground truth and milliseconds per frame.
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/rgbd.hpp>

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "slam_source.hpp"
#include "vkloco/error.hpp"
#include "vkloco/slam/slam.hpp"

namespace vkloco::cli {
namespace {

struct BenchSlamOptions {
  SlamSourceOptions source;
  bool deterministic = false;
};

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

struct MethodRun {
  std::vector<io::StampedPose> trajectory;  // the depth camera in the first frame's world
  std::vector<double> ms;
  std::size_t tracked = 0;  // frames with a pose of their own (vkloco: tracked; OpenCV: compute() succeeded)
  std::optional<double> ate_m;
  double final_ms = 0.0;  // vkloco: Slam::optimize() after the last frame
};

MethodRun run_vkloco(const SlamSource& source, const std::vector<slam::RgbdFrame>& frames, bool deterministic,
                     slam::SlamStats& stats) {
  slam::Slam slam = slam::Slam::create(source.input().camera(),
                                       {.mode = slam::Mode::mapping, .deterministic = deterministic});
  MethodRun run;
  for (const slam::RgbdFrame& frame : frames) {
    const auto start = std::chrono::steady_clock::now();
    slam.track(frame);
    run.ms.push_back(ms_since(start));
  }
  // As `vkloco slam` ends a mapping run: the whole map's bundle adjustment, timed apart.
  const auto start = std::chrono::steady_clock::now();
  slam.optimize();
  run.final_ms = ms_since(start);
  run.trajectory = source.depth_trajectory(slam.trajectory());
  stats = slam.stats();
  run.tracked = stats.tracked_frames;
  return run;
}

// Rt of RgbdICPOdometry::compute(src, dst) moves points of the source camera into the
// destination camera (OpenCV's odometry tests warp the source frame by it): with src the
// previous frame, Rt = cur_T_prev, so w_T_cur = w_T_prev * Rt^-1. A failed frame keeps the
// previous pose.
MethodRun run_opencv(const SlamSource& source, const std::vector<slam::RgbdFrame>& frames, std::size_t& failures) {
  const camera::Intrinsics& in = source.input().camera();
  const cv::Mat K = (cv::Mat_<float>(3, 3) << float(in.fx), 0, float(in.cx), 0, float(in.fy), float(in.cy), 0, 0, 1);
  // The depth range of vkloco's SLAM (SlamOptions' defaults); the rest as OpenCV sets it.
  const slam::SlamOptions slam_defaults;
  const cv::Ptr<cv::rgbd::RgbdICPOdometry> odometry = cv::rgbd::RgbdICPOdometry::create(
      K, float(slam_defaults.min_depth_m), float(slam_defaults.max_depth_m));
  MethodRun run;
  Eigen::Isometry3d w_T_c = Eigen::Isometry3d::Identity();
  const cv::Mat none;
  failures = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if (f > 0) {
      cv::Mat Rt;
      const auto start = std::chrono::steady_clock::now();
      const bool ok = odometry->compute(frames[f - 1].gray, frames[f - 1].depth_m, none, frames[f].gray,
                                        frames[f].depth_m, none, Rt);
      run.ms.push_back(ms_since(start));
      if (ok) {
        Eigen::Matrix4d cur_T_prev;
        for (int r = 0; r < 4; ++r) {
          for (int c = 0; c < 4; ++c) cur_T_prev(r, c) = Rt.at<double>(r, c);
        }
        w_T_c = w_T_c * Eigen::Isometry3d(cur_T_prev).inverse();
        ++run.tracked;
      } else {
        ++failures;
      }
    }
    run.trajectory.push_back({frames[f].timestamp_s, w_T_c * source.input().c_T_depth()});
  }
  return run;
}

std::string metres_text(const std::optional<double>& m) {
  if (!m) return "       -";
  char text[32];
  std::snprintf(text, sizeof text, "%8.4f", *m);
  return text;
}

int run_bench_slam(const BenchSlamOptions& o, const GlobalOptions& global) {
  check_slam_source_options(o.source);
  SlamSource source(o.source, global);
  if (source.sequence().groundtruth.empty()) {
    throw Error(o.source.sequence + ": no groundtruth.txt; bench slam scores both methods against it");
  }
  if (source.frame_count() < 2) throw Error(o.source.sequence + ": bench slam needs at least 2 frames");
  const camera::Intrinsics& camera = source.input().camera();
  std::fprintf(stderr, "bench slam: reading %zu frames of %s\n", source.frame_count(), o.source.sequence.c_str());
  // Read (and masked) before either method runs, so that neither pays for the files.
  std::vector<slam::RgbdFrame> frames;
  frames.reserve(source.frame_count());
  for (std::size_t f = 0; f < source.frame_count(); ++f) frames.push_back(source.frame(f));

  std::fprintf(stderr, "bench slam: vkloco SLAM (mapping%s)\n", o.deterministic ? ", deterministic" : "");
  slam::SlamStats stats;
  MethodRun vkloco = run_vkloco(source, frames, o.deterministic, stats);
  vkloco.ate_m = ate_rmse_m(source.sequence(), vkloco.trajectory);
  std::fprintf(stderr, "bench slam: OpenCV RgbdICPOdometry, frame to frame\n");
  std::size_t opencv_failures = 0;
  MethodRun opencv = run_opencv(source, frames, opencv_failures);
  opencv.ate_m = ate_rmse_m(source.sequence(), opencv.trajectory);

  const bool distorted = camera.model != camera::LensModel::pinhole;
  std::printf("vkloco bench slam on %s: %zu frames, %dx%d %s camera%s\n", o.source.sequence.c_str(), frames.size(),
              camera.width, camera.height, std::string(slam_input::to_string(source.input().registration())).c_str(),
              source.masking() ? ", objects masked" : "");
  std::printf("  %-34s %8s  %9s  %9s  %s\n", "method", "ATE m", "ms median", "ms p95", "frames with a pose");
  std::printf("  %-34s %s  %9.2f  %9.2f  %zu/%zu tracked (%zu keyframes, %zu loop closures, %zu relocalizations)\n",
              "vkloco SLAM", metres_text(vkloco.ate_m).c_str(), percentile(vkloco.ms, 0.5),
              percentile(vkloco.ms, 0.95), vkloco.trajectory.size(), frames.size(), std::size_t(stats.keyframes),
              std::size_t(stats.loop_closures), std::size_t(stats.relocalizations));
  std::printf("  %-34s %s  %9.2f  %9.2f  %zu/%zu pairs solved (a failed pair keeps the last pose)\n",
              "OpenCV RgbdICPOdometry (chained)", metres_text(opencv.ate_m).c_str(), percentile(opencv.ms, 0.5),
              percentile(opencv.ms, 0.95), opencv.tracked, frames.size() - 1);
  std::printf("  (vkloco's final bundle adjustment of the whole map, after the last frame: %.0f ms)\n", vkloco.final_ms);
  if (distorted) {
    std::printf("  (RgbdICPOdometry models no lens distortion: it got the camera's pinhole part)\n");
  }
  const auto number_or_null = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  const nlohmann::json line{{"ate_m", number_or_null(vkloco.ate_m)},
                            {"ms_median", percentile(vkloco.ms, 0.5)},
                            {"ms_p95", percentile(vkloco.ms, 0.95)},
                            {"tracked_frames", stats.tracked_frames},
                            {"keyframes", stats.keyframes},
                            {"loop_closures", stats.loop_closures},
                            {"final_optimization_ms", vkloco.final_ms},
                            {"opencv_ate_m", number_or_null(opencv.ate_m)},
                            {"opencv_ms_median", percentile(opencv.ms, 0.5)},
                            {"opencv_failures", opencv_failures},
                            {"frames", frames.size()}};
  std::printf("%s\n", line.dump().c_str());
  return 0;
}

}  // namespace

void add_bench_slam_command(CLI::App& bench, const GlobalOptions& global, Run& run) {
  auto o = std::make_shared<BenchSlamOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "slam", "vkloco's SLAM beside OpenCV's frame-to-frame RgbdICPOdometry on a sequence with ground truth");
  cmd->footer(
      "Both methods get the same frames (as `vkloco slam` makes them: registered or rectified, masked\n"
      "with --mask-models), read before either runs. vkloco's SLAM maps from nothing; OpenCV contrib's\n"
      "cv::rgbd::RgbdICPOdometry (its defaults, the SLAM's depth range) solves each pair of consecutive\n"
      "frames and the relative poses are chained. ATE (RMSE, rigid alignment) against groundtruth.txt and\n"
      "the median time of Slam::track and of RgbdICPOdometry::compute per frame; the SLAM's final bundle\n"
      "adjustment (Slam::optimize) after the last frame is timed apart. Ends with one JSON line.");
  add_slam_source_options(*cmd, o->source);
  cmd->add_flag("--deterministic", o->deterministic, "every SLAM optimization in the calling thread, in order (repeatable poses)");
  cmd->callback([&run, &global, o] { run = [&global, o] { return run_bench_slam(*o, global); }; });
}

}  // namespace vkloco::cli
