#pragma once
// Which Vulkan device vkloco runs on. The choice is a pure function of the devices'
// descriptions, so it is unit-tested without a driver.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace vkloco::gpu {

enum class DeviceType { discrete, integrated, virtual_gpu, cpu, other };

std::string_view to_string(DeviceType type);

struct MemoryHeap {
  std::uint64_t size_bytes = 0;
  bool device_local = false;
};

// What vkloco needs to know of a physical device, read once from the driver.
struct DeviceInfo {
  std::uint32_t index = 0;  // position in the loader's enumeration
  std::string name;
  DeviceType type = DeviceType::other;
  std::string driver_name;
  std::string driver_info;
  std::uint32_t api_version = 0;  // VK_MAKE_API_VERSION encoding
  std::uint32_t subgroup_size = 0;      // the driver's default for compute shaders
  std::uint32_t min_subgroup_size = 0;  // the range a pipeline may require (Vulkan 1.3)
  std::uint32_t max_subgroup_size = 0;
  // The size every compute pipeline is created with (requiredSubgroupSize, full
  // subgroups): the reductions' order, and so their bits, depend on it, and a driver free
  // to choose could pick another per pipeline or per build (Intel 8-32, AMD 32/64).
  std::uint32_t pinned_subgroup_size = 0;
  std::vector<MemoryHeap> heaps;
  // 64-bit floats in shaders (shaderFloat64), enabled on the device when it has them:
  // kernels that must give the bits of a CPU reference computing in double need them
  // (engine/mask's depth rectification); nothing else does, so a device without them
  // stays usable.
  bool shader_float64 = false;
  // Empty when vkloco can run on the device; otherwise why it cannot.
  std::string unsupported_reason;
};

// "1.3.230" from a packed Vulkan version.
std::string api_version_string(std::uint32_t api_version);

// The device to use. `selector` is empty (default: first usable discrete GPU, else
// integrated, else virtual, else CPU such as lavapipe, else other), an index, or a
// case-insensitive substring of the device name. Throws vkloco::Error naming the
// selector and listing the devices when nothing usable matches.
std::size_t choose_device(std::span<const DeviceInfo> devices, std::string_view selector);

}  // namespace vkloco::gpu
