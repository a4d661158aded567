#include "vkloco/slam/enrichment.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include "vkloco/error.hpp"
#include "vkloco/files/files.hpp"

namespace vkloco::slam {
namespace {

using nlohmann::json;

class WaypointReader {
 public:
  explicit WaypointReader(std::filesystem::path path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& where, const std::string& problem) const {
    throw Error(path_.string() + ": " + where + (where.empty() ? "" : ": ") + problem);
  }

  void only_fields(const json& object, const std::set<std::string>& allowed, const std::string& where) const {
    for (const auto& [key, value] : object.items()) {
      if (!allowed.contains(key)) fail(where, "unknown field \"" + key + "\"");
    }
    for (const std::string& key : allowed) {
      if (!object.contains(key)) fail(where, "missing field \"" + key + "\"");
    }
  }

  double number(const json& object, const std::string& key, const std::string& where) const {
    const json& v = object.at(key);
    if (!v.is_number() || !std::isfinite(v.get<double>())) fail(where, "\"" + key + "\" must be a finite number");
    return v.get<double>();
  }

  std::string text(const json& object, const std::string& key, const std::string& where) const {
    const json& v = object.at(key);
    if (!v.is_string() || v.get<std::string>().empty()) fail(where, "\"" + key + "\" must be a non-empty string");
    return v.get<std::string>();
  }

  Waypoint waypoint(const json& w, std::size_t index, const std::string& machine) const {
    std::string where = "waypoint " + std::to_string(index + 1);
    if (!w.is_object()) fail(where, "must be an object");
    only_fields(w, {"name", "kind", "position_m", "yaw_deg", "tolerance_m", "tolerance_deg"}, where);
    Waypoint out{.machine = machine, .name = text(w, "name", where)};
    where += " (\"" + out.name + "\")";
    const std::string kind = text(w, "kind", where);
    try {
      out.kind = parse_waypoint_kind(kind);
    } catch (const Error& e) {
      fail(where, e.what());
    }
    const json& p = w.at("position_m");
    if (!p.is_array() || p.size() != 3 || !std::all_of(p.begin(), p.end(), [](const json& x) {
          return x.is_number() && std::isfinite(x.get<double>());
        })) {
      fail(where, "\"position_m\" must be 3 finite numbers (x, y, z in the machine's frame, metres)");
    }
    out.machine_T_waypoint.translation() = Eigen::Vector3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    out.machine_T_waypoint.linear() =
        Eigen::AngleAxisd(number(w, "yaw_deg", where) * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    out.tolerance_m = number(w, "tolerance_m", where);
    out.tolerance_rad = number(w, "tolerance_deg", where) * M_PI / 180.0;
    if (!(out.tolerance_m > 0.0)) fail(where, "\"tolerance_m\" must be > 0");
    if (!(out.tolerance_rad > 0.0)) fail(where, "\"tolerance_deg\" must be > 0");
    return out;
  }

  WaypointFile read() const {
    const json root = json::parse(files::read_file_bytes(path_, "waypoint file"), nullptr, false);
    if (root.is_discarded()) fail("", "not valid JSON");
    if (!root.is_object()) fail("", "must be a JSON object with \"machine\" and \"waypoints\"");
    only_fields(root, {"machine", "waypoints"}, "");
    WaypointFile out{.machine = text(root, "machine", "")};
    const json& list = root.at("waypoints");
    if (!list.is_array() || list.empty()) fail("", "\"waypoints\" must be a non-empty array");
    std::set<std::string> names;
    for (std::size_t i = 0; i < list.size(); ++i) {
      Waypoint w = waypoint(list[i], i, out.machine);
      if (!names.insert(w.name).second) fail("waypoint " + std::to_string(i + 1), "the name \"" + w.name + "\" is repeated");
      out.waypoints.push_back(std::move(w));
    }
    return out;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace

WaypointFile read_waypoints(const std::filesystem::path& path) { return WaypointReader(path).read(); }

void set_machine(Map& map, const Machine& machine) {
  std::vector<Machine>& machines = map.enrichment.machines;
  const auto it = std::find_if(machines.begin(), machines.end(), [&](const Machine& m) { return m.name == machine.name; });
  if (it == machines.end()) {
    machines.push_back(machine);
  } else {
    *it = machine;
  }
  for (Waypoint& w : map.enrichment.waypoints) {
    if (w.machine == machine.name) w.map_T_waypoint = machine.map_T_machine * w.machine_T_waypoint;
  }
}

void set_waypoints(Map& map, const WaypointFile& file) {
  const std::vector<Machine>& machines = map.enrichment.machines;
  const auto machine = std::find_if(machines.begin(), machines.end(), [&](const Machine& m) { return m.name == file.machine; });
  if (machine == machines.end()) {
    std::string known;
    for (const Machine& m : machines) known += (known.empty() ? "" : ", ") + m.name;
    throw Error("the map has no machine \"" + file.machine + "\" to carry its waypoints from (registered: " +
                (known.empty() ? "none" : known) + "); register it first with `vkloco map register`");
  }
  std::erase_if(map.enrichment.waypoints, [&](const Waypoint& w) { return w.machine == file.machine; });
  for (Waypoint w : file.waypoints) {
    w.map_T_waypoint = machine->map_T_machine * w.machine_T_waypoint;
    map.enrichment.waypoints.push_back(std::move(w));
  }
}

}  // namespace vkloco::slam
