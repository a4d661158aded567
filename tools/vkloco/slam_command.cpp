// `vkloco slam`: the keyframe RGB-D SLAM over a sequence folder (DESIGN.md, "SLAM"), in one
// of its three modes; writes the trajectory, the map, a summary and a top view.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "run_outputs.hpp"
#include "slam_source.hpp"
#include "vkloco/error.hpp"
#include "vkloco/eval/trajectory_metrics.hpp"
#include "vkloco/files/files.hpp"
#include "vkloco/io/image.hpp"
#include "vkloco/io/trajectory.hpp"
#include "vkloco/slam/map_file.hpp"
#include "vkloco/slam/slam.hpp"
#include "vkloco/top_view/top_view.hpp"

namespace vkloco::cli {
namespace {

namespace fs = std::filesystem;

struct SlamCommandOptions {
  SlamSourceOptions source;
  std::string map;
  std::string mode = "mapping";
  bool deterministic = false;
  std::string out;
  bool overwrite = false;
  bool no_final_optimization = false;
};

// The mode, and the map it needs or refuses. Errors that need no file come first, so that a
// wrong command line is told before the sequence is read.
slam::Mode checked_mode(const SlamCommandOptions& o) {
  if (o.mode != "mapping" && o.mode != "localization" && o.mode != "map-localize") {
    throw Error("--mode must be mapping, localization or map-localize, got '" + o.mode + "'");
  }
  const slam::Mode mode = slam::parse_mode(o.mode);
  if (mode == slam::Mode::mapping && !o.map.empty()) {
    throw Error("--map is the prior map of --mode localization or map-localize; mapping starts from an empty map "
                "and writes it to OUT/map.db");
  }
  if (mode != slam::Mode::mapping && o.map.empty()) {
    throw Error("--mode " + o.mode + " needs --map FILE, a map that `vkloco slam --mode mapping` wrote");
  }
  std::error_code error;
  if (!o.map.empty() && !fs::is_regular_file(o.map, error)) throw Error(o.map + ": no such map file");
  return mode;
}

void check_output_folder(const SlamCommandOptions& o) {
  std::error_code error;
  if (!o.map.empty() && fs::exists(fs::path(o.out) / "map.db", error) &&
      fs::equivalent(fs::path(o.out) / "map.db", o.map, error)) {
    throw Error(o.out + "/map.db is the --map file itself; the prior map is never written: choose another --out");
  }
  if (!o.overwrite && fs::is_directory(o.out, error) && !fs::is_empty(o.out, error)) {
    throw Error(o.out + ": the output folder is not empty; choose another --out or pass --overwrite");
  }
  fs::create_directories(o.out, error);
  if (error) throw Error(o.out + ": cannot create the output folder: " + error.message());
}

// The positions of the map's keyframes, as poses of the depth camera, by layer.
void add_keyframes(top_view::TopViewScene& scene, const slam::Map& map, const Eigen::Isometry3d& c_T_depth) {
  for (const slam::Keyframe& keyframe : map.keyframes) {
    const Eigen::Vector3d p = (keyframe.w_T_c * c_T_depth).translation();
    (keyframe.layer == slam::Layer::prior ? scene.keyframes_w : scene.temporary_keyframes_w).push_back(p);
  }
}

int run_slam(const SlamCommandOptions& o, const GlobalOptions& global) {
  check_slam_source_options(o.source);
  const slam::Mode mode = checked_mode(o);
  SlamSource source(o.source, global);
  check_output_folder(o);
  std::optional<slam::Map> prior;
  if (mode != slam::Mode::mapping) prior = slam::load_map(o.map);
  slam::Slam slam = slam::Slam::create(source.input().camera(),
                                       {.mode = mode, .deterministic = o.deterministic}, std::move(prior));

  const std::vector<double> frame_ms = track_all_frames(source, slam, "slam");
  // The whole map's bundle adjustment as the run ends (not in localization, whose map is
  // fixed), timed apart from the frames.
  double final_optimization_ms = 0.0;
  if (mode != slam::Mode::localization && !o.no_final_optimization) {
    const auto before = std::chrono::steady_clock::now();
    slam.optimize();
    final_optimization_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - before).count();
  }
  const std::vector<io::StampedPose> trajectory = source.depth_trajectory(slam.trajectory());
  const slam::SlamStats stats = slam.stats();
  const slam::Map map = slam.map();

  const fs::path out(o.out);
  RunOutputs outputs;
  io::write_tum_trajectory(out / "trajectory.txt", trajectory, "depth camera in the map");
  outputs.add(out / "trajectory.txt");
  // Localization never changes the map: nothing to write. Map-localize writes the prior
  // with the temporary layer it added, to a new file; the --map file is only read.
  const bool writes_map = mode != slam::Mode::localization;
  // The map is not among the outputs a failure removes: whole by itself (save_map is
  // atomic), it is the run's costliest result.
  if (writes_map) slam::save_map(map, out / "map.db");

  nlohmann::json summary{{"sequence", o.source.sequence},
                         {"mode", o.mode},
                         {"deterministic", o.deterministic},
                         {"registration", std::string(slam_input::to_string(source.input().registration()))},
                         {"camera", {{"width", source.input().camera().width},
                                     {"height", source.input().camera().height},
                                     {"fx", source.input().camera().fx},
                                     {"fy", source.input().camera().fy},
                                     {"cx", source.input().camera().cx},
                                     {"cy", source.input().camera().cy}}},
                         {"frames", stats.frames},
                         {"frames_without_rgb", source.frames_without_rgb()},
                         {"tracked_frames", stats.tracked_frames},
                         {"lost_frames", stats.lost_frames},
                         {"keyframes", stats.keyframes},
                         {"loop_closures", stats.loop_closures},
                         {"refused_loops", stats.refused_loops},
                         {"relocalizations", stats.relocalizations},
                         {"poses", trajectory.size()},
                         {"ms_median", percentile(frame_ms, 0.5)},
                         {"ms_p95", percentile(frame_ms, 0.95)},
                         {"final_optimization_ms", final_optimization_ms},
                         {"gravity", source.sequence().imu.empty()
                                         ? "none (no imu.txt)"
                                         : "none (imu.txt read, " + std::to_string(source.sequence().imu.size()) +
                                               " samples; the SLAM has no gravity prior yet)"},
                         {"trajectory", (out / "trajectory.txt").string()},
                         {"map", writes_map ? nlohmann::json((out / "map.db").string()) : nlohmann::json(nullptr)}};
  if (!o.map.empty()) summary["prior_map"] = o.map;
  if (source.masking()) {
    nlohmann::json masks = nlohmann::json::array();
    for (const slam_input::MaskedObjectCounts& c : source.mask_counts()) {
      masks.push_back({{"name", c.name},
                       {"masked_frames", c.masked_frames},
                       {"unposed_frames", c.unposed_frames},
                       {"masked_pixels", c.masked_pixels}});
    }
    summary["masks"] = masks;
    summary["mask_margin_px"] = o.source.mask_margin_px;
    summary["masked_depth_pixels"] = source.masked_pixels();
  }

  top_view::TopViewScene scene{.title = "vkloco slam " + o.mode + ": " + fs::path(o.source.sequence).filename().string()};
  for (const io::StampedPose& p : trajectory) scene.trajectory_w.push_back(p.pose.translation());
  add_keyframes(scene, map, source.input().c_T_depth());
  std::string ate_text = source.sequence().groundtruth.empty() ? "no ground truth"
                         : trajectory.size() < 3                ? "too few poses to score against the ground truth"
                                                                : "no ground truth at the poses' stamps";
  if (const std::optional<double> ate = ate_rmse_m(source.sequence(), trajectory)) {
    summary["ate_m"] = *ate;
    const eval::AteResult result = eval::absolute_trajectory_error(source.sequence().groundtruth, trajectory);
    const Eigen::Isometry3d est_T_ref = result.ref_T_est.inverse();
    for (const io::StampedPose& p : source.sequence().groundtruth) {
      if (p.timestamp_s >= trajectory.front().timestamp_s - 0.02 && p.timestamp_s <= trajectory.back().timestamp_s + 0.02) {
        scene.reference_w.push_back(est_T_ref * p.pose.translation());
      }
    }
    scene.reference_label = "ground truth (aligned)";
    char text[64];
    std::snprintf(text, sizeof text, "ATE %.4f m", *ate);
    ate_text = text;
  }
  io::write_color_png(out / "top_view.png", top_view::draw_top_view(scene));
  outputs.add(out / "top_view.png");
  files::write_file_atomically(out / "summary.json", summary.dump(2) + "\n");
  outputs.keep();

  std::printf("slam %s: %zu frames of %s, %zu tracked, %zu lost, %zu keyframes, %zu loop closures, %zu "
              "relocalizations, %.2f ms median / %.2f ms p95 per frame, %s; wrote %s\n",
              o.mode.c_str(), std::size_t(stats.frames), o.source.sequence.c_str(), std::size_t(stats.tracked_frames),
              std::size_t(stats.lost_frames), std::size_t(stats.keyframes), std::size_t(stats.loop_closures),
              std::size_t(stats.relocalizations), percentile(frame_ms, 0.5), percentile(frame_ms, 0.95),
              ate_text.c_str(), o.out.c_str());
  if (global.json) std::printf("%s\n", summary.dump().c_str());
  return 0;
}

}  // namespace

void add_slam_command(CLI::App& app, const GlobalOptions& global, Run& run) {
  auto o = std::make_shared<SlamCommandOptions>();
  CLI::App* cmd = app.add_subcommand("slam", "Keyframe RGB-D SLAM over a sequence: map, localize, or both");
  cmd->footer(
      "Modes: mapping builds a map from nothing (OUT/map.db); localization tracks in the --map file\n"
      "without changing it (no map is written); map-localize keeps the --map file's keyframes fixed,\n"
      "adds a temporary layer linked to them and writes both to OUT/map.db (the --map file is only\n"
      "read). Frames: every depth frame with a colour frame within 20 ms. Registered data (one camera\n"
      "for depth and colour, as TUM's) are used as they are; otherwise the depth is rectified into an\n"
      "undistorted pinhole of the colour camera (--rgb-size). Objects given by --mask-models and\n"
      "--mask-trajectories are rendered at their poses and the depth zeroed on them (dilated by\n"
      "--mask-margin-px) before rectification. Writes OUT/trajectory.txt (TUM, the depth camera in the\n"
      "map, a line per frame with a pose, stamped with the colour image's instant, which the features\n"
      "give; each feature's depth is read where the motion puts it at the depth's own instant),\n"
      "OUT/map.db, OUT/summary.json (frames, tracked_frames,\n"
      "lost_frames, keyframes, loop_closures, refused_loops (loops beyond the walk's drift: a look-alike place), relocalizations, ms_median, ms_p95 of Slam::track, ate_m\n"
      "with groundtruth.txt) and OUT/top_view.png. After the last frame the whole map is bundle-adjusted\n"
      "(Slam::optimize, final_optimization_ms; not in localization).");
  add_slam_source_options(*cmd, o->source);
  cmd->add_option("--mode", o->mode, "mapping, localization or map-localize")->capture_default_str();
  cmd->add_option("--map", o->map, "prior map (localization, map-localize); never written");
  cmd->add_flag("--deterministic", o->deterministic,
                "every optimization in the calling thread, in order: two runs give identical files");
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->add_flag("--overwrite", o->overwrite, "write into a non-empty output folder");
  cmd->add_flag("--no-final-optimization", o->no_final_optimization,
                "skip the bundle adjustment of the whole map after the last frame (mapping, map-localize)");
  cmd->callback([&run, &global, o] { run = [&global, o] { return run_slam(*o, global); }; });
}

}  // namespace vkloco::cli
