#pragma once
// mask::rectify_depth_to_color on the GPU (shaders/mask/rectify_*.comp), set up once per
// calibration: the same splat, z-buffer and hole fill, with the same double arithmetic, so
// that the rectified depth is the CPU reference's bit for bit (tests/mask, on lavapipe).
// That needs IEEE double arithmetic on the device (correctly rounded +, *, /), as lavapipe,
// NVIDIA and AMD have; Vulkan itself promises doubles only single precision, so on a
// driver that gives less a rare point near a pixel border may land on its neighbour.

#include <memory>
#include <span>

#include <Eigen/Geometry>

#include "vkloco/camera/intrinsics.hpp"
#include "vkloco/camera/ray_table.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/mask/rectify_depth.hpp"

namespace vkloco::mask {

// rectify_depth_to_color on the GPU (shaders/mask/rectify_*.comp): the same depth in the
// undistorted colour pinhole, bit for bit.
class GpuDepthRectifier {
 public:
  // Kernels, buffers and recorded commands for depth of `depth_rays`' camera rectified into
  // undistorted_pinhole(color, width, height). Throws vkloco::Error for the argument errors
  // of rectify_depth_to_color() and for a device without 64-bit floats in shaders
  // (gpu::DeviceInfo::shader_float64), which the reference's double math needs.
  static GpuDepthRectifier create(const gpu::Context& context, const camera::RayTable& depth_rays,
                                  const camera::Intrinsics& color, const Eigen::Isometry3d& color_T_depth,
                                  int width, int height, const RectifyOptions& options = {});
  ~GpuDepthRectifier();
  // Movable, not copyable: it owns GPU buffers and recorded commands.
  GpuDepthRectifier(GpuDepthRectifier&&) noexcept;
  GpuDepthRectifier& operator=(GpuDepthRectifier&&) noexcept;  // the same by assignment

  // The pinhole camera the depth is rectified into.
  const camera::Intrinsics& pinhole() const;

  // rectify_depth_to_color(depth_m, ...) with the set-up's arguments; vkloco::Error when
  // depth_m does not have the depth camera's size.
  RectifiedDepth rectify(std::span<const float> depth_m);
  // How many hole-filling passes the reference's loop runs on the last rectify()'s depth,
  // the last of which filled nothing (the GPU runs them in batches, and a few more).
  int last_fill_passes() const;

 private:
  struct Resources;
  explicit GpuDepthRectifier(std::unique_ptr<Resources> resources);
  std::unique_ptr<Resources> resources_;
};

}  // namespace vkloco::mask
