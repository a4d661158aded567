#include "vkloco/shaders/embedded.hpp"

#include <string>

#include "vkloco/error.hpp"

namespace vkloco::shaders {

std::span<const std::uint32_t> spirv(std::string_view name) {
  for (const auto& [module_name, words] : all_modules()) {
    if (module_name == name) return words;
  }
  throw Error("no embedded shader named '" + std::string(name) + "' (shaders/CMakeLists.txt lists them)");
}

}  // namespace vkloco::shaders
