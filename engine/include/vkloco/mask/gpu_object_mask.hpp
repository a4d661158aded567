#pragma once
// mask::object_mask and mask::apply_mask on the GPU (shaders/mask/object_mask_*.comp):
// the same disc dilation, pixel for pixel, in two 1-D passes.

#include <cstdint>
#include <memory>
#include <span>

#include "vkloco/gpu/context.hpp"
#include "vkloco/mask/object_mask.hpp"

namespace vkloco::mask {

// The object mask of an id image and its application to depth and colour, on the GPU.
class GpuObjectMask {
 public:
  // Kernels and buffers for id images of width x height, made once. Throws vkloco::Error
  // for a size that is not positive.
  static GpuObjectMask create(const gpu::Context& context, int width, int height);
  ~GpuObjectMask();
  // Movable, not copyable: it owns GPU buffers and pipelines.
  GpuObjectMask(GpuObjectMask&&) noexcept;
  GpuObjectMask& operator=(GpuObjectMask&&) noexcept;  // the same by assignment

  // The size of the id images it was made for.
  int width() const;
  int height() const;  // as width()

  // object_mask(object_ids, width(), height(), margin_px, only_ids), computed on the GPU;
  // the same mask and the same errors.
  Mask compute(std::span<const std::uint32_t> object_ids, int margin_px,
               std::span<const std::uint32_t> only_ids = {});
  // compute() and apply_mask(depth_m, mask) in one submission: `depth_m` (row-major metres
  // of width() x height(), else vkloco::Error) comes back zeroed on the mask.
  Mask apply(std::span<const std::uint32_t> object_ids, int margin_px,
             std::span<const std::uint32_t> only_ids, std::span<float> depth_m);

 private:
  struct Resources;
  explicit GpuObjectMask(std::unique_ptr<Resources> resources);
  Mask run(std::span<const std::uint32_t> object_ids, int margin_px,
           std::span<const std::uint32_t> only_ids, std::span<float> depth_m, bool zero_depth);
  std::unique_ptr<Resources> resources_;
};

}  // namespace vkloco::mask
