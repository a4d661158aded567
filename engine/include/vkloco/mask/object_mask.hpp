#pragma once
// The mask S of DESIGN.md's tracker step 7: every pixel that shows a tracked object in an
// id render (render::DepthRenderer, render::ray_cast), dilated by a margin, and the
// captured depth zeroed on it so that the SLAM never sees the object.

#include <cstdint>
#include <span>
#include <vector>

#include "vkloco/io/image.hpp"

namespace vkloco::mask {

// Row-major, 1 where a pixel is masked, 0 elsewhere.
struct Mask {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;
};

// The pixels of `object_ids` (row-major, 0 = nothing) that show an object, or only the
// objects listed in `only_ids` when it is not empty, dilated by a disc of radius
// `margin_px`: a pixel is masked when an object pixel lies within Euclidean distance
// margin_px of it. Throws vkloco::Error for a size that does not match the ids or a
// negative margin.
Mask object_mask(std::span<const std::uint32_t> object_ids, int width, int height, int margin_px,
                 std::span<const std::uint32_t> only_ids = {});

// Zeroes ("no measurement") the depth on the mask; vkloco::Error when the sizes differ.
void apply_mask(io::DepthImage& depth, const Mask& mask);
// The same for row-major depth in metres of the mask's size.
void apply_mask(std::span<float> depth_m, const Mask& mask);

}  // namespace vkloco::mask
