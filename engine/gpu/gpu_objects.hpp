#pragma once
// Definitions of the public GPU types' implementations, shared by engine/gpu's sources.

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "counted_bytes.hpp"
#include "vkloco/gpu/buffer.hpp"
#include "vkloco/gpu/command_stream.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/gpu/image.hpp"
#include "vkloco/gpu/pipeline.hpp"
#include "vkloco/number_text.hpp"
#include "vulkan.hpp"
#include "vulkan_library.hpp"

namespace vkloco::gpu {

// Collects what the validation layer reports; it outlives the messenger that feeds it.
struct ValidationLog {
  mutable std::mutex mutex;
  std::vector<ValidationMessage> messages;
};

// What a profiling context collects (profile.hpp). `timing` is read at every region and
// submission, so it is atomic; the samples are guarded by the mutex.
struct ProfileLog {
  std::atomic<ProfileTiming> timing{ProfileTiming::off};
  std::chrono::steady_clock::time_point start;
  std::mutex mutex;
  std::vector<SubmissionSample> submissions;
};

// Bytes as a message quotes them ("12.0 MiB").
inline std::string mebibytes_text(std::uint64_t bytes) {
  return fixed_text(double(bytes) / (1024.0 * 1024.0), 1) + " MiB";
}

struct Context::Impl {
  VulkanLibrary library;
  vk::raii::Context context;
  vk::raii::Instance instance = nullptr;
  std::unique_ptr<ValidationLog> validation_log;
  vk::raii::DebugUtilsMessengerEXT messenger = nullptr;
  vk::raii::PhysicalDevice physical_device = nullptr;
  DeviceInfo info;
  ContextOptions options;  // as created, for Context::recreated()
  vk::PhysicalDeviceLimits limits;
  vk::PhysicalDeviceMemoryProperties memory;
  std::uint32_t queue_family = 0;
  std::uint32_t timestamp_valid_bits = 0;
  bool pipeline_statistics = false;  // the feature, enabled where the device has it
  ProfileLog profile;
  vk::raii::Device device = nullptr;
  vk::raii::Queue queue = nullptr;
  vk::raii::CommandPool transient_pool = nullptr;  // one-off set-up copies
  std::atomic<std::uint64_t> live_memory_bytes{0};  // of every live Buffer and Image

  Impl(VulkanLibrary lib, PFN_vkGetInstanceProcAddr get_proc)
      : library(std::move(lib)), context(get_proc) {}

  // A test's injected fault (Context::inject_fault), and whether the device was lost.
  struct Faults {
    std::optional<InjectedFault> armed;
    int submissions_before = 0;
    bool lost = false;
  };
  mutable Faults faults;

  std::uint32_t find_memory_type(std::uint32_t type_bits, vk::MemoryPropertyFlags required,
                                 vk::MemoryPropertyFlags preferred) const;
  // The size of the largest memory heap, which no single allocation can exceed.
  vk::DeviceSize largest_heap_bytes() const;
  // Memory for `requirements` of a type with `required` (and `preferred` where one has
  // it). Throws vkloco::Error naming `what` (e.g. "a GPU buffer of 12 MiB") when the
  // allocation is larger than its heap or the device or host is out of memory.
  vk::raii::DeviceMemory allocate_memory(const vk::MemoryRequirements& requirements, vk::MemoryPropertyFlags required,
                                         vk::MemoryPropertyFlags preferred, const std::string& what) const;
  // Runs `submit` (a queue submission and its wait) unless the device was lost or an
  // injected fault is due; throws DeviceLost or SubmissionFailed for those, and for the
  // device's own VK_ERROR_DEVICE_LOST and other submission errors.
  template <class Submit>
  void guarded_submission(Submit&& submit) const;
  // Records with `record`, submits and waits; for set-up work only.
  template <class Record>
  void run_one_off(Record&& record) const;
  // Submits `commands` and waits for `fence` (reset first) at most a minute, through
  // guarded_submission(): a device that does not finish is an error, not a hang. Returns
  // when the wait began.
  std::chrono::steady_clock::time_point submit_and_wait(const vk::raii::CommandBuffer& commands,
                                                        const vk::raii::Fence& fence) const;
};

struct Buffer::Impl {
  std::shared_ptr<Context::Impl> context;
  BufferKind kind = BufferKind::device;
  std::size_t size_bytes = 0;
  vk::raii::DeviceMemory memory = nullptr;
  CountedBytes counted;  // memory's size
  vk::raii::Buffer buffer = nullptr;
  void* mapped = nullptr;  // host kinds only
};

struct Image::Impl {
  std::shared_ptr<Context::Impl> context;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  ImageFormat format = ImageFormat::r32_float;
  vk::raii::DeviceMemory memory = nullptr;
  CountedBytes counted;  // memory's size
  vk::raii::Image image = nullptr;
  vk::raii::ImageView view = nullptr;
  vk::raii::Sampler sampler = nullptr;  // for sampled_image bindings
};

struct Pipeline::Impl {
  std::shared_ptr<Context::Impl> context;
  std::string name;
  std::vector<BindingType> bindings;
  std::uint32_t push_constant_bytes = 0;
  vk::PipelineBindPoint bind_point = vk::PipelineBindPoint::eCompute;
  vk::ShaderStageFlags stages;
  vk::raii::DescriptorSetLayout set_layout = nullptr;
  vk::raii::PipelineLayout layout = nullptr;
  vk::raii::Pipeline pipeline = nullptr;
};

struct DescriptorSet::Impl {
  std::shared_ptr<Context::Impl> context;
  std::shared_ptr<Pipeline::Impl> pipeline;
  vk::raii::DescriptorPool pool = nullptr;
  vk::raii::DescriptorSet set = nullptr;
  std::vector<bool> bound;
};

vk::Format to_vk(ImageFormat format);
vk::ImageSubresourceRange whole_image(ImageFormat format);
vk::BufferImageCopy whole_image_copy(const Image::Impl& image);
void record_layout_change(const vk::raii::CommandBuffer& commands, const Image::Impl& image,
                          vk::ImageLayout from, vk::ImageLayout to);
void record_copy_to_image(const vk::raii::CommandBuffer& commands, vk::Buffer src,
                          const Image::Impl& dst);
void record_copy_from_image(const vk::raii::CommandBuffer& commands, const Image::Impl& src,
                            vk::Buffer dst);

// Orders everything this command buffer does after all earlier submissions on the queue,
// so that each recording only needs barriers between its own commands.
void record_submission_start(const vk::raii::CommandBuffer& commands);
// Makes the recording's transfer and shader writes visible to host reads after the wait.
void record_host_readback_barrier(const vk::raii::CommandBuffer& commands);

template <class Submit>
void Context::Impl::guarded_submission(Submit&& submit) const {
  const std::string device_name = "the GPU '" + info.name + "'";
  if (faults.lost) throw DeviceLost(device_name + " was lost earlier: make a new context and its objects");
  if (faults.armed && faults.submissions_before-- == 0) {
    const InjectedFault fault = *faults.armed;
    faults.armed.reset();
    if (fault == InjectedFault::device_lost) {
      faults.lost = true;
      throw DeviceLost(device_name + " was lost (an injected fault): make a new context and its objects");
    }
    throw SubmissionFailed("a submission to " + device_name + " failed (an injected fault)");
  }
  try {
    submit();
  } catch (const vk::DeviceLostError& e) {
    faults.lost = true;
    throw DeviceLost(device_name + " was lost (" + e.what() + "): make a new context and its objects");
  } catch (const vk::SystemError& e) {
    throw SubmissionFailed("a submission to " + device_name + " failed: " + e.what());
  }
}

template <class Record>
void Context::Impl::run_one_off(Record&& record) const {
  vk::raii::CommandBuffers buffers(
      device, vk::CommandBufferAllocateInfo{.commandPool = *transient_pool,
                                            .level = vk::CommandBufferLevel::ePrimary,
                                            .commandBufferCount = 1});
  const vk::raii::CommandBuffer& commands = buffers.front();
  commands.begin(vk::CommandBufferBeginInfo{
      .flags = vk::CommandBufferUsageFlagBits::eOneTimeSubmit});
  record_submission_start(commands);
  record(commands);
  record_host_readback_barrier(commands);
  commands.end();
  const vk::raii::Fence fence(device, vk::FenceCreateInfo{});
  submit_and_wait(commands, fence);
}

}  // namespace vkloco::gpu
