#include "vkloco/gpu/context.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>

#include "gpu_objects.hpp"
#include "vkloco/error.hpp"

namespace vkloco::gpu {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";
constexpr std::uint32_t kRequiredApi = VK_API_VERSION_1_3;
// The fixed-order reduction keeps one shared slot per subgroup of a 256-wide workgroup
// (shaders/include/reduction.glsl), so it needs subgroups of at least 4 invocations.
constexpr std::uint32_t kMinSubgroupSize = 4;
// Compute pipelines require full subgroups of the pinned size, so the narrowest
// workgroup (64, shaders/camera/project_points.comp) must hold whole subgroups.
constexpr std::uint32_t kMaxPinnedSubgroupSize = 64;
constexpr std::uint32_t kReductionWorkgroupSize = 256;  // REDUCTION_WORKGROUP_SIZE
constexpr auto kSubmitTimeout = std::chrono::seconds(60);
// Grid-stride kernels on a CPU device run this many workgroups whatever the number of
// lavapipe's threads (LP_NUM_THREADS, cores): the reductions' partial sums, and so their
// bits, follow the workgroup count. Each workgroup with shared memory and a barrier costs
// lavapipe about 60 us, so few: 4 keeps up to 4 threads busy.
constexpr std::uint32_t kCpuDeviceWorkgroups = 4;

bool env_flag(const char* name, bool fallback) {
  const char* value = std::getenv(name);
  if (value == nullptr || *value == '\0') return fallback;
  const std::string v(value);
  if (v == "1" || v == "on" || v == "true") return true;
  if (v == "0" || v == "off" || v == "false") return false;
  throw Error(std::string(name) + " must be 1 or 0, got '" + v + "'");
}

DeviceType to_device_type(vk::PhysicalDeviceType type) {
  switch (type) {
    case vk::PhysicalDeviceType::eDiscreteGpu: return DeviceType::discrete;
    case vk::PhysicalDeviceType::eIntegratedGpu: return DeviceType::integrated;
    case vk::PhysicalDeviceType::eVirtualGpu: return DeviceType::virtual_gpu;
    case vk::PhysicalDeviceType::eCpu: return DeviceType::cpu;
    default: return DeviceType::other;
  }
}

std::optional<std::uint32_t> find_queue_family(const vk::raii::PhysicalDevice& device) {
  const auto families = device.getQueueFamilyProperties();
  const auto wanted = vk::QueueFlagBits::eGraphics | vk::QueueFlagBits::eCompute;
  for (std::uint32_t i = 0; i < families.size(); ++i) {
    if ((families[i].queueFlags & wanted) == wanted) return i;
  }
  return std::nullopt;
}

// The subgroup size to pin compute pipelines to: the driver's default where it fits
// the workgroups, else the widest that does; 0 when none does.
std::uint32_t pinned_subgroup_size(const DeviceInfo& info, std::uint32_t max_workgroup_subgroups) {
  std::uint32_t size = std::clamp(std::min(info.subgroup_size, kMaxPinnedSubgroupSize), info.min_subgroup_size,
                                  info.max_subgroup_size);
  if (size > kMaxPinnedSubgroupSize || size == 0 || size * max_workgroup_subgroups < kReductionWorkgroupSize) return 0;
  return size;
}

std::string unsupported_reason(const vk::raii::PhysicalDevice& device,
                               const vk::PhysicalDeviceProperties& props,
                               const vk::PhysicalDeviceSubgroupProperties& subgroup,
                               const DeviceInfo& info) {
  if (props.apiVersion < kRequiredApi) {
    return "Vulkan " + api_version_string(props.apiVersion) + " < 1.3 required";
  }
  if (!find_queue_family(device)) return "no queue family with graphics and compute";
  const auto chain = device.getFeatures2<vk::PhysicalDeviceFeatures2,
                                         vk::PhysicalDeviceVulkan13Features>();
  const auto& f13 = chain.get<vk::PhysicalDeviceVulkan13Features>();
  if (!f13.subgroupSizeControl || !f13.computeFullSubgroups) {
    return "no subgroup size control for compute shaders (subgroupSizeControl, computeFullSubgroups)";
  }
  // The depth renderer reads gl_PrimitiveID in its fragment shader, which Vulkan ties to
  // the geometry shader feature.
  if (!chain.get<vk::PhysicalDeviceFeatures2>().features.geometryShader) {
    return "no geometryShader feature (needed for gl_PrimitiveID in fragment shaders)";
  }
  if (!f13.synchronization2 || !f13.dynamicRendering || !f13.maintenance4) {
    return "missing a Vulkan 1.3 feature (synchronization2, dynamicRendering, maintenance4)";
  }
  const auto needed_ops = vk::SubgroupFeatureFlagBits::eBasic | vk::SubgroupFeatureFlagBits::eArithmetic;
  if (!(subgroup.supportedStages & vk::ShaderStageFlagBits::eCompute) ||
      (subgroup.supportedOperations & needed_ops) != needed_ops) {
    return "no subgroup arithmetic in compute shaders";
  }
  if (subgroup.subgroupSize < kMinSubgroupSize) {
    return "subgroup size " + std::to_string(subgroup.subgroupSize) + " < " +
           std::to_string(kMinSubgroupSize);
  }
  if (info.pinned_subgroup_size < kMinSubgroupSize) {
    return "no required subgroup size between " + std::to_string(kMinSubgroupSize) + " and " +
           std::to_string(kMaxPinnedSubgroupSize) + " for compute shaders (device range " +
           std::to_string(info.min_subgroup_size) + "-" + std::to_string(info.max_subgroup_size) + ")";
  }
  return {};
}

DeviceLimits describe_limits(const vk::raii::PhysicalDevice& device, const vk::PhysicalDeviceLimits& limits,
                             const vk::PhysicalDeviceFeatures& features) {
  DeviceLimits out;
  out.max_compute_shared_memory_bytes = limits.maxComputeSharedMemorySize;
  out.max_compute_workgroup_size = {limits.maxComputeWorkGroupSize[0], limits.maxComputeWorkGroupSize[1],
                                    limits.maxComputeWorkGroupSize[2]};
  out.max_compute_workgroup_invocations = limits.maxComputeWorkGroupInvocations;
  out.timestamp_period_ns = limits.timestampPeriod;
  // The queue family vkloco submits to, as create_device() picks it.
  if (const auto family = find_queue_family(device)) {
    out.timestamp_valid_bits = device.getQueueFamilyProperties()[*family].timestampValidBits;
  }
  out.timestamp_compute_and_graphics = limits.timestampComputeAndGraphics == VK_TRUE;
  out.pipeline_statistics_query = features.pipelineStatisticsQuery == VK_TRUE;
  out.max_storage_buffer_range_bytes = limits.maxStorageBufferRange;
  out.max_image_dimension_2d = limits.maxImageDimension2D;
  return out;
}

DeviceInfo describe(const vk::raii::PhysicalDevice& device, std::uint32_t index) {
  const auto chain = device.getProperties2<vk::PhysicalDeviceProperties2,
                                           vk::PhysicalDeviceSubgroupProperties,
                                           vk::PhysicalDeviceDriverProperties>();
  const auto& props = chain.get<vk::PhysicalDeviceProperties2>().properties;
  const auto& subgroup = chain.get<vk::PhysicalDeviceSubgroupProperties>();
  const auto& driver = chain.get<vk::PhysicalDeviceDriverProperties>();
  DeviceInfo info;
  info.index = index;
  info.name = props.deviceName.data();
  info.type = to_device_type(props.deviceType);
  info.driver_name = driver.driverName.data();
  info.driver_info = driver.driverInfo.data();
  info.api_version = props.apiVersion;
  info.subgroup_size = subgroup.subgroupSize;
  const vk::PhysicalDeviceFeatures features = device.getFeatures();
  info.shader_float64 = features.shaderFloat64 == VK_TRUE;
  info.limits = describe_limits(device, props.limits, features);
  const auto memory = device.getMemoryProperties();
  for (std::uint32_t h = 0; h < memory.memoryHeapCount; ++h) {
    info.heaps.push_back({memory.memoryHeaps[h].size,
                          bool(memory.memoryHeaps[h].flags & vk::MemoryHeapFlagBits::eDeviceLocal)});
  }
  // The subgroup size range is Vulkan 1.3's: an older device is refused below anyway.
  if (props.apiVersion >= kRequiredApi) {
    const auto control = device.getProperties2<vk::PhysicalDeviceProperties2,
                                               vk::PhysicalDeviceSubgroupSizeControlProperties>()
                             .get<vk::PhysicalDeviceSubgroupSizeControlProperties>();
    info.min_subgroup_size = control.minSubgroupSize;
    info.max_subgroup_size = control.maxSubgroupSize;
    if (control.requiredSubgroupSizeStages & vk::ShaderStageFlagBits::eCompute) {
      info.pinned_subgroup_size = pinned_subgroup_size(info, control.maxComputeWorkgroupSubgroups);
    }
  }
  info.unsupported_reason = unsupported_reason(device, props, subgroup, info);
  return info;
}

VKAPI_ATTR VkBool32 VKAPI_CALL on_validation_message(
    VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT types,
    const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  auto* log = static_cast<ValidationLog*>(user);
  const bool is_error = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  const std::string id = data->pMessageIdName ? data->pMessageIdName : "";
  const std::string text = data->pMessage ? data->pMessage : "";
  // Loader chatter (type GENERAL) is not a validation finding.
  if (!(types & (VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                 VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT))) {
    spdlog::debug("vulkan: {}", text);
    return VK_FALSE;
  }
  if (is_error) {
    spdlog::error("validation: {}", text);
  } else {
    spdlog::warn("validation: {}", text);
  }
  std::lock_guard lock(log->mutex);
  log->messages.push_back({is_error, id, text});
  return VK_FALSE;
}

bool has_layer(const vk::raii::Context& context, const char* name) {
  const auto layers = context.enumerateInstanceLayerProperties();
  return std::any_of(layers.begin(), layers.end(), [&](const vk::LayerProperties& l) {
    return std::strcmp(l.layerName.data(), name) == 0;
  });
}

void create_instance(Context::Impl& impl, bool validation) {
  std::vector<const char*> layers;
  std::vector<const char*> extensions;
  if (validation) {
    if (!has_layer(impl.context, kValidationLayer)) {
      throw Error("validation was requested (VKLOCO_VALIDATION or a debug build) but the "
                  "Khronos validation layer is not installed (Debian: vulkan-validationlayers)");
    }
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
  }
  if (impl.context.enumerateInstanceVersion() < kRequiredApi) {
    throw Error("the Vulkan loader is older than 1.3 (" +
                api_version_string(impl.context.enumerateInstanceVersion()) + ")");
  }
  const vk::ApplicationInfo app{.pApplicationName = "vkloco",
                                .applicationVersion = VK_MAKE_API_VERSION(0, 0, 1, 0),
                                .pEngineName = "vkloco",
                                .engineVersion = VK_MAKE_API_VERSION(0, 0, 1, 0),
                                .apiVersion = kRequiredApi};
  impl.validation_log = std::make_unique<ValidationLog>();
  const vk::DebugUtilsMessengerCreateInfoEXT messenger_info{
      .messageSeverity = vk::DebugUtilsMessageSeverityFlagBitsEXT::eWarning |
                         vk::DebugUtilsMessageSeverityFlagBitsEXT::eError,
      .messageType = vk::DebugUtilsMessageTypeFlagBitsEXT::eGeneral |
                     vk::DebugUtilsMessageTypeFlagBitsEXT::eValidation |
                     vk::DebugUtilsMessageTypeFlagBitsEXT::ePerformance,
      .pfnUserCallback = on_validation_message,
      .pUserData = impl.validation_log.get()};
  const std::array sync_validation{vk::ValidationFeatureEnableEXT::eSynchronizationValidation};
  const vk::ValidationFeaturesEXT features{
      .pNext = &messenger_info,
      .enabledValidationFeatureCount = static_cast<std::uint32_t>(sync_validation.size()),
      .pEnabledValidationFeatures = sync_validation.data()};
  const vk::InstanceCreateInfo info{
      .pNext = validation ? static_cast<const void*>(&features) : nullptr,
      .pApplicationInfo = &app,
      .enabledLayerCount = static_cast<std::uint32_t>(layers.size()),
      .ppEnabledLayerNames = layers.data(),
      .enabledExtensionCount = static_cast<std::uint32_t>(extensions.size()),
      .ppEnabledExtensionNames = extensions.data()};
  impl.instance = vk::raii::Instance(impl.context, info);
  if (validation) impl.messenger = vk::raii::DebugUtilsMessengerEXT(impl.instance, messenger_info);
}

void create_device(Context::Impl& impl) {
  impl.queue_family = *find_queue_family(impl.physical_device);
  impl.timestamp_valid_bits = impl.info.limits.timestamp_valid_bits;
  // Invocation counts per region for profiling (command_stream.cpp); free unless queried.
  impl.pipeline_statistics = impl.info.limits.pipeline_statistics_query;
  const float priority = 1.0f;
  const vk::DeviceQueueCreateInfo queue_info{.queueFamilyIndex = impl.queue_family,
                                             .queueCount = 1,
                                             .pQueuePriorities = &priority};
  vk::PhysicalDeviceVulkan13Features f13{.subgroupSizeControl = VK_TRUE,
                                         .computeFullSubgroups = VK_TRUE,
                                         .synchronization2 = VK_TRUE,
                                         .dynamicRendering = VK_TRUE,
                                         .maintenance4 = VK_TRUE};
  vk::PhysicalDeviceVulkan12Features f12{.pNext = &f13, .hostQueryReset = VK_FALSE};
  const vk::PhysicalDeviceFeatures2 features{.pNext = &f12,
                                             .features = {.geometryShader = VK_TRUE,
                                                          .pipelineStatisticsQuery = impl.pipeline_statistics ? VK_TRUE : VK_FALSE,
                                                          .shaderFloat64 = impl.info.shader_float64 ? VK_TRUE : VK_FALSE}};
  const vk::DeviceCreateInfo info{.pNext = &features,
                                  .queueCreateInfoCount = 1,
                                  .pQueueCreateInfos = &queue_info};
  impl.device = vk::raii::Device(impl.physical_device, info);
  keep_libraries_for_leak_reports();
  impl.queue = vk::raii::Queue(impl.device, impl.queue_family, 0);
  impl.transient_pool = vk::raii::CommandPool(
      impl.device, vk::CommandPoolCreateInfo{.flags = vk::CommandPoolCreateFlagBits::eTransient,
                                             .queueFamilyIndex = impl.queue_family});
}

std::vector<DeviceInfo> describe_all(const vk::raii::PhysicalDevices& devices) {
  std::vector<DeviceInfo> infos;
  for (std::uint32_t i = 0; i < devices.size(); ++i) infos.push_back(describe(devices[i], i));
  return infos;
}

[[noreturn]] void rethrow_init_failure(const vk::SystemError& e) {
  if (e.code() == vk::Result::eErrorIncompatibleDriver) {
    throw Error("no Vulkan device found: the loader has no usable driver (Debian: "
                "mesa-vulkan-drivers provides lavapipe; check VK_ICD_FILENAMES)");
  }
  throw Error(std::string("Vulkan initialisation failed: ") + e.what());
}

}  // namespace

std::uint32_t Context::Impl::find_memory_type(std::uint32_t type_bits,
                                              vk::MemoryPropertyFlags required,
                                              vk::MemoryPropertyFlags preferred) const {
  std::optional<std::uint32_t> fallback;
  for (std::uint32_t i = 0; i < memory.memoryTypeCount; ++i) {
    if (!(type_bits & (1u << i))) continue;
    const auto flags = memory.memoryTypes[i].propertyFlags;
    if ((flags & required) != required) continue;
    if ((flags & preferred) == preferred) return i;
    if (!fallback) fallback = i;
  }
  if (!fallback) throw Error("the GPU has no memory type for a " + vk::to_string(required) + " allocation");
  return *fallback;
}

vk::DeviceSize Context::Impl::largest_heap_bytes() const {
  vk::DeviceSize largest = 0;
  for (std::uint32_t i = 0; i < memory.memoryHeapCount; ++i) largest = std::max(largest, memory.memoryHeaps[i].size);
  return largest;
}

vk::raii::DeviceMemory Context::Impl::allocate_memory(const vk::MemoryRequirements& requirements,
                                                      vk::MemoryPropertyFlags required,
                                                      vk::MemoryPropertyFlags preferred, const std::string& what) const {
  const std::uint32_t type = find_memory_type(requirements.memoryTypeBits, required, preferred);
  const vk::DeviceSize heap_bytes = memory.memoryHeaps[memory.memoryTypes[type].heapIndex].size;
  const std::string on_device = " on the GPU '" + info.name + "'";
  if (requirements.size > heap_bytes) {
    throw Error("cannot allocate " + what + on_device + ": its memory heap holds " + mebibytes_text(heap_bytes));
  }
  try {
    return vk::raii::DeviceMemory(device, vk::MemoryAllocateInfo{.allocationSize = requirements.size,
                                                                 .memoryTypeIndex = type});
  } catch (const vk::SystemError& e) {
    throw Error("cannot allocate " + what + on_device + " (" + e.what() + "); vkloco holds " +
                mebibytes_text(live_memory_bytes.load()) + " of GPU memory already");
  }
}

std::chrono::steady_clock::time_point Context::Impl::submit_and_wait(const vk::raii::CommandBuffer& commands,
                                                                     const vk::raii::Fence& fence) const {
  auto wait_start = std::chrono::steady_clock::now();
  guarded_submission([&] {
    device.resetFences(*fence);
    const vk::CommandBufferSubmitInfo command_info{.commandBuffer = *commands};
    queue.submit2(vk::SubmitInfo2{.commandBufferInfoCount = 1, .pCommandBufferInfos = &command_info}, *fence);
    wait_start = std::chrono::steady_clock::now();
    const auto timeout_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(kSubmitTimeout).count();
    if (device.waitForFences(*fence, VK_TRUE, static_cast<std::uint64_t>(timeout_ns)) != vk::Result::eSuccess) {
      throw Error("the GPU did not finish its work within " + std::to_string(kSubmitTimeout.count()) + " s (" +
                  info.name + ")");
    }
  });
  return wait_start;
}

Context Context::create(const ContextOptions& options) {
  const bool validation = options.validation.value_or(
      env_flag("VKLOCO_VALIDATION", VKLOCO_VALIDATION_DEFAULT != 0));
  std::string selector = options.device_selector;
  if (selector.empty()) {
    if (const char* env = std::getenv("VKLOCO_DEVICE")) selector = env;
  }
  VulkanLibrary library = VulkanLibrary::open();
  const auto get_proc = library.get_instance_proc_addr();
  auto impl = std::make_shared<Impl>(std::move(library), get_proc);
  impl->options = options;
  try {
    create_instance(*impl, validation);
    vk::raii::PhysicalDevices devices(impl->instance);
    const std::vector<DeviceInfo> infos = describe_all(devices);
    const std::size_t chosen = choose_device(infos, selector);
    impl->physical_device = std::move(devices[chosen]);
    impl->info = infos[chosen];
    if (options.without_timestamps) impl->info.limits.timestamp_valid_bits = 0;
    impl->limits = impl->physical_device.getProperties().limits;
    impl->memory = impl->physical_device.getMemoryProperties();
    create_device(*impl);
  } catch (const vk::SystemError& e) {
    rethrow_init_failure(e);
  }
  spdlog::info("GPU: {} ({}, {}, Vulkan {}), validation {}", impl->info.name,
               to_string(impl->info.type), impl->info.driver_name,
               api_version_string(impl->info.api_version), validation ? "on" : "off");
  return Context(std::move(impl));
}

const DeviceInfo& Context::device() const { return impl_->info; }

bool Context::validation_enabled() const { return bool(*impl_->messenger); }

std::vector<ValidationMessage> Context::validation_messages() const {
  std::lock_guard lock(impl_->validation_log->mutex);
  return impl_->validation_log->messages;
}

void Context::wait_idle() const { impl_->device.waitIdle(); }

void Context::inject_fault(InjectedFault fault, int successful_submissions) const {
  if (successful_submissions < 0) {
    throw Error("inject_fault: successful_submissions must be >= 0, got " + std::to_string(successful_submissions));
  }
  impl_->faults.armed = fault;
  impl_->faults.submissions_before = successful_submissions;
}

bool Context::device_lost() const { return impl_->faults.lost; }

Context Context::recreated() const { return create(impl_->options); }

const ContextOptions& Context::options() const { return impl_->options; }

ProfileTiming Context::start_profiling(ProfileTiming timing) const {
  if (timing == ProfileTiming::timestamps && impl_->timestamp_valid_bits == 0) timing = ProfileTiming::submissions;
  ProfileLog& log = impl_->profile;
  std::lock_guard lock(log.mutex);
  log.submissions.clear();
  log.start = std::chrono::steady_clock::now();
  log.timing = timing;
  return timing;
}

void Context::stop_profiling() const { impl_->profile.timing = ProfileTiming::off; }

ProfileTiming Context::profile_timing() const { return impl_->profile.timing; }

Profile Context::take_profile() const {
  ProfileLog& log = impl_->profile;
  std::lock_guard lock(log.mutex);
  Profile out{.timing = log.timing, .submissions = std::move(log.submissions)};
  log.submissions.clear();
  return out;
}

std::uint32_t Context::grid_stride_groups(std::uint32_t items) const {
  const std::uint32_t needed = std::max<std::uint32_t>(1, (items + 255) / 256);
  if (impl_->options.grid_workgroups > 0) return std::min(needed, impl_->options.grid_workgroups);
  if (impl_->info.type == DeviceType::cpu) return std::min(needed, kCpuDeviceWorkgroups);
  return std::min<std::uint32_t>(needed, std::clamp<std::uint32_t>(items / 2048, 8, 256));
}

std::vector<DeviceInfo> list_devices() {
  VulkanLibrary library = VulkanLibrary::open();
  try {
    const vk::raii::Context context(library.get_instance_proc_addr());
    const vk::ApplicationInfo app{.pApplicationName = "vkloco", .apiVersion = kRequiredApi};
    const vk::raii::Instance instance(context, vk::InstanceCreateInfo{.pApplicationInfo = &app});
    vk::raii::PhysicalDevices devices(instance);
    return describe_all(devices);
  } catch (const vk::SystemError& e) {
    rethrow_init_failure(e);
  }
}

}  // namespace vkloco::gpu
