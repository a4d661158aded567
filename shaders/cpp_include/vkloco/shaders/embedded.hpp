#pragma once
// The SPIR-V modules compiled from shaders/ at build time, by their path below shaders/
// (e.g. "gpu/reduce_sum_partials.comp").

#include <cstdint>
#include <span>
#include <string_view>
#include <utility>

namespace vkloco::shaders {

// Every embedded module as (name, SPIR-V words).
std::span<const std::pair<std::string_view, std::span<const std::uint32_t>>> all_modules();

// The SPIR-V of one module; throws vkloco::Error naming the module if it is not embedded.
std::span<const std::uint32_t> spirv(std::string_view name);

}  // namespace vkloco::shaders
