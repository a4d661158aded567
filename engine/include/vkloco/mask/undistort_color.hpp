#pragma once
// The colour image resampled into an undistorted pinhole (mask::undistorted_pinhole), the
// RGB half of the SLAM's RGB-D input, pixel for pixel with mask::rectify_depth_to_color.

#include <span>
#include <vector>

#include <Eigen/Core>

#include "vkloco/camera/intrinsics.hpp"
#include "vkloco/io/image.hpp"

namespace vkloco::mask {

// Where each pinhole pixel samples the colour image, computed once per calibration: the
// pixel's ray projected by the colour camera's model (camera::CameraModel, distortion
// included).
class ColorUndistortion {
 public:
  // vkloco::Error for invalid intrinsics or a `pinhole` of another model.
  ColorUndistortion(const camera::Intrinsics& color, const camera::Intrinsics& pinhole);

  // The image in the pinhole, bilinear. A pixel whose ray projects outside the colour
  // image (farther than half a pixel beyond its border pixels' centres) or beyond the
  // model's metric radius is black (alpha 0 for RGBA). Throws vkloco::Error when `rgb`
  // does not have the colour camera's size or has other than 3 or 4 channels.
  io::ColorImage apply(const io::ColorImage& rgb) const;

  // The distorted colour camera it reads.
  const camera::Intrinsics& color() const { return color_; }
  // The undistorted pinhole camera it writes.
  const camera::Intrinsics& pinhole() const { return pinhole_; }
  // Row-major, the colour pixel each pinhole pixel samples (clamped to the border pixels'
  // centres), NaN where it has none: what GpuColorUndistortion uploads.
  std::span<const Eigen::Vector2f> source_pixels() const { return source_px_; }

 private:
  camera::Intrinsics color_;
  camera::Intrinsics pinhole_;
  // Row-major source pixel of each pinhole pixel, clamped to the border pixels' centres;
  // NaN where the pixel has no source.
  std::vector<Eigen::Vector2f> source_px_;
};

// Throws ColorUndistortion::apply's vkloco::Error unless `rgb` is a 3- or 4-channel image
// of `color`'s size with as many bytes.
void check_color_image(const io::ColorImage& rgb, const camera::Intrinsics& color);

// ColorUndistortion(color, pinhole).apply(rgb): one image, for tests and tools.
io::ColorImage undistort_color(const io::ColorImage& rgb, const camera::Intrinsics& color,
                               const camera::Intrinsics& pinhole);

}  // namespace vkloco::mask
