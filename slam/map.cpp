#include "vkloco/slam/map.hpp"

#include <string>

#include "vkloco/error.hpp"

namespace vkloco::slam {

std::string_view to_string(Layer layer) {
  switch (layer) {
    case Layer::prior: return "prior";
    case Layer::temporary: return "temporary";
  }
  return "unknown";
}

std::string_view to_string(LinkKind kind) {
  switch (kind) {
    case LinkKind::neighbour: return "neighbour";
    case LinkKind::loop: return "loop";
    case LinkKind::layer: return "layer";
  }
  return "unknown";
}

std::string_view to_string(WaypointKind kind) {
  switch (kind) {
    case WaypointKind::approach: return "approach";
    case WaypointKind::milestone: return "milestone";
    case WaypointKind::insertion: return "insertion";
  }
  return "unknown";
}

WaypointKind parse_waypoint_kind(std::string_view name) {
  for (WaypointKind k : {WaypointKind::approach, WaypointKind::milestone, WaypointKind::insertion}) {
    if (name == to_string(k)) return k;
  }
  throw Error("unknown waypoint kind '" + std::string(name) + "' (expected approach, milestone or insertion)");
}

}  // namespace vkloco::slam
