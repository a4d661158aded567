#pragma once
// Which Vulkan device vkloco runs on, and what it offers the pipeline. The choice and the
// warnings about a device's timers are pure functions of the devices' descriptions, so
// they are unit-tested without a driver.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vkloco/gpu/profile.hpp"

namespace vkloco::gpu {

// The kind of a physical device, as Vulkan reports it (VkPhysicalDeviceType).
enum class DeviceType { discrete, integrated, virtual_gpu, cpu, other };

// "discrete GPU", "integrated GPU", "virtual GPU", "CPU" or "other".
std::string_view to_string(DeviceType type);

// One of the device's memory heaps.
struct MemoryHeap {
  std::uint64_t size_bytes = 0;  // the heap's size
  bool device_local = false;  // VK_MEMORY_HEAP_DEVICE_LOCAL_BIT: the GPU's own memory
};

// The device limits that bound the pipeline's kernels and its profiling, read once from
// the driver (`vkloco devices --limits` prints them).
struct DeviceLimits {
  // Shared memory of one compute workgroup (maxComputeSharedMemorySize): the reductions
  // keep a slot per subgroup there.
  std::uint32_t max_compute_shared_memory_bytes = 0;
  // maxComputeWorkGroupSize (x, y, z) and maxComputeWorkGroupInvocations: the kernels'
  // workgroups (up to 256 invocations) must fit.
  std::array<std::uint32_t, 3> max_compute_workgroup_size{};
  std::uint32_t max_compute_workgroup_invocations = 0;  // (see max_compute_workgroup_size)
  // Nanoseconds per timestamp tick (timestampPeriod).
  float timestamp_period_ns = 0.0f;
  // Meaningful bits of a timestamp on the queue family vkloco submits to (graphics and
  // compute); 0: that queue has no timestamps.
  std::uint32_t timestamp_valid_bits = 0;
  // timestampComputeAndGraphics: every graphics and compute queue has timestamps; where
  // false only timestamp_valid_bits says whether vkloco's queue does.
  bool timestamp_compute_and_graphics = false;
  // The pipelineStatisticsQuery feature: invocation counts per region.
  bool pipeline_statistics_query = false;
  // The largest storage buffer range a descriptor may bind (maxStorageBufferRange).
  std::uint32_t max_storage_buffer_range_bytes = 0;
  // The widest 2-D image (maxImageDimension2D): bounds depth images and renders.
  std::uint32_t max_image_dimension_2d = 0;
};

// What vkloco needs to know of a physical device, read once from the driver.
struct DeviceInfo {
  std::uint32_t index = 0;  // position in the loader's enumeration
  std::string name;         // deviceName: "llvmpipe (LLVM 15.0.6, 256 bits)"
  DeviceType type = DeviceType::other;  // deviceType
  std::string driver_name;  // driverName: "llvmpipe", "NVIDIA"
  std::string driver_info;  // driverInfo: the driver's version string
  std::uint32_t api_version = 0;  // VK_MAKE_API_VERSION encoding
  std::uint32_t subgroup_size = 0;      // the driver's default for compute shaders
  std::uint32_t min_subgroup_size = 0;  // the range a pipeline may require (Vulkan 1.3)
  std::uint32_t max_subgroup_size = 0;  // (see min_subgroup_size)
  // The size every compute pipeline is created with (requiredSubgroupSize, full
  // subgroups): the reductions' order, and so their bits, depend on it, and a driver free
  // to choose could pick another per pipeline or per build (Intel 8-32, AMD 32/64).
  std::uint32_t pinned_subgroup_size = 0;
  std::vector<MemoryHeap> heaps;  // every memory heap, in the driver's order
  // 64-bit floats in shaders (shaderFloat64), enabled on the device when it has them:
  // kernels that must give the bits of a CPU reference computing in double need them
  // (engine/mask's depth rectification); nothing else does, so a device without them
  // stays usable.
  bool shader_float64 = false;
  // The limits the pipeline's kernels and its profiling depend on.
  DeviceLimits limits;
  // Empty when vkloco can run on the device; otherwise why it cannot.
  std::string unsupported_reason;
};

// "1.3.230" from a packed Vulkan version.
std::string api_version_string(std::uint32_t api_version);

// Why GPU timestamps on `device` would not measure the pipeline's GPU time, one sentence
// each; empty when they do. Timestamps are missing where the queue has no valid bits,
// and a CPU device (lavapipe) runs the commands one after another on the host, so its
// timestamps measure serialized work: in both cases vkloco-prof times per submission
// on the CPU instead.
std::vector<std::string> timing_warnings(const DeviceInfo& device);

// How vkloco-prof times regions on `device` by default (profile.hpp): with timestamps
// where the queue has them and the device overlaps work as a GPU does; per submission on
// the CPU where timing_warnings() warns (no timestamps, or a CPU device such as lavapipe).
ProfileTiming default_profile_timing(const DeviceInfo& device);

// The device to use. `selector` is empty (default: first usable discrete GPU, else
// integrated, else virtual, else CPU such as lavapipe, else other), an index, or a
// case-insensitive substring of the device name. Throws vkloco::Error naming the
// selector and listing the devices when nothing usable matches.
std::size_t choose_device(std::span<const DeviceInfo> devices, std::string_view selector);

}  // namespace vkloco::gpu
