#include "vkloco/camera/ray_table.hpp"

#include "vkloco/camera/camera_model.hpp"

namespace vkloco::camera {

// The table is computed in double and stored in float. Measured on the SDK's test unit
// (tests/camera/ray_table_test.cpp): the double iteration reproduces the SDK's golden
// point-cloud mean 562.20976003011071 to 1.3e-6 (one rounded millimetre in 786432
// values), the SDK-faithful float iteration to 6.4e-6; both give the same 205688 valid
// pixels, so the more accurate path is used.
RayTable::RayTable(const Intrinsics& intrinsics)
    : width_(intrinsics.width), height_(intrinsics.height) {
  const CameraModel<double> model(intrinsics);
  const std::size_t pixel_count =
      static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  rays_.assign(pixel_count, Eigen::Vector2f::Zero());
  valid_.assign(pixel_count, 0);
  for (int v = 0; v < height_; ++v) {
    for (int u = 0; u < width_; ++u) {
      const auto xy = model.unproject(Eigen::Vector2d(u, v));
      if (!xy) continue;
      rays_[index(u, v)] = xy->cast<float>();
      valid_[index(u, v)] = 1;
      ++valid_pixel_count_;
    }
  }
}

std::optional<Eigen::Vector2f> RayTable::ray(int u, int v) const {
  if (!is_valid(u, v)) return std::nullopt;
  return rays_[index(u, v)];
}

}  // namespace vkloco::camera
