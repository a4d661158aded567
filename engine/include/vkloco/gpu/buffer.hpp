#pragma once
// GPU buffers. Device buffers live in device-local memory and are filled through a
// staging copy; upload and readback buffers are host-mapped for per-frame transfers.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "vkloco/gpu/context.hpp"

namespace vkloco::gpu {

// Where a buffer lives, and so who writes and reads it.
enum class BufferKind {
  device,    // storage/uniform/vertex/index buffer in device-local memory
  upload,    // host-written, read by the device (staging, uniforms written per frame)
  readback,  // written by the device, read by the host
};

// A Vulkan buffer and its memory, owned: copies share it.
class Buffer {
 public:
  struct Impl;

  // Allocates `size_bytes` of `kind`; throws vkloco::Error when the device has no memory for it.
  static Buffer create(const Context& context, std::size_t size_bytes, BufferKind kind);

  // The size it was created with.
  std::size_t size_bytes() const;
  BufferKind kind() const;  // where it lives

  // Copies host data into the buffer at `offset_bytes`. Device buffers go through a
  // one-off staging copy and a wait (set-up time, not per frame).
  void upload(std::span<const std::byte> data, std::size_t offset_bytes = 0) const;
  // Copies buffer contents to the host; device buffers through a one-off staging copy.
  void download(std::span<std::byte> data, std::size_t offset_bytes = 0) const;

  // upload() of typed values.
  template <class T>
  void upload_span(std::span<const T> values, std::size_t offset_bytes = 0) const {
    upload(std::as_bytes(values), offset_bytes);
  }
  // download() into typed values.
  template <class T>
  void download_span(std::span<T> values, std::size_t offset_bytes = 0) const {
    download(std::as_writable_bytes(values), offset_bytes);
  }

  // For engine/gpu's own types.
  const std::shared_ptr<Impl>& impl() const { return impl_; }

 private:
  explicit Buffer(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<Impl> impl_;
};

}  // namespace vkloco::gpu
