#include "vkloco/slam/map.hpp"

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

}  // namespace vkloco::slam
