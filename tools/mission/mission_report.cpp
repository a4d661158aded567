#include "vkloco/mission/mission_report.hpp"

#include <numbers>
#include <utility>

#include "vkloco/files/files.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/mission/report_page.hpp"
#include "vkloco/number_text.hpp"
#include "vkloco/plot/svg_plot.hpp"
#include "vkloco/top_view/top_view.hpp"

namespace vkloco::mission {
namespace {

using plot::LinePlot;
using plot::PlotBand;
using plot::PlotLevel;
using plot::PlotSeries;
using plot::svg_line_plot;

std::string perception_name(PerceptionMode mode) { return mode == PerceptionMode::real ? "real" : "oracle"; }

// The shaded phases: each stretch of ticks with the same motion under way.
std::vector<PlotBand> motion_bands(const std::vector<TickSample>& history) {
  std::vector<PlotBand> bands;
  for (std::size_t i = 0; i < history.size(); ++i) {
    if (history[i].moving.empty()) continue;
    const bool forward = history[i].moving == "StraightObject";
    const std::string label = forward ? "forward" : "turn";
    if (!bands.empty() && bands.back().label == label && i > 0 && history[i - 1].moving == history[i].moving) {
      bands.back().x1 = history[i].time_s;
      continue;
    }
    bands.push_back({.x0 = history[i].time_s, .x1 = history[i].time_s, .label = label,
                     .color = forward ? "#d62728" : "#1f77b4"});
  }
  return bands;
}

LinePlot error_plot(const MissionResult& r, const std::string& title, const std::string& y_label,
                    double TickSample::*estimated, double TickSample::*truth, std::vector<PlotLevel> levels) {
  LinePlot plot{.title = title, .y_label = y_label, .series = {}, .bands = motion_bands(r.history), .levels = levels};
  PlotSeries e{.label = "estimated", .color = "#000000", .x = {}, .value = {}};
  PlotSeries t{.label = "true", .color = "#2ca02c", .x = {}, .value = {}};
  for (const TickSample& s : r.history) {
    e.x.push_back(s.time_s), e.value.push_back(s.*estimated);
    t.x.push_back(s.time_s), t.value.push_back(s.*truth);
  }
  plot.series = {e, t};
  return plot;
}

io::ColorImage top_view_image(const MissionResult& r, const MissionSetup& setup, const slam::Map* map) {
  top_view::TopViewScene scene;
  scene.title = setup.mission.name + ", seed " + std::to_string(setup.seed) + ", " + setup.profile.name;
  scene.trajectory_w = r.base_path_map;
  scene.trajectory_label = "robot base (true)";
  scene.reference_w = r.object_path_map;
  scene.reference_label = "object (true)";
  if (map != nullptr) scene.cloud_w = map->enrichment.cloud.points_w;
  const mesh::Model machine = mesh::load_model(setup.models_folder / setup.mission.machine.model);
  top_view::TopViewOutline outline{.label = setup.mission.machine.name, .polygon_w = {}};
  for (const Eigen::Vector3d& p : top_view::model_footprint(machine)) outline.polygon_w.push_back(r.map_T_machine * p);
  scene.outlines.push_back(outline);
  // What the controller keeps clear of (the machine is drawn from its model above).
  if (r.obstacles.size() > 1) scene.outlines_label = "machine and obstacles";
  for (const control::FloorObstacle& o : r.obstacles) {
    if (o.goal_machine) continue;
    top_view::TopViewOutline box{.label = o.name, .polygon_w = {}};
    for (const auto& [along, across] : {std::pair{1.0, 1.0}, {-1.0, 1.0}, {-1.0, -1.0}, {1.0, -1.0}}) {
      const control::Pose2 corner = control::compose(o.centre, {along * o.half_length_m, across * o.half_width_m, 0.0});
      box.polygon_w.emplace_back(corner.x_m, corner.y_m, 0.0);
    }
    scene.outlines.push_back(box);
  }
  for (const control::NamedTarget& w : r.waypoints) {
    scene.waypoints.push_back({.label = w.name,
                               .position_w = Eigen::Vector3d(w.target.pose.x_m, w.target.pose.y_m, 0.0),
                               .tolerance_m = w.target.tolerance_m});
  }
  return top_view::draw_top_view(scene, {.width_px = 800, .height_px = 800, .up_w = Eigen::Vector3d::UnitZ()});
}

}  // namespace

nlohmann::json summary_json(const MissionResult& r, const MissionSetup& setup) {
  // Errors against the slot only where there is one to judge.
  const auto insertion = [&](double value) { return r.judged_on_insertion ? nlohmann::json(value) : nlohmann::json(nullptr); };
  return {{"inserted", r.judged_on_insertion ? nlohmann::json(r.inserted) : nlohmann::json(nullptr)},
          {"completed", r.completed},
          {"programming", setup.mission.programming == control::Programming::autonomous ? "autonomous" : "interactive"},
          {"failure", r.failure ? nlohmann::json(*r.failure) : nlohmann::json(nullptr)},
          {"lateral_error_m", insertion(r.lateral_error_m)},
          {"angle_error_deg", insertion(r.angle_error_deg)},
          {"depth_error_m", insertion(r.depth_error_m)},
          {"object_moved", {{"x_m", r.object_moved.x_m}, {"y_m", r.object_moved.y_m},
                            {"yaw_deg", r.object_moved.yaw_rad * 180.0 / std::numbers::pi}}},
          {"mission_time_s", r.mission_time_s},
          {"regrasps", r.regrasps},
          {"collisions", r.collisions.size()},
          {"collision_list", r.collisions},
          {"actions", r.actions},
          {"stops_on_lost", r.stops_on_lost},
          {"rejected_camera_jumps", r.rejected_camera_jumps},
          {"reacquisition_tries", r.reacquisition_tries},
          {"gpu_faults", r.gpu_faults},
          {"controller_output", r.fsm_output},
          {"mission", setup.mission.name},
          {"profile", setup.profile.name},
          {"seed", setup.seed},
          {"perception", perception_name(setup.perception)},
          {"depth_source", setup.perception == PerceptionMode::real
                               ? nlohmann::json(setup.depth_source == sensor::DepthSource::ray_cast ? "raycast" : "render")
                               : nlohmann::json(nullptr)},
          {"worn_bobbin", setup.worn_bobbin},
          {"frames", r.frames},
          {"wall_time_s", r.wall_time_s},
          {"real_time_factor", r.wall_time_s > 0.0 ? r.mission_time_s / r.wall_time_s : 0.0}};
}

void write_mission_report(const std::filesystem::path& folder, const MissionResult& r, const MissionSetup& setup,
                          const control::TickLog& log, const slam::Map* map) {
  std::filesystem::create_directories(folder);
  files::write_file_atomically(folder / "summary.json", summary_json(r, setup).dump(2) + "\n");
  log.write_csv(folder / "ticks.csv");
  const std::vector<LinePlot> plots{
      error_plot(r, "Distance of the object to its waypoint; forward: StraightObject, turn: TurnObject*", "distance (m)",
                 &TickSample::distance_m, &TickSample::true_distance_m,
                 {{.value = 0.12, .label = "0.12 m"}, {.value = 0.08, .label = "0.08 m"}}),
      error_plot(r, "Facing angle: rolling direction to the waypoint (paper Fig. 13)", "angle (deg)",
                 &TickSample::facing_deg, &TickSample::true_facing_deg,
                 {{.value = 10.0, .label = "10 deg"}, {.value = 7.5, .label = "7.5 deg"},
                  {.value = -7.5, .label = "-7.5 deg"}, {.value = -10.0, .label = "-10 deg"}}),
      error_plot(r, "Align angle: the object's axis to the waypoint's (paper Fig. 12)", "angle (deg)",
                 &TickSample::align_deg, &TickSample::true_align_deg,
                 {{.value = 4.4, .label = "4.4 deg"}, {.value = -4.4, .label = "-4.4 deg"}})};
  const std::vector<std::string> plot_files{"distance.svg", "facing.svg", "align.svg"};
  ReportPage page;
  page.title = "vkloco mission " + setup.mission.name + " (seed " + std::to_string(setup.seed) + ", " +
               setup.profile.name + ", " + perception_name(setup.perception) + " perception)";
  for (std::size_t i = 0; i < plots.size(); ++i) {
    const std::string svg = svg_line_plot(plots[i]);
    files::write_file_atomically(folder / plot_files[i], svg);
    page.plots_svg.push_back(svg);
  }
  const io::ColorImage top = top_view_image(r, setup, map);
  io::write_color_png(folder / "top_view.png", top);
  page.images.push_back({.caption = "Top view of the map: the robot's base (line), the object's path (true), the "
                                    "machine and the waypoints with their tolerances",
                         .image = top});
  if (r.judged_on_insertion) {
    page.summary = {{"inserted", r.inserted ? "yes" : "no"},
                    {"failure", r.failure.value_or("none")},
                    {"lateral error", fixed_text(r.lateral_error_m * 100.0, 1) + " cm (tolerance +-5 cm)"},
                    {"angle error", fixed_text(r.angle_error_deg, 2) + " deg (tolerance +-4.4 deg)"}};
  } else {
    page.summary = {{"all actions carried out", r.completed ? "yes" : "no"}, {"failure", r.failure.value_or("none")}};
  }
  page.summary.push_back({"the object moved", fixed_text(r.object_moved.x_m, 3) + " m forward, " +
                                                  fixed_text(r.object_moved.y_m, 3) + " m left, turned " +
                                                  fixed_text(r.object_moved.yaw_rad * 180.0 / std::numbers::pi, 1) +
                                                  " deg"});
  const std::vector<std::pair<std::string, std::string>> rest{
                  {"mission time", fixed_text(r.mission_time_s, 1) + " s simulated, " +
                                       fixed_text(r.wall_time_s, 1) + " s wall"},
                  {"re-grasps", std::to_string(r.regrasps)},
                  {"collisions", std::to_string(r.collisions.size())},
                  {"stops on a lost estimate", std::to_string(r.stops_on_lost)}};
  page.summary.insert(page.summary.end(), rest.begin(), rest.end());
  for (const auto& [name, count] : r.actions) page.summary.push_back({name, std::to_string(count)});
  page.files = {"summary.json", "ticks.csv", "distance.svg", "facing.svg", "align.svg", "top_view.png"};
  files::write_file_atomically(folder / "index.html", report_html(page));
}

}  // namespace vkloco::mission
