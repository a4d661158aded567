#pragma once
// 2-D GPU images. They stay in the GENERAL layout for their whole life, so that a pass can
// write one as a storage image or attachment and the next read it after a plain barrier.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "vkloco/gpu/context.hpp"

namespace vkloco::gpu {

// The pixel formats vkloco's kernels and renders use.
enum class ImageFormat {
  r32_float,     // depth in metres, residuals
  r32_uint,      // object ids
  rg32_float,    // ray tables
  rgba32_float,  // vertex and normal maps
  rgba8_unorm,   // colour
  depth32_float  // depth attachment of the renderer
};

// The size of one pixel of `format`.
std::size_t bytes_per_pixel(ImageFormat format);

// A 2-D Vulkan image, its memory and its view, owned: copies share it.
class Image {
 public:
  struct Impl;

  // A device-local image of width x height pixels; throws vkloco::Error when the device
  // cannot make it.
  static Image create(const Context& context, std::uint32_t width, std::uint32_t height,
                      ImageFormat format);

  // Its size in pixels.
  std::uint32_t width() const;
  std::uint32_t height() const;  // in pixels, as width()
  // The format it was created with.
  ImageFormat format() const;
  // width * height * bytes_per_pixel(format()).
  std::size_t size_bytes() const;

  // Whole-image copies through a one-off staging buffer (set-up time, not per frame).
  void upload(std::span<const std::byte> pixels) const;
  // Copies the whole image into `pixels` (size_bytes() long).
  void download(std::span<std::byte> pixels) const;

  // For engine/gpu's own types.
  const std::shared_ptr<Impl>& impl() const { return impl_; }

 private:
  explicit Image(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<Impl> impl_;
};

}  // namespace vkloco::gpu
