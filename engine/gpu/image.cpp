#include "vkloco/gpu/image.hpp"

#include <cstring>

#include "gpu_objects.hpp"
#include "vkloco/error.hpp"

namespace vkloco::gpu {
namespace {

bool is_depth(ImageFormat format) { return format == ImageFormat::depth32_float; }

vk::ImageUsageFlags usage_of(ImageFormat format) {
  using U = vk::ImageUsageFlagBits;
  const vk::ImageUsageFlags common = U::eSampled | U::eTransferSrc | U::eTransferDst;
  if (is_depth(format)) return common | U::eDepthStencilAttachment;
  return common | U::eStorage | U::eColorAttachment;
}

vk::FormatFeatureFlags features_needed(ImageFormat format) {
  using F = vk::FormatFeatureFlagBits;
  const vk::FormatFeatureFlags common = F::eSampledImage | F::eTransferSrc | F::eTransferDst;
  if (is_depth(format)) return common | F::eDepthStencilAttachment;
  return common | F::eStorageImage | F::eColorAttachment;
}

vk::ImageAspectFlags aspect_of(ImageFormat format) {
  return is_depth(format) ? vk::ImageAspectFlagBits::eDepth : vk::ImageAspectFlagBits::eColor;
}

const char* name_of(ImageFormat format) {
  switch (format) {
    case ImageFormat::r32_float: return "r32_float";
    case ImageFormat::r32_uint: return "r32_uint";
    case ImageFormat::rg32_float: return "rg32_float";
    case ImageFormat::rgba32_float: return "rgba32_float";
    case ImageFormat::rgba8_unorm: return "rgba8_unorm";
    case ImageFormat::depth32_float: return "depth32_float";
  }
  return "?";
}

}  // namespace

vk::Format to_vk(ImageFormat format) {
  switch (format) {
    case ImageFormat::r32_float: return vk::Format::eR32Sfloat;
    case ImageFormat::r32_uint: return vk::Format::eR32Uint;
    case ImageFormat::rg32_float: return vk::Format::eR32G32Sfloat;
    case ImageFormat::rgba32_float: return vk::Format::eR32G32B32A32Sfloat;
    case ImageFormat::rgba8_unorm: return vk::Format::eR8G8B8A8Unorm;
    case ImageFormat::depth32_float: return vk::Format::eD32Sfloat;
  }
  return vk::Format::eUndefined;
}

std::size_t bytes_per_pixel(ImageFormat format) {
  switch (format) {
    case ImageFormat::r32_float:
    case ImageFormat::r32_uint:
    case ImageFormat::rgba8_unorm:
    case ImageFormat::depth32_float: return 4;
    case ImageFormat::rg32_float: return 8;
    case ImageFormat::rgba32_float: return 16;
  }
  return 0;
}

vk::ImageSubresourceRange whole_image(ImageFormat format) {
  return {.aspectMask = aspect_of(format), .baseMipLevel = 0, .levelCount = 1,
          .baseArrayLayer = 0, .layerCount = 1};
}

Image Image::create(const Context& context, std::uint32_t width, std::uint32_t height,
                    ImageFormat format) {
  if (width == 0 || height == 0) {
    throw Error("a GPU image must not be empty, got " + std::to_string(width) + "x" +
                std::to_string(height));
  }
  auto impl = std::make_shared<Impl>();
  impl->context = context.impl();
  impl->width = width;
  impl->height = height;
  impl->format = format;
  const Context::Impl& ctx = *impl->context;
  const std::string what = "a " + std::to_string(width) + "x" + std::to_string(height) + " " + name_of(format) + " image";
  if (width > ctx.limits.maxImageDimension2D || height > ctx.limits.maxImageDimension2D) {
    throw Error("cannot create " + what + " on the GPU '" + ctx.info.name + "': its images are at most " +
                std::to_string(ctx.limits.maxImageDimension2D) + " pixels wide and high");
  }
  const auto props = ctx.physical_device.getFormatProperties(to_vk(format));
  if ((props.optimalTilingFeatures & features_needed(format)) != features_needed(format)) {
    throw Error(std::string("the GPU does not support ") + name_of(format) +
                " images for storage, sampling and rendering");
  }
  impl->image = vk::raii::Image(ctx.device, vk::ImageCreateInfo{
      .imageType = vk::ImageType::e2D,
      .format = to_vk(format),
      .extent = {width, height, 1},
      .mipLevels = 1,
      .arrayLayers = 1,
      .samples = vk::SampleCountFlagBits::e1,
      .tiling = vk::ImageTiling::eOptimal,
      .usage = usage_of(format),
      .initialLayout = vk::ImageLayout::eUndefined});
  const auto requirements = impl->image.getMemoryRequirements();
  impl->memory = ctx.allocate_memory(requirements, {}, vk::MemoryPropertyFlagBits::eDeviceLocal, what);
  impl->counted = CountedBytes(impl->context->live_memory_bytes, requirements.size);
  impl->image.bindMemory(*impl->memory, 0);
  impl->view = vk::raii::ImageView(ctx.device, vk::ImageViewCreateInfo{
      .image = *impl->image, .viewType = vk::ImageViewType::e2D, .format = to_vk(format),
      .subresourceRange = whole_image(format)});
  // Nearest sampling at texel centres: sampled images are looked up, not filtered.
  impl->sampler = vk::raii::Sampler(ctx.device, vk::SamplerCreateInfo{
      .magFilter = vk::Filter::eNearest, .minFilter = vk::Filter::eNearest,
      .mipmapMode = vk::SamplerMipmapMode::eNearest,
      .addressModeU = vk::SamplerAddressMode::eClampToEdge,
      .addressModeV = vk::SamplerAddressMode::eClampToEdge,
      .addressModeW = vk::SamplerAddressMode::eClampToEdge});
  ctx.run_one_off([&](const vk::raii::CommandBuffer& commands) {
    const vk::ImageMemoryBarrier2 to_general{
        .srcStageMask = vk::PipelineStageFlagBits2::eNone,
        .dstStageMask = vk::PipelineStageFlagBits2::eAllCommands,
        .dstAccessMask = vk::AccessFlagBits2::eMemoryRead | vk::AccessFlagBits2::eMemoryWrite,
        .oldLayout = vk::ImageLayout::eUndefined,
        .newLayout = vk::ImageLayout::eGeneral,
        .image = *impl->image,
        .subresourceRange = whole_image(format)};
    commands.pipelineBarrier2(vk::DependencyInfo{.imageMemoryBarrierCount = 1,
                                                 .pImageMemoryBarriers = &to_general});
  });
  return Image(std::move(impl));
}

std::uint32_t Image::width() const { return impl_->width; }
std::uint32_t Image::height() const { return impl_->height; }
ImageFormat Image::format() const { return impl_->format; }
std::size_t Image::size_bytes() const {
  return std::size_t{impl_->width} * impl_->height * bytes_per_pixel(impl_->format);
}

void record_copy_to_image(const vk::raii::CommandBuffer& commands, vk::Buffer src,
                          const Image::Impl& dst) {
  record_layout_change(commands, dst, vk::ImageLayout::eGeneral, vk::ImageLayout::eTransferDstOptimal);
  commands.copyBufferToImage(src, *dst.image, vk::ImageLayout::eTransferDstOptimal,
                             whole_image_copy(dst));
  record_layout_change(commands, dst, vk::ImageLayout::eTransferDstOptimal, vk::ImageLayout::eGeneral);
}

void record_copy_from_image(const vk::raii::CommandBuffer& commands, const Image::Impl& src,
                            vk::Buffer dst) {
  record_layout_change(commands, src, vk::ImageLayout::eGeneral, vk::ImageLayout::eTransferSrcOptimal);
  commands.copyImageToBuffer(*src.image, vk::ImageLayout::eTransferSrcOptimal, dst,
                             whole_image_copy(src));
  record_layout_change(commands, src, vk::ImageLayout::eTransferSrcOptimal, vk::ImageLayout::eGeneral);
}

// Images live in GENERAL; copies move them to the transfer layout the copy prefers and
// back, ordered against everything before and after on the queue.
void record_layout_change(const vk::raii::CommandBuffer& commands, const Image::Impl& image,
                          vk::ImageLayout from, vk::ImageLayout to) {
  const vk::ImageMemoryBarrier2 barrier{
      .srcStageMask = vk::PipelineStageFlagBits2::eAllCommands,
      .srcAccessMask = vk::AccessFlagBits2::eMemoryWrite,
      .dstStageMask = vk::PipelineStageFlagBits2::eAllCommands,
      .dstAccessMask = vk::AccessFlagBits2::eMemoryRead | vk::AccessFlagBits2::eMemoryWrite,
      .oldLayout = from,
      .newLayout = to,
      .image = *image.image,
      .subresourceRange = whole_image(image.format)};
  commands.pipelineBarrier2(vk::DependencyInfo{.imageMemoryBarrierCount = 1,
                                               .pImageMemoryBarriers = &barrier});
}

vk::BufferImageCopy whole_image_copy(const Image::Impl& image) {
  return {.bufferOffset = 0, .bufferRowLength = 0, .bufferImageHeight = 0,
          .imageSubresource = {.aspectMask = aspect_of(image.format), .mipLevel = 0,
                               .baseArrayLayer = 0, .layerCount = 1},
          .imageOffset = {0, 0, 0},
          .imageExtent = {image.width, image.height, 1}};
}

void Image::upload(std::span<const std::byte> pixels) const {
  if (pixels.size() != size_bytes()) {
    throw Error("image upload of " + std::to_string(pixels.size()) + " bytes, expected " +
                std::to_string(size_bytes()));
  }
  Buffer staging = Buffer::create(Context(impl_->context), pixels.size(), BufferKind::upload);
  staging.upload(pixels);
  impl_->context->run_one_off([&](const vk::raii::CommandBuffer& commands) {
    record_copy_to_image(commands, *staging.impl()->buffer, *impl_);
  });
}

void Image::download(std::span<std::byte> pixels) const {
  if (pixels.size() != size_bytes()) {
    throw Error("image download into " + std::to_string(pixels.size()) + " bytes, expected " +
                std::to_string(size_bytes()));
  }
  Buffer staging = Buffer::create(Context(impl_->context), pixels.size(), BufferKind::readback);
  impl_->context->run_one_off([&](const vk::raii::CommandBuffer& commands) {
    record_copy_from_image(commands, *impl_, *staging.impl()->buffer);
  });
  staging.download(pixels);
}

}  // namespace vkloco::gpu
