// `vkloco map`: the enriched map (paper III-C1; DESIGN.md, "SLAM"). `map build` is the
// SLAM's mapping mode over a hand-held walk, then a bundle adjustment of the whole map, the
// dense cloud fused from the keyframes' depth, the floor, and the map moved onto it (z up,
// the floor at z = 0): one SLAM run, not two.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "map_metadata.hpp"
#include "progress.hpp"
#include "slam_source.hpp"
#include "vkloco/camera/ray_table.hpp"
#include "vkloco/error.hpp"
#include "vkloco/eval/trajectory_metrics.hpp"
#include "vkloco/slam/dense_cloud.hpp"
#include "vkloco/slam/dense_refinement.hpp"
#include "vkloco/slam/enrichment.hpp"
#include "vkloco/slam/ground_plane.hpp"
#include "vkloco/slam/machine_registration.hpp"
#include "vkloco/slam/map_file.hpp"
#include "vkloco/slam/slam.hpp"
#include "vkloco/io/image.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/top_view/top_view.hpp"

namespace vkloco::cli {
namespace {

namespace fs = std::filesystem;

struct MapBuildOptions {
  SlamSourceOptions source;
  std::string out;
  std::string ply;  // empty: beside --out, with the extension .ply
  double voxel_m = 0.02;
  double max_depth_m = 2.5;
  bool deterministic = false;
  bool overwrite = false;
  bool no_dense_refinement = false;
};

fs::path ply_path(const MapBuildOptions& o) { return o.ply.empty() ? fs::path(o.out).replace_extension(".ply") : fs::path(o.ply); }

void check_build_options(const MapBuildOptions& o) {
  check_slam_source_options(o.source);
  if (!(o.voxel_m >= 0.005 && o.voxel_m <= 0.5)) throw Error("--voxel-m must be within 0.005-0.5 m");
  if (!(o.max_depth_m > 0.1)) throw Error("--max-depth-m must be > 0.1 m");
  std::error_code error;
  for (const fs::path& file : {fs::path(o.out), ply_path(o)}) {
    if (fs::is_directory(file, error)) throw Error(file.string() + " is a folder; --out and --ply name files");
    if (!o.overwrite && fs::exists(file, error)) {
      throw Error(file.string() + ": the file exists; choose another name or pass --overwrite");
    }
    const fs::path parent = fs::absolute(file, error).parent_path();
    if (!fs::is_directory(parent, error)) throw Error(file.string() + ": no such folder " + parent.string());
  }
  if (fs::absolute(o.out) == fs::absolute(ply_path(o))) throw Error("--out and --ply name the same file");
}

// The depth camera's pose at time t from the trajectory (sorted by time): the nearest pose
// within 20 ms, none otherwise.
std::optional<Eigen::Isometry3d> pose_near(const std::vector<io::StampedPose>& trajectory, double t_s) {
  const auto it = std::lower_bound(trajectory.begin(), trajectory.end(), t_s,
                                   [](const io::StampedPose& p, double t) { return p.timestamp_s < t; });
  const io::StampedPose* best = nullptr;
  if (it != trajectory.end()) best = &*it;
  if (it != trajectory.begin() && (!best || t_s - std::prev(it)->timestamp_s < best->timestamp_s - t_s)) {
    best = &*std::prev(it);
  }
  if (!best || std::abs(best->timestamp_s - t_s) > 0.02) return std::nullopt;
  return best->pose;
}

// Up in the SLAM's world from the IMU (imu.txt and the calibration's imu_T_depth), through
// the depth camera's poses.
std::optional<slam::GravityEstimate> imu_gravity(const io::Sequence& sequence, const std::vector<io::StampedPose>& w_T_depth) {
  if (sequence.imu.empty() || !sequence.calibration.imu_T_depth) return std::nullopt;
  const Eigen::Matrix3d depth_R_imu = sequence.calibration.imu_T_depth->linear().transpose();
  std::vector<slam::SpecificForce> forces;
  for (const io::ImuSample& s : sequence.imu) {
    if (const std::optional<Eigen::Isometry3d> pose = pose_near(w_T_depth, s.timestamp_s)) {
      forces.push_back({.force_w = pose->linear() * depth_R_imu * s.accel_mps2});
    }
  }
  return slam::estimate_gravity(forces);
}

// The frame of each keyframe, in the map's order.
std::vector<std::size_t> keyframe_frames(const SlamSource& source, const slam::Map& map) {
  std::map<double, std::size_t> frame_at_instant;
  for (std::size_t f = 0; f < source.frame_count(); ++f) frame_at_instant[source.frame_instant_s(f)] = f;
  std::vector<std::size_t> frames;
  for (const slam::Keyframe& k : map.keyframes) {
    const auto it = frame_at_instant.find(k.timestamp_s);
    if (it == frame_at_instant.end()) {
      throw Error("map build: keyframe " + std::to_string(k.id) + " has no frame at its instant (an internal error)");
    }
    frames.push_back(it->second);
  }
  return frames;
}

// The keyframes' poses refined with their depth: every second pixel's point within
// --max-depth-m, in the SLAM's camera.
slam::DenseRefinementStats refine_with_depth(SlamSource& source, slam::Map& map, const std::vector<std::size_t>& frames,
                                              const MapBuildOptions& o) {
  const camera::RayTable rays(source.sequence().calibration.depth);
  const Eigen::Isometry3d c_T_depth = source.input().c_T_depth();
  std::vector<std::vector<Eigen::Vector3f>> points_c;
  for (std::size_t frame : frames) {
    const std::vector<float> depth = source.masked_depth_m(frame);
    std::vector<Eigen::Vector3f>& points = points_c.emplace_back();
    for (int v = 0; v < rays.height(); v += 2) {
      for (int u = 0; u < rays.width(); u += 2) {
        const auto ray = rays.ray(u, v);
        const double d = depth[std::size_t(v) * std::size_t(rays.width()) + std::size_t(u)];
        if (!ray || !(d > 0.0) || d > o.max_depth_m) continue;
        points.push_back((c_T_depth * Eigen::Vector3d(ray->x() * d, ray->y() * d, d)).cast<float>());
      }
    }
  }
  return slam::refine_keyframes(map, points_c);
}

// Frames (depth camera poses) moved as the latest keyframe at or before each was moved
// (`before` and `after` in the same order).
void move_with_keyframes(std::vector<io::StampedPose>& frames, const std::vector<slam::Keyframe>& before,
                         const std::vector<slam::Keyframe>& after) {
  std::size_t k = 0;
  for (io::StampedPose& f : frames) {
    while (k + 1 < before.size() && before[k + 1].timestamp_s <= f.timestamp_s) ++k;
    const Eigen::Isometry3d correction = after[k].w_T_c * before[k].w_T_c.inverse();
    f.pose = correction * f.pose;
  }
}

// Fuses the depth of every keyframe at its optimized pose.
slam::DenseCloud fuse_keyframes(SlamSource& source, const slam::Map& map, const std::vector<std::size_t>& frames,
                                const MapBuildOptions& o) {
  const camera::RayTable rays(source.sequence().calibration.depth);
  slam::CloudFusion fusion({.voxel_m = o.voxel_m, .max_depth_m = o.max_depth_m});
  const Progress progress("fuse", int(map.keyframes.size()));
  const auto start = std::chrono::steady_clock::now();
  int done = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    fusion.add_depth(rays, source.masked_depth_m(frames[i]), map.keyframes[i].w_T_c * source.input().c_T_depth());
    progress.frame_done(++done, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return fusion.cloud();
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

// Where the sequence has ground truth: the map's frame in the ground truth's world
// (the trajectory aligned onto it) and, for each object of objects.txt, its pose there
// (from its first stamp that has a ground-truth camera pose), kept in the map's metadata
// so that `map register` can score itself.
void add_ground_truth(slam::Map& map, const io::Sequence& sequence, const std::vector<io::StampedPose>& trajectory,
                      nlohmann::json& summary) {
  if (sequence.groundtruth.empty() || eval::associate(sequence.groundtruth, trajectory, 0.02).size() < 3) return;
  const eval::AteResult ate = eval::absolute_trajectory_error(sequence.groundtruth, trajectory);
  summary["ate_m"] = ate.translation_m.rmse;
  set_metadata_pose(map, kGroundTruthTMap, ate.ref_T_est);
  std::map<std::string, bool> done;
  for (const io::StampedObjectPose& o : sequence.objects) {
    if (done[o.name]) continue;
    if (const std::optional<Eigen::Isometry3d> w_T_c = pose_near(sequence.groundtruth, o.timestamp_s)) {
      set_metadata_pose(map, ground_truth_object_key(o.name), *w_T_c * o.c_T_o);
      done[o.name] = true;
    }
  }
}

int run_map_build(const MapBuildOptions& o, const GlobalOptions& global) {
  check_build_options(o);
  SlamSource source(o.source, global);
  slam::Slam slam = slam::Slam::create(source.input().camera(), {.mode = slam::Mode::mapping, .deterministic = o.deterministic});
  const std::vector<double> frame_ms = track_all_frames(source, slam, "map build");
  const auto optimize_start = std::chrono::steady_clock::now();
  slam.optimize();
  const double optimization_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - optimize_start).count();
  const slam::SlamStats stats = slam.stats();
  slam::Map map = slam.map();
  if (map.keyframes.empty()) throw Error(o.source.sequence + ": the SLAM made no keyframe: no map to build");
  // Every frame's pose, for the IMU's gravity, moved with the keyframes' refinement.
  std::vector<io::StampedPose> frame_trajectory = source.depth_trajectory(slam.trajectory());

  // Each keyframe's frame, for its depth (the refinement keeps the keyframes' order).
  const std::vector<std::size_t> keyframe_at = keyframe_frames(source, map);
  std::optional<slam::DenseRefinementStats> refinement;
  double refinement_ms = 0.0;
  if (!o.no_dense_refinement) {
    const std::vector<slam::Keyframe> before = map.keyframes;
    const auto refine_start = std::chrono::steady_clock::now();
    refinement = refine_with_depth(source, map, keyframe_at, o);
    refinement_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - refine_start).count();
    move_with_keyframes(frame_trajectory, before, map.keyframes);
  }
  // Scored and moved onto the floor by the keyframes: the frames' poses are the SLAM's,
  // before the dense refinement.
  std::vector<slam::FramePose> keyframe_poses;
  for (const slam::Keyframe& k : map.keyframes) keyframe_poses.push_back({k.timestamp_s, k.w_T_c, slam::TrackingState::tracking});
  std::vector<io::StampedPose> trajectory = source.depth_trajectory(keyframe_poses);

  const auto fuse_start = std::chrono::steady_clock::now();
  map.enrichment.cloud = fuse_keyframes(source, map, keyframe_at, o);
  const double fuse_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - fuse_start).count();

  const std::optional<slam::GravityEstimate> gravity = imu_gravity(source.sequence(), frame_trajectory);
  const Eigen::Vector3d up_w = gravity ? gravity->up_w : slam::up_from_cameras(map);
  slam::GroundPlane ground = slam::fit_ground_plane(map.enrichment.cloud, up_w);
  if (gravity) ground.gravity_angle_rad = std::acos(std::clamp(ground.normal_w.dot(gravity->up_w), -1.0, 1.0));
  map.enrichment.ground = ground;
  const Eigen::Isometry3d floor_T_w = slam::floor_frame(ground, map.keyframes.front().w_T_c);
  slam::transform_map(map, floor_T_w);
  for (io::StampedPose& p : trajectory) p.pose = floor_T_w * p.pose;

  nlohmann::json summary{{"sequence", o.source.sequence},
                         {"map", o.out},
                         {"ply", ply_path(o).string()},
                         {"frames", stats.frames},
                         {"tracked_frames", stats.tracked_frames},
                         {"lost_frames", stats.lost_frames},
                         {"keyframes", map.keyframes.size()},
                         {"points", map.points.size()},
                         {"loop_closures", stats.loop_closures},
                         {"refused_loops", stats.refused_loops},
                         {"relocalizations", stats.relocalizations},
                         {"ms_median", percentile(frame_ms, 0.5)},
                         {"final_optimization_ms", optimization_ms},
                         {"dense_refinement", refinement ? nlohmann::json{{"constraints", refinement->constraints},
                                                                          {"max_correction_m", refinement->max_correction_m},
                                                                          {"max_correction_deg",
                                                                           refinement->max_correction_rad * 180.0 / M_PI},
                                                                          {"ms", refinement_ms}}
                                                         : nlohmann::json(nullptr)},
                         {"fusion_ms", fuse_ms},
                         {"cloud_points", map.enrichment.cloud.points_w.size()},
                         {"voxel_m", o.voxel_m},
                         {"ground", {{"inliers", ground.inliers}, {"rms_m", ground.rms_m}}},
                         {"up_from", gravity ? "imu" : "cameras"}};
  if (gravity) {
    summary["ground"]["gravity_angle_deg"] = *ground.gravity_angle_rad * 180.0 / M_PI;
    summary["gravity"] = {{"samples", gravity->samples}, {"consistency", gravity->consistency}};
  }
  add_ground_truth(map, source.sequence(), trajectory, summary);
  map.metadata["source_sequence"] = o.source.sequence;
  map.metadata["built_by"] = "vkloco map build";

  slam::save_map(map, o.out);
  slam::write_cloud_ply(map.enrichment.cloud, ply_path(o));

  const std::string ate = summary.contains("ate_m") ? ", ATE " + std::to_string(summary["ate_m"].get<double>()) + " m" : "";
  std::printf("map build: %zu frames of %s, %zu tracked, %zu keyframes, %zu loop closures (%zu refused)%s; cloud %zu points "
              "(%.3f m voxels); floor from %zu points, RMS %.1f mm, up from %s%s; wrote %s and %s\n",
              std::size_t(stats.frames), o.source.sequence.c_str(), std::size_t(stats.tracked_frames),
              map.keyframes.size(), std::size_t(stats.loop_closures), std::size_t(stats.refused_loops), ate.c_str(), map.enrichment.cloud.points_w.size(),
              o.voxel_m, std::size_t(ground.inliers), ground.rms_m * 1000.0, gravity ? "the IMU" : "the cameras",
              gravity ? (" (" + std::to_string(angle_deg(ground.normal_w, gravity->up_w)).substr(0, 4) +
                         " deg from the floor's normal)").c_str()
                      : "",
              o.out.c_str(), ply_path(o).string().c_str());
  if (global.json) std::printf("%s\n", summary.dump().c_str());
  return 0;
}

void add_map_build_command(CLI::App& map, const GlobalOptions& global, Run& run) {
  auto o = std::make_shared<MapBuildOptions>();
  CLI::App* cmd = map.add_subcommand("build", "Build an enriched map from a hand-held mapping walk");
  cmd->footer(
      "The SLAM's mapping mode over the walk (every depth frame with a colour frame within 20 ms), then a\n"
      "bundle adjustment of the whole map, a dense refinement of the keyframes' poses (point-to-plane ICP\n"
      "between overlapping keyframes' depth, in a pose graph), the dense cloud fused from the keyframes'\n"
      "depth (voxel means of the points within --max-depth-m, normals facing the cameras), and the floor:\n"
      "the lowest near-horizontal plane of the cloud (RANSAC, then least squares), with up from the\n"
      "IMU's gravity where the sequence has imu.txt, from the cameras otherwise. The map is then moved\n"
      "onto the floor: z up, the floor at z = 0, the origin below the first keyframe, x along its view.\n"
      "Writes the map (--out, SQLite) and its cloud as PLY (--ply, default beside the map). With\n"
      "groundtruth.txt, the map's frame in the ground truth's world and each objects.txt object's pose\n"
      "are kept in the map, for `map register` to report its error; ate_m is over the keyframes.");
  add_slam_source_options(*cmd, o->source);
  cmd->add_option("--out", o->out, "the map file to write (SQLite)")->required();
  cmd->add_option("--ply", o->ply, "the dense cloud's PLY file (default: --out with the extension .ply)");
  cmd->add_option("--voxel-m", o->voxel_m, "the dense cloud's voxel, metres")->capture_default_str();
  cmd->add_option("--max-depth-m", o->max_depth_m, "depth beyond this stays out of the dense cloud, metres")
      ->capture_default_str();
  cmd->add_flag("--deterministic", o->deterministic,
                "every optimization in the calling thread, in order: two runs give identical files");
  cmd->add_flag("--overwrite", o->overwrite, "replace existing --out and --ply files");
  cmd->add_flag("--no-dense-refinement", o->no_dense_refinement,
                "keep the SLAM's keyframe poses (no ICP between overlapping keyframes' depth)");
  cmd->callback([&run, &global, o] { run = [&global, o] { return run_map_build(*o, global); }; });
}

struct MapShowOptions {
  std::string map;
  std::string png;
};

double yaw_deg(const Eigen::Isometry3d& pose) {
  return std::atan2(pose.linear()(1, 0), pose.linear()(0, 0)) * 180.0 / M_PI;
}

struct MapCounts {
  std::size_t prior_keyframes = 0;
  std::size_t loop_links = 0;
};

MapCounts count(const slam::Map& map) {
  MapCounts c;
  for (const slam::Keyframe& k : map.keyframes) c.prior_keyframes += k.layer == slam::Layer::prior ? 1 : 0;
  for (const slam::Link& l : map.links) c.loop_links += l.kind == slam::LinkKind::loop ? 1 : 0;
  return c;
}

// "x 1.234 y ... m, yaw ... deg, within 5.0 cm / 4.4 deg": a waypoint's place in the map.
std::string waypoint_text(const slam::Waypoint& w) {
  const Eigen::Vector3d t = w.map_T_waypoint.translation();
  char text[160];
  std::snprintf(text, sizeof text, "%-9s x %.3f y %.3f z %.3f m, yaw %.2f deg, within %.1f cm / %.1f deg",
                std::string(slam::to_string(w.kind)).c_str(), t.x(), t.y(), t.z(), yaw_deg(w.map_T_waypoint),
                100.0 * w.tolerance_m, w.tolerance_rad * 180.0 / M_PI);
  return text;
}

nlohmann::json map_json(const slam::Map& map, const std::string& file) {
  const slam::Enrichment& e = map.enrichment;
  const auto [prior, loops] = count(map);
  nlohmann::json out{{"map", file},
                     {"camera", {{"model", std::string(camera::to_string(map.camera.model))},
                                 {"width", map.camera.width},
                                 {"height", map.camera.height}}},
                     {"keyframes", map.keyframes.size()},
                     {"prior_keyframes", prior},
                     {"points", map.points.size()},
                     {"links", map.links.size()},
                     {"loop_links", loops},
                     {"cloud_points", e.cloud.points_w.size()},
                     {"voxel_m", e.cloud.voxel_m},
                     {"metadata", map.metadata}};
  if (e.ground) {
    out["ground"] = {{"normal", {e.ground->normal_w.x(), e.ground->normal_w.y(), e.ground->normal_w.z()}},
                     {"offset_m", e.ground->offset_m},
                     {"rms_m", e.ground->rms_m},
                     {"inliers", e.ground->inliers},
                     {"gravity_angle_rad", e.ground->gravity_angle_rad ? nlohmann::json(*e.ground->gravity_angle_rad)
                                                                       : nlohmann::json(nullptr)}};
  }
  out["machines"] = nlohmann::json::array();
  for (const slam::Machine& m : e.machines) {
    out["machines"].push_back({{"name", m.name},
                               {"model", m.model},
                               {"map_T_machine", pose_json(m.map_T_machine)},
                               {"fitness", m.fitness},
                               {"rmse_m", m.rmse_m}});
  }
  out["waypoints"] = nlohmann::json::array();
  for (const slam::Waypoint& w : e.waypoints) {
    out["waypoints"].push_back({{"machine", w.machine},
                                {"name", w.name},
                                {"kind", std::string(slam::to_string(w.kind))},
                                {"map_T_waypoint", pose_json(w.map_T_waypoint)},
                                {"tolerance_m", w.tolerance_m},
                                {"tolerance_rad", w.tolerance_rad}});
  }
  return out;
}

void print_map(const slam::Map& map, const std::string& file) {
  const slam::Enrichment& e = map.enrichment;
  const auto [prior, loops] = count(map);
  std::printf("%s: camera %s %dx%d; %zu keyframes (%zu prior), %zu map points, %zu links (%zu loop closures)\n",
              file.c_str(), std::string(camera::to_string(map.camera.model)).c_str(), map.camera.width,
              map.camera.height, map.keyframes.size(), prior, map.points.size(), map.links.size(), loops);
  if (e.cloud.points_w.empty()) {
    std::printf("  dense cloud: none (a map from `vkloco slam`; `vkloco map build` makes one)\n");
  } else {
    std::printf("  dense cloud: %zu points, %.1f cm voxels\n", e.cloud.points_w.size(), 100.0 * e.cloud.voxel_m);
  }
  if (e.ground) {
    const slam::GroundPlane& g = *e.ground;
    std::printf("  floor: normal (%.4f, %.4f, %.4f), offset %.4f m, %lld inliers, RMS %.1f mm", g.normal_w.x(),
                g.normal_w.y(), g.normal_w.z(), g.offset_m, static_cast<long long>(g.inliers), 1000.0 * g.rms_m);
    if (g.gravity_angle_rad) std::printf(", %.2f deg from the IMU's up", *g.gravity_angle_rad * 180.0 / M_PI);
    std::printf("\n");
  } else {
    std::printf("  floor: none\n");
  }
  std::printf("  machines: %zu\n", e.machines.size());
  for (const slam::Machine& m : e.machines) {
    const Eigen::Vector3d t = m.map_T_machine.translation();
    std::printf("    %-16s x %.3f y %.3f z %.3f m, yaw %.2f deg, fitness %.2f, RMSE %.1f mm (%s)\n", m.name.c_str(), t.x(),
                t.y(), t.z(), yaw_deg(m.map_T_machine), m.fitness, 1000.0 * m.rmse_m, m.model.c_str());
  }
  std::printf("  waypoints: %zu\n", e.waypoints.size());
  for (std::size_t i = 0; i < e.waypoints.size(); ++i) {
    const slam::Waypoint& w = e.waypoints[i];
    std::printf("    %2zu %-24s %s\n", i + 1, (w.machine + "/" + w.name).c_str(), waypoint_text(w).c_str());
  }
  for (const auto& [key, value] : map.metadata) {
    if (key.rfind("groundtruth_", 0) != 0) std::printf("  %s: %s\n", key.c_str(), value.c_str());
  }
}

// The top view of an enriched map: seen down its z (the floor's normal) where it has a
// floor, down the first camera's -y otherwise, as `vkloco slam` draws.
io::ColorImage draw_map(const slam::Map& map, const std::string& file) {
  top_view::TopViewScene scene{.title = "vkloco map: " + fs::path(file).filename().string()};
  for (const slam::Keyframe& k : map.keyframes) scene.keyframes_w.push_back(k.w_T_c.translation());
  scene.cloud_w = map.enrichment.cloud.points_w;
  for (const slam::Machine& m : map.enrichment.machines) {
    top_view::TopViewOutline outline{.label = m.name, .polygon_w = {}};
    std::error_code error;
    if (fs::is_regular_file(m.model, error)) {
      for (const Eigen::Vector3d& p : top_view::model_footprint(mesh::load_model(m.model))) {
        outline.polygon_w.push_back(m.map_T_machine * p);
      }
    } else {
      std::fprintf(stderr, "map show: %s: the model file of machine %s is gone; drawn as its origin only\n",
                   m.model.c_str(), m.name.c_str());
      outline.polygon_w.push_back(m.map_T_machine.translation());
    }
    scene.outlines.push_back(std::move(outline));
  }
  for (const slam::Waypoint& w : map.enrichment.waypoints) {
    scene.waypoints.push_back({.label = w.name, .position_w = w.map_T_waypoint.translation(), .tolerance_m = w.tolerance_m});
  }
  top_view::TopViewOptions options{.width_px = 1000, .height_px = 900, .up_w = std::nullopt};
  if (map.enrichment.ground) options.up_w = Eigen::Vector3d::UnitZ();
  return top_view::draw_top_view(scene, options);
}

int run_map_show(const MapShowOptions& o, const GlobalOptions& global) {
  const slam::Map map = slam::load_map(o.map);
  print_map(map, o.map);
  if (!o.png.empty()) {
    io::write_color_png(o.png, draw_map(map, o.map));
    std::printf("wrote %s\n", o.png.c_str());
  }
  if (global.json) std::printf("%s\n", map_json(map, o.map).dump().c_str());
  return 0;
}

void add_map_show_command(CLI::App& map, const GlobalOptions& global, Run& run) {
  auto o = std::make_shared<MapShowOptions>();
  CLI::App* cmd = map.add_subcommand("show", "Print what a map holds and draw it from above");
  cmd->add_option("map", o->map, "the map file")->required();
  cmd->add_option("--png", o->png, "draw the top view (keyframes, cloud, machines, waypoints) into this PNG");
  cmd->callback([&run, &global, o] { run = [&global, o] { return run_map_show(*o, global); }; });
}

struct MapWaypointsOptions {
  std::string map;
  std::string file;
};

int run_map_waypoints(const MapWaypointsOptions& o, const GlobalOptions& global) {
  const slam::WaypointFile file = slam::read_waypoints(o.file);
  slam::Map map = slam::load_map(o.map);
  try {
    slam::set_waypoints(map, file);
  } catch (const Error& e) {
    throw Error(o.map + ": " + e.what());
  }
  slam::save_map(map, o.map);
  // Scored where the map's walk had ground truth for the machine: each waypoint against
  // where the machine's true pose puts it.
  const std::optional<Eigen::Isometry3d> gt_T_map = metadata_pose(map, kGroundTruthTMap);
  const std::optional<Eigen::Isometry3d> gt_T_machine = metadata_pose(map, ground_truth_object_key(file.machine));
  nlohmann::json carried = nlohmann::json::array();
  std::printf("map waypoints: %zu waypoints of %s carried into %s:\n", file.waypoints.size(), file.machine.c_str(),
              o.map.c_str());
  for (const slam::Waypoint& w : map.enrichment.waypoints) {
    if (w.machine != file.machine) continue;
    const Eigen::Vector3d t = w.map_T_waypoint.translation();
    nlohmann::json entry{{"name", w.name}, {"kind", std::string(slam::to_string(w.kind))},
                         {"map_T_waypoint", pose_json(w.map_T_waypoint)}, {"tolerance_m", w.tolerance_m},
                         {"tolerance_rad", w.tolerance_rad}};
    std::string scored;
    if (gt_T_map && gt_T_machine) {
      const Eigen::Vector3d truth = (gt_T_map->inverse() * *gt_T_machine * w.machine_T_waypoint).translation();
      entry["error_m"] = (t - truth).norm();
      scored = ", " + std::to_string(1000.0 * (t - truth).norm()).substr(0, 5) + " mm from its true place";
    }
    std::printf("  %-16s %s%s\n", w.name.c_str(), waypoint_text(w).c_str(), scored.c_str());
    carried.push_back(entry);
  }
  if (global.json) std::printf("%s\n", nlohmann::json{{"machine", file.machine}, {"waypoints", carried}}.dump().c_str());
  return 0;
}

void add_map_waypoints_command(CLI::App& map, const GlobalOptions& global, Run& run) {
  auto o = std::make_shared<MapWaypointsOptions>();
  CLI::App* cmd = map.add_subcommand("waypoints", "Carry a machine's waypoints into the map and store them there");
  cmd->footer(
      "FILE holds waypoints in a machine's frame (format in slam/include/vkloco/slam/enrichment.hpp; e.g.\n"
      "assets/waypoints/unwinder.json); the machine must be registered in the map (`vkloco map register`).\n"
      "They replace that machine's earlier waypoints; the map file is rewritten atomically. Where the map's\n"
      "walk had ground truth for the machine, each waypoint's distance from its true place is reported\n"
      "(error_m in --json).");
  cmd->add_option("--map", o->map, "the map file (rewritten)")->required();
  cmd->add_option("--file", o->file, "the waypoint file (JSON)")->required();
  cmd->callback([&run, &global, o] { run = [&global, o] { return run_map_waypoints(*o, global); }; });
}

struct MapRegisterOptions {
  std::string map;
  std::string model;
  std::string name;
  std::vector<double> guess;  // x m, y m, yaw deg
};

slam::RegistrationOptions registration_options(const MapRegisterOptions& o) {
  slam::RegistrationOptions options;
  if (o.guess.empty()) return options;
  if (o.guess.size() != 3 || !std::all_of(o.guess.begin(), o.guess.end(), [](double v) { return std::isfinite(v); })) {
    throw Error("--guess takes x,y,yaw: the machine's position on the map's floor in metres and its yaw in degrees");
  }
  options.guess = slam::FloorPlacement{.x_m = o.guess[0], .y_m = o.guess[1], .yaw_rad = o.guess[2] * M_PI / 180.0};
  return options;
}

void check_machine_name(const std::string& name) {
  const bool ok = !name.empty() && std::all_of(name.begin(), name.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '-' || c == '_' || c == '.';
  });
  if (!ok) throw Error("--name must be letters, digits, '-', '_' or '.', got '" + name + "'");
}

int run_map_register(const MapRegisterOptions& o, const GlobalOptions& global) {
  check_machine_name(o.name);
  const slam::RegistrationOptions options = registration_options(o);
  slam::Map map = slam::load_map(o.map);
  if (map.enrichment.cloud.points_w.empty()) {
    throw Error(o.map + ": the map has no dense cloud to register a machine to; build the map with `vkloco map build`");
  }
  const mesh::Model model = mesh::load_model(o.model);
  const auto start = std::chrono::steady_clock::now();
  const slam::RegistrationResult result = slam::register_machine(map.enrichment.cloud, model, options);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json out{{"name", o.name},
                     {"status", std::string(slam::to_string(result.status))},
                     {"map_T_machine", pose_json(result.map_T_machine)},
                     {"fitness", result.fitness},
                     {"rmse_m", result.rmse_m},
                     {"visible_samples", result.visible_samples},
                     {"covered_samples", result.covered_samples},
                     {"runner_up_fitness", result.runner_up_fitness},
                     {"ms", ms}};
  std::vector<double> covariance;
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) covariance.push_back(result.covariance(r, c));
  }
  out["covariance"] = covariance;
  // Scored where the map was built from a sequence with ground truth for this machine.
  const std::optional<Eigen::Isometry3d> gt_T_map = metadata_pose(map, kGroundTruthTMap);
  const std::optional<Eigen::Isometry3d> gt_T_machine = metadata_pose(map, ground_truth_object_key(o.name));
  std::string scored;
  if (gt_T_map && gt_T_machine) {
    const Eigen::Isometry3d truth = gt_T_map->inverse() * *gt_T_machine;
    const double error_t_m = (result.map_T_machine.translation() - truth.translation()).norm();
    const double error_r_deg =
        Eigen::AngleAxisd(truth.linear().transpose() * result.map_T_machine.linear()).angle() * 180.0 / M_PI;
    out["error_t_m"] = error_t_m;
    out["error_r_deg"] = error_r_deg;
    char text[96];
    std::snprintf(text, sizeof text, "; against the ground truth %.1f mm, %.2f deg", 1000.0 * error_t_m, error_r_deg);
    scored = text;
  }
  if (global.json) std::printf("%s\n", out.dump().c_str());
  if (!result.registered()) {
    throw Error(o.map + ": " + o.name + " (" + o.model + ") not registered, " +
                std::string(slam::to_string(result.status)) + ": " + result.refusal + "; the map is unchanged");
  }
  slam::Machine machine{.name = o.name,
                        .model = o.model,
                        .map_T_machine = result.map_T_machine,
                        .fitness = result.fitness,
                        .rmse_m = result.rmse_m,
                        .covariance = result.covariance};
  slam::set_machine(map, machine);
  slam::save_map(map, o.map);
  const Eigen::Vector3d t = result.map_T_machine.translation();
  const double sigma_t_mm = 1000.0 * std::sqrt(result.covariance.topLeftCorner<3, 3>().trace());
  std::printf("map register: %s at x %.3f y %.3f z %.3f m, yaw %.2f deg; fitness %.2f (%lld of %lld visible samples "
              "covered), RMSE %.1f mm, sigma %.1f mm; runner-up fitness %.2f%s; %.0f ms; stored in %s\n",
              o.name.c_str(), t.x(), t.y(), t.z(), yaw_deg(result.map_T_machine), result.fitness,
              static_cast<long long>(result.covered_samples), static_cast<long long>(result.visible_samples),
              1000.0 * result.rmse_m, sigma_t_mm, result.runner_up_fitness, scored.c_str(), ms, o.map.c_str());
  return 0;
}

void add_map_register_command(CLI::App& map, const GlobalOptions& global, Run& run) {
  auto o = std::make_shared<MapRegisterOptions>();
  CLI::App* cmd = map.add_subcommand("register", "Register a machine's CAD model into the map's dense cloud");
  cmd->footer(
      "The model (its frame's origin on the floor, z up, metres) is placed on the map's floor: a global\n"
      "search over position and yaw (or around --guess), then point-to-plane ICP. It is refused (exit 1,\n"
      "the map unchanged) when too little of the surface a walking camera could see is mapped (the\n"
      "machine seen from one side only, or not at all), when the surfaces disagree, or when a second\n"
      "placement fits nearly as well. Registered, it is stored in the map under --name (replacing one of\n"
      "that name) and its waypoints are carried to the new pose. --json prints {name, status,\n"
      "map_T_machine (16 numbers, row-major), fitness, rmse_m, covariance (36), and error_t_m and\n"
      "error_r_deg where the map's walk had ground truth for --name}.");
  cmd->add_option("--map", o->map, "the map file (from `vkloco map build`; rewritten when registered)")->required();
  cmd->add_option("--model", o->model, "the machine's CAD model (glTF, OBJ, PLY)")->required();
  cmd->add_option("--name", o->name, "the machine's name in the map")->required();
  cmd->add_option("--guess", o->guess, "x,y,yaw: metres on the map's floor and degrees")->delimiter(',')->expected(3);
  cmd->callback([&run, &global, o] { run = [&global, o] { return run_map_register(*o, global); }; });
}

}  // namespace

void add_map_command(CLI::App& app, const GlobalOptions& global, Run& run) {
  CLI::App* map = app.add_subcommand("map", "Enriched maps: build from a mapping walk, register machines, show");
  map->require_subcommand(1);
  add_map_build_command(*map, global, run);
  add_map_register_command(*map, global, run);
  add_map_show_command(*map, global, run);
  add_map_waypoints_command(*map, global, run);
}

}  // namespace vkloco::cli
