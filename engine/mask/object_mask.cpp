#include "vkloco/mask/object_mask.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>

#include "vkloco/error.hpp"

namespace vkloco::mask {
namespace {

std::size_t pixel_count(int width, int height) {
  return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
}

std::string size_text(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

}  // namespace

// A disc rather than a square: the margin stands for an image-space error of the pose or
// of the render's edges, which has no preferred direction; a square of the same margin
// masks 4/pi = 27 % more pixels and reaches sqrt(2) times farther on the diagonals,
// depth the SLAM would lose for nothing.
Mask object_mask(std::span<const std::uint32_t> object_ids, int width, int height, int margin_px,
                 std::span<const std::uint32_t> only_ids) {
  if (width <= 0 || height <= 0) {
    throw Error("object mask: the image size must be positive, got " + size_text(width, height));
  }
  if (object_ids.size() != pixel_count(width, height)) {
    throw Error("object mask: the id image must have " + size_text(width, height) + " = " +
                std::to_string(pixel_count(width, height)) + " pixels, got " +
                std::to_string(object_ids.size()));
  }
  if (margin_px < 0) {
    throw Error("object mask: margin_px must be >= 0, got " + std::to_string(margin_px));
  }
  const auto is_masked_id = [&](std::uint32_t id) {
    if (id == 0) return false;
    return only_ids.empty() || std::find(only_ids.begin(), only_ids.end(), id) != only_ids.end();
  };

  // Per row, the running count of object pixels: whether a row has one in a column range
  // is then one subtraction, and the dilation costs (2 margin + 1) lookups per pixel.
  const std::size_t row_stride = static_cast<std::size_t>(width) + 1;
  std::vector<int> prefix(row_stride * static_cast<std::size_t>(height), 0);
  for (int v = 0; v < height; ++v) {
    int* row = prefix.data() + static_cast<std::size_t>(v) * row_stride;
    for (int u = 0; u < width; ++u) {
      const bool object = is_masked_id(object_ids[static_cast<std::size_t>(v) * width + u]);
      row[u + 1] = row[u] + (object ? 1 : 0);
    }
  }
  // Half-width of the disc at each row offset: the integer pixels with dx^2 + dy^2 <= r^2.
  std::vector<int> half_width(static_cast<std::size_t>(margin_px) + 1);
  for (int dy = 0; dy <= margin_px; ++dy) {
    int dx = static_cast<int>(std::sqrt(static_cast<double>(margin_px * margin_px - dy * dy)));
    while ((dx + 1) * (dx + 1) + dy * dy <= margin_px * margin_px) ++dx;
    while (dx * dx + dy * dy > margin_px * margin_px) --dx;
    half_width[static_cast<std::size_t>(dy)] = dx;
  }

  Mask mask{width, height, std::vector<std::uint8_t>(pixel_count(width, height), 0)};
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      for (int dy = -margin_px; dy <= margin_px; ++dy) {
        const int row_v = v + dy;
        if (row_v < 0 || row_v >= height) continue;
        const int dx = half_width[static_cast<std::size_t>(std::abs(dy))];
        const int first = std::max(u - dx, 0);
        const int last = std::min(u + dx, width - 1);
        const int* row = prefix.data() + static_cast<std::size_t>(row_v) * row_stride;
        if (row[last + 1] - row[first] > 0) {
          mask.pixels[static_cast<std::size_t>(v) * width + u] = 1;
          break;
        }
      }
    }
  }
  return mask;
}

void apply_mask(std::span<float> depth_m, const Mask& mask) {
  if (depth_m.size() != mask.pixels.size()) {
    throw Error("apply mask: the depth has " + std::to_string(depth_m.size()) +
                " pixels, the mask " + size_text(mask.width, mask.height) + " = " +
                std::to_string(mask.pixels.size()));
  }
  for (std::size_t i = 0; i < depth_m.size(); ++i) {
    if (mask.pixels[i] != 0) depth_m[i] = 0.0f;
  }
}

void apply_mask(io::DepthImage& depth, const Mask& mask) {
  if (depth.width != mask.width || depth.height != mask.height ||
      depth.pixels.size() != mask.pixels.size()) {
    throw Error("apply mask: the depth image is " + size_text(depth.width, depth.height) +
                ", the mask " + size_text(mask.width, mask.height) + "; they must match");
  }
  for (std::size_t i = 0; i < depth.pixels.size(); ++i) {
    if (mask.pixels[i] != 0) depth.pixels[i] = 0;
  }
}

}  // namespace vkloco::mask
