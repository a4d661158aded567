#include "vkloco/control/interfaces.hpp"

namespace vkloco::control {

std::string_view to_string(Quality quality) {
  switch (quality) {
    case Quality::good: return "good";
    case Quality::degraded: return "degraded";
    case Quality::lost: return "lost";
  }
  return "unknown";
}

}  // namespace vkloco::control
