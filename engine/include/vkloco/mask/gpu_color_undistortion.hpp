#pragma once
// mask::ColorUndistortion::apply on the GPU (shaders/mask/undistort_color.comp): the
// reference's precomputed source pixels, uploaded once, and its bilinear arithmetic, so
// that both give the same bytes.

#include <memory>

#include "vkloco/camera/intrinsics.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/io/image.hpp"
#include "vkloco/mask/undistort_color.hpp"

namespace vkloco::mask {

// ColorUndistortion on the GPU: the same pinhole image from the same colour image.
class GpuColorUndistortion {
 public:
  // Uploads `reference`'s source pixels and sets up buffers for RGBA images of its colour
  // camera.
  static GpuColorUndistortion create(const gpu::Context& context, const ColorUndistortion& reference);
  ~GpuColorUndistortion();
  // Movable, not copyable: it owns GPU buffers and recorded commands.
  GpuColorUndistortion(GpuColorUndistortion&&) noexcept;
  GpuColorUndistortion& operator=(GpuColorUndistortion&&) noexcept;  // the same by assignment

  // The undistorted pinhole camera of the output.
  const camera::Intrinsics& pinhole() const;

  // reference.apply(rgb), computed on the GPU; the same image and the same errors.
  io::ColorImage apply(const io::ColorImage& rgb);

 private:
  struct Resources;
  explicit GpuColorUndistortion(std::unique_ptr<Resources> resources);
  std::unique_ptr<Resources> resources_;
};

}  // namespace vkloco::mask
