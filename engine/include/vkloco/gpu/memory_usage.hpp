#pragma once
// How much device memory the process uses now: what a long run (tools/reliability's soak)
// samples to show that GPU memory stays flat. Two figures: the driver's, through
// VK_EXT_memory_budget where the device has it (lavapipe 22.3 does not), and the engine's
// own count of its live allocations, which every device has.

#include <cstdint>
#include <optional>

#include "vkloco/gpu/context.hpp"

namespace vkloco::gpu {

struct DeviceMemoryUsage {
  // The device memory of every Buffer and Image of the context alive now (their
  // allocations' sizes).
  std::uint64_t engine_bytes = 0;
  // The driver's estimate of the process's use (heapUsage) and budget (heapBudget), summed
  // over the heaps; none without VK_EXT_memory_budget.
  std::optional<std::uint64_t> driver_used_bytes;
  std::optional<std::uint64_t> driver_budget_bytes;
};

// The usage now.
DeviceMemoryUsage device_memory_usage(const Context& context);

}  // namespace vkloco::gpu
