#include "vkloco/gpu/memory_usage.hpp"

#include <algorithm>
#include <cstring>

#include "gpu_objects.hpp"

namespace vkloco::gpu {
namespace {

bool has_memory_budget(const vk::raii::PhysicalDevice& device) {
  const auto extensions = device.enumerateDeviceExtensionProperties();
  return std::any_of(extensions.begin(), extensions.end(), [](const vk::ExtensionProperties& e) {
    return std::strcmp(e.extensionName.data(), VK_EXT_MEMORY_BUDGET_EXTENSION_NAME) == 0;
  });
}

}  // namespace

// A physical-device query of a device extension needs the physical device to support it,
// not the logical device to enable it (Vulkan 1.1's rule for physical-device-level
// functionality of device extensions).
DeviceMemoryUsage device_memory_usage(const Context& context) {
  const Context::Impl& impl = *context.impl();
  DeviceMemoryUsage usage{.engine_bytes = impl.live_memory_bytes.load(), .driver_used_bytes = {},
                          .driver_budget_bytes = {}};
  if (!has_memory_budget(impl.physical_device)) return usage;
  const auto chain = impl.physical_device.getMemoryProperties2<vk::PhysicalDeviceMemoryProperties2,
                                                                vk::PhysicalDeviceMemoryBudgetPropertiesEXT>();
  const vk::PhysicalDeviceMemoryProperties& memory = chain.get<vk::PhysicalDeviceMemoryProperties2>().memoryProperties;
  const vk::PhysicalDeviceMemoryBudgetPropertiesEXT& budget = chain.get<vk::PhysicalDeviceMemoryBudgetPropertiesEXT>();
  usage.driver_used_bytes = usage.driver_budget_bytes = 0;
  for (std::uint32_t heap = 0; heap < memory.memoryHeapCount; ++heap) {
    *usage.driver_used_bytes += budget.heapUsage[heap];
    *usage.driver_budget_bytes += budget.heapBudget[heap];
  }
  return usage;
}

}  // namespace vkloco::gpu
