#include "vkloco/gpu/buffer.hpp"

#include <cassert>
#include <cstring>

#include "gpu_objects.hpp"
#include "vkloco/error.hpp"

namespace vkloco::gpu {
namespace {

vk::BufferUsageFlags usage_of(BufferKind kind) {
  using U = vk::BufferUsageFlagBits;
  switch (kind) {
    case BufferKind::device:
      return U::eStorageBuffer | U::eUniformBuffer | U::eVertexBuffer | U::eIndexBuffer |
             U::eIndirectBuffer | U::eTransferSrc | U::eTransferDst;
    case BufferKind::upload:
      return U::eTransferSrc | U::eUniformBuffer | U::eStorageBuffer | U::eIndirectBuffer;
    case BufferKind::readback:
      return U::eTransferDst | U::eStorageBuffer;
  }
  return {};
}

void check_range(const Buffer::Impl& b, std::size_t offset, std::size_t size) {
  if (offset > b.size_bytes || size > b.size_bytes - offset) {
    throw Error("buffer access of " + std::to_string(size) + " bytes at offset " +
                std::to_string(offset) + " exceeds the buffer's " +
                std::to_string(b.size_bytes) + " bytes");
  }
}

}  // namespace

Buffer Buffer::create(const Context& context, std::size_t size_bytes, BufferKind kind) {
  if (size_bytes == 0) throw Error("a GPU buffer must not be empty");
  auto impl = std::make_shared<Impl>();
  impl->context = context.impl();
  impl->kind = kind;
  impl->size_bytes = size_bytes;
  const Context::Impl& ctx = *impl->context;
  const std::string what = "a GPU buffer of " + mebibytes_text(size_bytes);
  // Before Vulkan sees it: a buffer larger than any heap is the caller's error (a size
  // computed from a bad input), not the device's.
  if (size_bytes > ctx.largest_heap_bytes()) {
    throw Error("cannot allocate " + what + " on the GPU '" + ctx.info.name + "': its largest memory heap holds " +
                mebibytes_text(ctx.largest_heap_bytes()));
  }
  try {
    impl->buffer = vk::raii::Buffer(ctx.device, vk::BufferCreateInfo{.size = size_bytes, .usage = usage_of(kind)});
  } catch (const vk::SystemError& e) {
    throw Error("cannot create " + what + " on the GPU '" + ctx.info.name + "' (" + e.what() + ")");
  }
  const auto requirements = impl->buffer.getMemoryRequirements();
  using M = vk::MemoryPropertyFlagBits;
  const vk::MemoryPropertyFlags required =
      kind == BufferKind::device ? vk::MemoryPropertyFlags{} : (M::eHostVisible | M::eHostCoherent);
  const vk::MemoryPropertyFlags preferred = kind == BufferKind::device   ? vk::MemoryPropertyFlags(M::eDeviceLocal)
                                            : kind == BufferKind::readback ? required | M::eHostCached
                                                                           : required;
  impl->memory = ctx.allocate_memory(requirements, required, preferred, what);
  impl->counted = CountedBytes(impl->context->live_memory_bytes, requirements.size);
  impl->buffer.bindMemory(*impl->memory, 0);
  if (kind != BufferKind::device) impl->mapped = impl->memory.mapMemory(0, VK_WHOLE_SIZE);
  return Buffer(std::move(impl));
}

std::size_t Buffer::size_bytes() const { return impl_->size_bytes; }
BufferKind Buffer::kind() const { return impl_->kind; }

void Buffer::upload(std::span<const std::byte> data, std::size_t offset_bytes) const {
  check_range(*impl_, offset_bytes, data.size());
  if (data.empty()) return;
  if (impl_->mapped != nullptr) {
    std::memcpy(static_cast<std::byte*>(impl_->mapped) + offset_bytes, data.data(), data.size());
    return;
  }
  Buffer staging = Buffer::create(Context(impl_->context), data.size(), BufferKind::upload);
  std::memcpy(staging.impl_->mapped, data.data(), data.size());
  impl_->context->run_one_off([&](const vk::raii::CommandBuffer& commands) {
    commands.copyBuffer(*staging.impl_->buffer, *impl_->buffer,
                        vk::BufferCopy{.srcOffset = 0, .dstOffset = offset_bytes, .size = data.size()});
  });
}

void Buffer::download(std::span<std::byte> data, std::size_t offset_bytes) const {
  check_range(*impl_, offset_bytes, data.size());
  if (data.empty()) return;
  if (impl_->mapped != nullptr) {
    std::memcpy(data.data(), static_cast<const std::byte*>(impl_->mapped) + offset_bytes, data.size());
    return;
  }
  Buffer staging = Buffer::create(Context(impl_->context), data.size(), BufferKind::readback);
  impl_->context->run_one_off([&](const vk::raii::CommandBuffer& commands) {
    commands.copyBuffer(*impl_->buffer, *staging.impl_->buffer,
                        vk::BufferCopy{.srcOffset = offset_bytes, .dstOffset = 0, .size = data.size()});
  });
  std::memcpy(data.data(), staging.impl_->mapped, data.size());
}

}  // namespace vkloco::gpu
