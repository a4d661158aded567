#include "vkloco/control/mission.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "json_reader.hpp"
#include "vkloco/error.hpp"
#include "vkloco/number_text.hpp"

namespace vkloco::control {
namespace {

using json_reader::Field;

constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr double kPi = std::numbers::pi;
constexpr int kMaxDraws = 10000;

// ---- Reading the file ----------------------------------------------------------------

std::filesystem::path model_path(const Field& field) {
  const std::filesystem::path path = field.string();
  const std::string extension = path.extension().string();
  if (path.is_absolute() || std::find(path.begin(), path.end(), "..") != path.end()) {
    field.fail("must be a model file relative to assets/models, got " + json_reader::describe(field.value()));
  }
  if (extension != ".glb" && extension != ".gltf" && extension != ".obj" && extension != ".ply") {
    field.fail("must name a .glb, .gltf, .obj or .ply model, got " + json_reader::describe(field.value()));
  }
  return path;
}

// [min, max] with 0 < min <= max <= `limit`.
std::pair<double, double> positive_range(const Field& field, double limit) {
  const Eigen::Vector2d range = field.vector2();
  if (!(range.x() > 0.0 && range.x() <= range.y() && range.y() <= limit)) {
    field.fail("must be [min, max] with 0 < min <= max <= " + number_text(limit) + ", got " +
               json_reader::describe(field.value()));
  }
  return {range.x(), range.y()};
}

Pose2 read_pose(const Field& field) {
  field.require_only({"x_m", "y_m", "yaw_deg"});
  return {field.member("x_m").number(), field.member("y_m").number(),
          wrap_angle(field.member("yaw_deg").number_within(-360.0, 360.0) * kRadPerDeg)};
}

FloorBox read_box(const Field& field) {
  field.require_only({"min", "max"});
  const FloorBox box{.min_m = field.member("min").vector2(), .max_m = field.member("max").vector2()};
  if (!(box.min_m.array() < box.max_m.array()).all()) field.member("max").fail("must be above min in x and y");
  return box;
}

MissionMachine read_machine(const Field& field) {
  field.require_only({"name", "model", "footprint_m"});
  return {.name = field.member("name").string(),
          .model = model_path(field.member("model")),
          .footprint = read_box(field.member("footprint_m"))};
}

MissionObject read_object(const Field& field) {
  field.require_only({"kind", "model", "rolling_radius_m", "width_m", "spoke_count", "mass_kg", "rolling_axis", "grips_m",
                      "turn_pivot_m"});
  MissionObject object;
  const Field kind = field.member("kind");
  const std::string kind_name = kind.string();
  if (kind_name == "bobbin") {
    object.kind = ObjectKind::bobbin;
  } else if (kind_name == "wheelbarrow") {
    object.kind = ObjectKind::wheelbarrow;
  } else {
    kind.fail("must be \"bobbin\" or \"wheelbarrow\", got " + json_reader::describe(kind.value()));
  }
  object.model = model_path(field.member("model"));
  object.rolling_radius_m = field.member("rolling_radius_m").positive_up_to(3.0);
  object.width_m = field.member("width_m").positive_up_to(3.0);
  // A bobbin is grasped between consecutive spokes (paper III-B): it needs some.
  object.spoke_count = field.member("spoke_count").integer_within(object.kind == ObjectKind::bobbin ? 3 : 0, 64);
  object.mass_kg = field.member("mass_kg").positive_up_to(2000.0);
  const Field axis = field.member("rolling_axis");
  object.rolling_axis_o = axis.vector3();
  if (object.rolling_axis_o.norm() < 1e-6) axis.fail("must be a non-zero direction");
  object.rolling_axis_o.normalize();
  // A wheelbarrow is held by its two grips, a bobbin between its spokes.
  const std::optional<Field> grips = field.optional_member("grips_m");
  if (object.kind == ObjectKind::wheelbarrow && !grips) field.fail("is a wheelbarrow: give its \"grips_m\"");
  if (object.kind == ObjectKind::bobbin && grips) grips->fail("is for a wheelbarrow; a bobbin is grasped between its spokes");
  if (grips) {
    const std::vector<Field> points = grips->elements();
    if (points.size() != 2) grips->fail("must be two points, the left grip's and the right's, got " + std::to_string(points.size()));
    object.grips_o = {points[0].vector3(), points[1].vector3()};
    if (!(object.grips_o[0].y() > object.grips_o[1].y())) grips->fail("must list the left grip (larger y) first");
  }
  // It turns about its wheel's contact; a bobbin about its own centre.
  const std::optional<Field> pivot = field.optional_member("turn_pivot_m");
  if (object.kind == ObjectKind::wheelbarrow && !pivot) field.fail("is a wheelbarrow: give its \"turn_pivot_m\"");
  if (object.kind == ObjectKind::bobbin && pivot) pivot->fail("is for a wheelbarrow; a bobbin turns about its centre");
  if (pivot) object.turn_pivot_o = pivot->vector2();
  return object;
}

WaypointKind read_waypoint_kind(const Field& field) {
  const std::string kind = field.string();
  if (kind == "approach") return WaypointKind::approach;
  if (kind == "milestone") return WaypointKind::milestone;
  if (kind == "insertion") return WaypointKind::insertion;
  field.fail("must be \"approach\", \"milestone\" or \"insertion\", got " + json_reader::describe(field.value()));
}

MissionWaypoint read_waypoint(const Field& field) {
  field.require_only({"name", "kind", "position_m", "yaw_deg", "tolerance_m", "tolerance_deg"});
  return {.name = field.member("name").string(),
          .kind = read_waypoint_kind(field.member("kind")),
          .position_m = field.member("position_m").vector3(),
          .yaw_rad = wrap_angle(field.member("yaw_deg").number_within(-360.0, 360.0) * kRadPerDeg),
          .tolerance_m = field.member("tolerance_m").positive_up_to(1.0),
          .tolerance_rad = field.member("tolerance_deg").positive_up_to(180.0) * kRadPerDeg};
}

MissionWaypoints read_waypoints(const Field& field) {
  field.require_only({"from_map", "list"});
  MissionWaypoints waypoints;
  std::set<std::string> names;
  const auto add_name = [&](const Field& element, const std::string& name) {
    if (!names.insert(name).second) element.fail("repeats the waypoint name \"" + name + "\"");
  };
  if (field.require_one_of({"from_map", "list"}) == "from_map") {
    waypoints.source = WaypointSource::map;
    const Field from_map = field.member("from_map");
    if (from_map.value().is_string()) {
      if (from_map.string() != "all")
        from_map.fail("must be \"all\" or a list of names, got " + json_reader::describe(from_map.value()));
      return waypoints;
    }
    for (const Field& element : from_map.elements()) {
      waypoints.map_names.push_back(element.string());
      add_name(element, waypoints.map_names.back());
    }
    return waypoints;
  }
  waypoints.source = WaypointSource::mission;
  for (const Field& element : field.member("list").elements()) {
    waypoints.listed.push_back(read_waypoint(element));
    add_name(element, waypoints.listed.back().name);
  }
  return waypoints;
}

StartDraw read_draw(const Field& field) {
  field.require_only({"object_distance_m", "heading_offset_deg", "robot_distance_m", "robot_bearing_deg",
                      "robot_yaw_offset_deg", "clearance_m", "robot_clearance_m", "floor_m", "obstacles_m"});
  StartDraw draw;
  std::tie(draw.object_distance_min_m, draw.object_distance_max_m) =
      positive_range(field.member("object_distance_m"), 50.0);
  draw.heading_offset_max_rad = field.member("heading_offset_deg").number_within(0.0, 180.0) * kRadPerDeg;
  std::tie(draw.robot_distance_min_m, draw.robot_distance_max_m) =
      positive_range(field.member("robot_distance_m"), 10.0);
  const Field bearing = field.member("robot_bearing_deg");
  const Eigen::Vector2d bearing_deg = bearing.vector2();
  if (!(bearing_deg.x() <= bearing_deg.y() && bearing_deg.y() - bearing_deg.x() <= 360.0 &&
        std::abs(bearing_deg.x()) <= 360.0 && std::abs(bearing_deg.y()) <= 360.0)) {
    bearing.fail("must be [min, max] in degrees with min <= max, both within +-360 and at most 360 apart, got " +
                 json_reader::describe(bearing.value()));
  }
  draw.robot_bearing_min_rad = bearing_deg.x() * kRadPerDeg;
  draw.robot_bearing_max_rad = bearing_deg.y() * kRadPerDeg;
  draw.robot_yaw_offset_max_rad = field.member("robot_yaw_offset_deg").number_within(0.0, 180.0) * kRadPerDeg;
  draw.clearance_m = field.member("clearance_m").number_within(0.0, 5.0);
  draw.robot_clearance_m = field.member("robot_clearance_m").number_within(0.0, 5.0);
  draw.floor = read_box(field.member("floor_m"));
  if (const auto obstacles = field.optional_member("obstacles_m")) {
    for (const Field& element : obstacles->elements()) draw.obstacles.push_back(read_box(element));
  }
  return draw;
}

void read_start(const Field& field, Mission& mission) {
  field.require_only({"fixed", "draw"});
  if (field.require_one_of({"fixed", "draw"}) == "draw") {
    const Field draw = field.member("draw");
    // The footprint of a drawn start is a rolling object's: 2 r along its heading.
    if (mission.object.kind != ObjectKind::bobbin) draw.fail("is for a bobbin; give a wheelbarrow a fixed start");
    mission.draw = read_draw(draw);
    return;
  }
  const Field fixed = field.member("fixed");
  fixed.require_only({"object", "robot"});
  mission.fixed_start = {read_pose(fixed.member("object")), read_pose(fixed.member("robot"))};
}

void read_programming(const Field& field, Mission& mission) {
  const Field mode = field.member("mode");
  const std::string mode_name = mode.string();
  if (mode_name == "autonomous") {
    field.require_only({"mode"});
    mission.programming = Programming::autonomous;
    if (mission.waypoints.source == WaypointSource::none) {
      field.fail("is autonomous: the mission needs \"waypoints\" for MoveObject to go through");
    }
    return;
  }
  if (mode_name != "interactive")
    mode.fail("must be \"autonomous\" or \"interactive\", got " + json_reader::describe(mode.value()));
  field.require_only({"mode", "actions", "command_file"});
  mission.programming = Programming::interactive;
  if (field.require_one_of({"actions", "command_file"}) == "command_file") {
    const std::string file = field.member("command_file").string();
    mission.action_source = file == "-" ? ActionSource::standard_input : ActionSource::command_file;
    if (file != "-") mission.command_file = file;
    return;
  }
  mission.action_source = ActionSource::mission;
  for (const Field& element : field.member("actions").elements()) {
    const std::string line = element.string();
    std::optional<Action> action;
    try {
      action = parse_action_line(line, "");
    } catch (const Error& error) {
      element.fail(std::string("(`") + line + "`): " + error.what());
    }
    if (!action) element.fail("is a comment or blank: give an action");
    mission.actions.push_back(*action);
  }
}

Mission read_mission(const Field& root, const std::filesystem::path& file) {
  root.require_only({"name", "scene", "machine", "profile", "object", "waypoints", "start", "programming", "fsm",
                     "time_limit_s", "camera_rate_hz"});
  Mission mission;
  mission.name = root.member("name").string();
  mission.scene = root.member("scene").string();
  mission.machine = read_machine(root.member("machine"));
  mission.profile = root.member("profile").string();
  mission.object = read_object(root.member("object"));
  if (const auto waypoints = root.optional_member("waypoints")) mission.waypoints = read_waypoints(*waypoints);
  read_start(root.member("start"), mission);
  read_programming(root.member("programming"), mission);
  if (mission.action_source == ActionSource::command_file && mission.command_file.is_relative()) {
    mission.command_file = file.parent_path() / mission.command_file;
  }
  if (const auto fsm = root.optional_member("fsm")) {
    if (!fsm->value().is_object())
      fsm->fail("must be a JSON object (the FSM's configuration), got " + json_reader::describe(fsm->value()));
    mission.fsm = fsm->value();
  }
  mission.time_limit_s = root.member("time_limit_s").positive_up_to(86400.0);
  mission.camera_rate_hz = root.member("camera_rate_hz").positive_up_to(120.0);
  return mission;
}

// ---- Drawing a start -----------------------------------------------------------------

// Uniform numbers from the engine's bits: std::uniform_real_distribution's algorithm is
// the library's own, so its numbers would differ between standard libraries.
class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : engine_(seed) {}
  double between(double min, double max) {
    const double unit = static_cast<double>(engine_() >> 11) * 0x1.0p-53;  // [0, 1)
    return min + (max - min) * unit;
  }

 private:
  std::mt19937_64 engine_;
};

using Corners = std::array<Eigen::Vector2d, 4>;

Corners object_corners(const Pose2& object, const MissionObject& shape) {
  const Eigen::Vector2d along(std::cos(object.yaw_rad), std::sin(object.yaw_rad));
  const Eigen::Vector2d across(-along.y(), along.x());
  const Eigen::Vector2d half_along = shape.rolling_radius_m * along;
  const Eigen::Vector2d half_across = 0.5 * shape.width_m * across;
  const Eigen::Vector2d centre = object.position();
  return {centre + half_along + half_across, centre - half_along + half_across, centre - half_along - half_across,
          centre + half_along - half_across};
}

Corners box_corners(const FloorBox& box, double margin_m) {
  const Eigen::Vector2d lo = box.min_m.array() - margin_m;
  const Eigen::Vector2d hi = box.max_m.array() + margin_m;
  return {lo, Eigen::Vector2d(hi.x(), lo.y()), hi, Eigen::Vector2d(lo.x(), hi.y())};
}

// The interval the corners cover along `axis`.
std::pair<double, double> project(const Corners& corners, const Eigen::Vector2d& axis) {
  const auto [lo, hi] = std::minmax_element(corners.begin(), corners.end(),
                                            [&](const auto& a, const auto& b) { return axis.dot(a) < axis.dot(b); });
  return {axis.dot(*lo), axis.dot(*hi)};
}

// Separating axis test of two convex quadrilaterals: disjoint when the projections onto
// one of their edges' normals are.
bool overlap(const Corners& a, const Corners& b) {
  for (const Corners* edges : {&a, &b}) {
    for (std::size_t i = 0; i < 4; ++i) {
      const Eigen::Vector2d edge = (*edges)[(i + 1) % 4] - (*edges)[i];
      const Eigen::Vector2d normal(-edge.y(), edge.x());
      const auto [a_min, a_max] = project(a, normal);
      const auto [b_min, b_max] = project(b, normal);
      if (a_max < b_min || b_max < a_min) return false;
    }
  }
  return true;
}

double distance_to_box(const Eigen::Vector2d& point, const FloorBox& box) {
  const Eigen::Vector2d nearest = point.cwiseMax(box.min_m).cwiseMin(box.max_m);
  return (point - nearest).norm();
}

double distance_to_object(const Eigen::Vector2d& point, const Pose2& object, const MissionObject& shape) {
  const Pose2 local = relative(object, Pose2{point.x(), point.y(), 0.0});
  const Eigen::Vector2d half(shape.rolling_radius_m, 0.5 * shape.width_m);
  const Eigen::Vector2d outside = (local.position().cwiseAbs() - half).cwiseMax(0.0);
  return outside.norm();
}

bool inside(const Eigen::Vector2d& point, const FloorBox& box, double margin_m) {
  return (point.array() >= box.min_m.array() + margin_m).all() && (point.array() <= box.max_m.array() - margin_m).all();
}

bool object_fits(const Pose2& object, const Mission& mission) {
  const StartDraw& draw = *mission.draw;
  const Corners corners = object_corners(object, mission.object);
  // The slot opens towards +x: the object starts wholly on that side of the machine.
  const auto fits = [&](const Eigen::Vector2d& c) { return c.x() > 0.0 && inside(c, draw.floor, draw.clearance_m); };
  if (!std::all_of(corners.begin(), corners.end(), fits)) return false;
  // Each box grown by the clearance (square corners), so the gap is at least the clearance.
  if (overlap(corners, box_corners(mission.machine.footprint, draw.clearance_m))) return false;
  return std::none_of(draw.obstacles.begin(), draw.obstacles.end(),
                      [&](const FloorBox& box) { return overlap(corners, box_corners(box, draw.clearance_m)); });
}

bool robot_fits(const Pose2& robot, const Pose2& object, const Mission& mission) {
  const StartDraw& draw = *mission.draw;
  const Eigen::Vector2d base = robot.position();
  const double clearance_m = draw.robot_clearance_m;
  const auto clear_of = [&](const FloorBox& box) { return distance_to_box(base, box) >= clearance_m; };
  return inside(base, draw.floor, clearance_m) && clear_of(mission.machine.footprint) &&
         std::all_of(draw.obstacles.begin(), draw.obstacles.end(), clear_of) &&
         distance_to_object(base, object, mission.object) >= clearance_m;
}

MissionStart draw_once(const StartDraw& draw, Uniform& uniform) {
  MissionStart start;
  const double distance_m = uniform.between(draw.object_distance_min_m, draw.object_distance_max_m);
  const double bearing_rad = uniform.between(-0.5 * kPi, 0.5 * kPi);
  start.object.x_m = distance_m * std::cos(bearing_rad);
  start.object.y_m = distance_m * std::sin(bearing_rad);
  const double to_slot_rad = bearing_rad + kPi;
  start.object.yaw_rad =
      wrap_angle(to_slot_rad + uniform.between(-draw.heading_offset_max_rad, draw.heading_offset_max_rad));

  const double robot_distance_m = uniform.between(draw.robot_distance_min_m, draw.robot_distance_max_m);
  const double robot_bearing_rad =
      start.object.yaw_rad + uniform.between(draw.robot_bearing_min_rad, draw.robot_bearing_max_rad);
  start.robot.x_m = start.object.x_m + robot_distance_m * std::cos(robot_bearing_rad);
  start.robot.y_m = start.object.y_m + robot_distance_m * std::sin(robot_bearing_rad);
  const double facing_rad = robot_bearing_rad + kPi;
  start.robot.yaw_rad =
      wrap_angle(facing_rad + uniform.between(-draw.robot_yaw_offset_max_rad, draw.robot_yaw_offset_max_rad));
  return start;
}

// ---- Action lines --------------------------------------------------------------------

struct ActionSyntax {
  std::string_view name;
  ActionKind kind;
  std::string_view parameters;  // as the error messages name them
  std::size_t count;
};

constexpr std::array<ActionSyntax, 6> kActions{{
    {"Walk", ActionKind::walk, "X_M Y_M YAW_DEG (the base's pose in the machine's frame)", 3},
    {"WalkRelative", ActionKind::walk_relative, "nothing", 0},
    {"GraspObject", ActionKind::grasp_object, "nothing", 0},
    {"ReleaseObject", ActionKind::release_object, "nothing", 0},
    {"StraightObject", ActionKind::straight_object, "DISTANCE_M (signed, non-zero, at most 20 m)", 1},
    {"TurnObject", ActionKind::turn_object, "ANGLE_DEG (signed, non-zero, at most 180 deg)", 1},
}};

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t begin = 0;
  while ((begin = line.find_first_not_of(" \t\r", begin)) != std::string_view::npos) {
    const std::size_t end = std::min(line.find_first_of(" \t\r", begin), line.size());
    words.push_back(line.substr(begin, end - begin));
    begin = end;
  }
  return words;
}

std::optional<double> parse_number(std::string_view word) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
  if (error != std::errc() || end != word.data() + word.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

[[noreturn]] void fail_line(std::string_view where, const std::string& problem) {
  throw Error(where.empty() ? problem : std::string(where) + ": " + problem);
}

}  // namespace

Mission load_mission(const std::filesystem::path& file) {
  const nlohmann::json document = json_reader::read_document(file, "mission");
  return read_mission(Field(document, file, ""), file);
}

MissionStart draw_start(const Mission& mission, std::uint64_t seed) {
  if (!mission.draw) return mission.fixed_start;
  Uniform uniform(seed);
  for (int i = 0; i < kMaxDraws; ++i) {
    const MissionStart start = draw_once(*mission.draw, uniform);
    if (object_fits(start.object, mission) && robot_fits(start.robot, start.object, mission)) return start;
  }
  throw Error("mission \"" + mission.name + "\": start.draw found no start clear of the machine \"" +
              mission.machine.name + "\" in " + std::to_string(kMaxDraws) + " draws (seed " + std::to_string(seed) +
              "); widen the distances or lower the clearances");
}

std::optional<Action> parse_action_line(std::string_view line, std::string_view where) {
  const std::vector<std::string_view> words = split_words(line);
  if (words.empty() || words.front().front() == '#') return std::nullopt;
  const auto syntax =
      std::find_if(kActions.begin(), kActions.end(), [&](const ActionSyntax& s) { return s.name == words.front(); });
  if (syntax == kActions.end()) {
    std::string known;
    for (const ActionSyntax& s : kActions) known += (known.empty() ? "" : ", ") + std::string(s.name);
    fail_line(where, "unknown action \"" + std::string(words.front()) + "\" (known: " + known + ")");
  }
  const std::string usage = std::string(syntax->name) + " takes " + std::string(syntax->parameters);
  if (words.size() - 1 != syntax->count) {
    fail_line(where, usage + ", got " + std::to_string(words.size() - 1) + " parameter(s)");
  }
  std::vector<double> numbers;
  for (std::size_t i = 1; i < words.size(); ++i) {
    const std::optional<double> number = parse_number(words[i]);
    if (!number) fail_line(where, usage + ", got \"" + std::string(words[i]) + "\", not a finite number");
    numbers.push_back(*number);
  }
  Action action{.kind = syntax->kind};
  switch (action.kind) {
    case ActionKind::walk:
      action.target = {numbers[0], numbers[1], wrap_angle(numbers[2] * kRadPerDeg)};
      break;
    case ActionKind::straight_object:
      if (numbers[0] == 0.0 || std::abs(numbers[0]) > 20.0)
        fail_line(where, usage + ", got " + number_text(numbers[0]));
      action.distance_m = numbers[0];
      break;
    case ActionKind::turn_object:
      if (numbers[0] == 0.0 || std::abs(numbers[0]) > 180.0)
        fail_line(where, usage + ", got " + number_text(numbers[0]));
      action.angle_rad = numbers[0] * kRadPerDeg;
      break;
    default:
      break;
  }
  return action;
}

std::string_view to_string(ActionKind kind) {
  for (const ActionSyntax& s : kActions) {
    if (s.kind == kind) return s.name;
  }
  return "unknown";
}

std::string_view to_string(ObjectKind kind) { return kind == ObjectKind::bobbin ? "bobbin" : "wheelbarrow"; }

std::string_view to_string(WaypointKind kind) {
  switch (kind) {
    case WaypointKind::approach:
      return "approach";
    case WaypointKind::milestone:
      return "milestone";
    case WaypointKind::insertion:
      return "insertion";
  }
  return "unknown";
}

}  // namespace vkloco::control
