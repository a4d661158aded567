#pragma once
// The per-pixel unprojection of one camera, computed once per calibration and pyramid
// level (the k4a SDK's "xy table"): back-projecting depth d at pixel (u, v) is then
// (x d, y d, d) with no iteration per frame.

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "vkloco/camera/intrinsics.hpp"

namespace vkloco::camera {

// Every pixel's unprojected ray at z = 1 for one camera, computed once per calibration
// and level: depth times ray is the pixel's point.
class RayTable {
 public:
  // Unprojects every pixel centre of `intrinsics` (vkloco::Error if they are invalid).
  explicit RayTable(const Intrinsics& intrinsics);

  // The camera's image size in pixels.
  int width() const { return width_; }
  // The image's rows; width() its columns.
  int height() const { return height_; }

  // Whether pixel (u, v) has a ray; pixels that the model cannot unproject (beyond the
  // metric radius, no convergence) stay invalid.
  bool is_valid(int u, int v) const { return valid_[index(u, v)] != 0; }

  // The normalized ray (x, y) at z = 1 of pixel (u, v), or nullopt where it is invalid.
  std::optional<Eigen::Vector2f> ray(int u, int v) const;

  // How many pixels have a ray (about 78.5 % of a WFOV image: the disc in the square).
  std::size_t valid_pixel_count() const { return valid_pixel_count_; }

  // Row-major rays, (0, 0) where invalid, and the matching 0/1 validity flags, for upload.
  std::span<const Eigen::Vector2f> rays() const { return rays_; }
  // Row-major 0/1 flags, 1 where rays() has a ray.
  std::span<const std::uint8_t> validity() const { return valid_; }

 private:
  std::size_t index(int u, int v) const {
    assert(u >= 0 && u < width_ && v >= 0 && v < height_);
    return static_cast<std::size_t>(v) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(u);
  }

  int width_;
  int height_;
  std::vector<Eigen::Vector2f> rays_;
  std::vector<std::uint8_t> valid_;
  std::size_t valid_pixel_count_ = 0;
};

// The rays as the GPU reads them (a vec2 per pixel, row-major): invalid pixels carry
// VKLOCO_INVALID_RAY (shaders/include/camera_params.h), so shaders need no second buffer.
std::vector<Eigen::Vector2f> to_gpu_rays(const RayTable& rays);

}  // namespace vkloco::camera
