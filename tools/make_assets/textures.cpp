#include "textures.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace vkloco::assets {

namespace {

using Colour = std::array<std::uint8_t, 3>;

class Canvas {
 public:
  Canvas(int size, const Colour& background) : texture_(std::make_shared<mesh::Texture>()) {
    texture_->width = texture_->height = size;
    texture_->rgba.resize(static_cast<std::size_t>(size) * size * 4);
    for (std::size_t t = 0; t < texture_->rgba.size(); t += 4) {
      std::copy(background.begin(), background.end(), texture_->rgba.begin() + static_cast<std::ptrdiff_t>(t));
      texture_->rgba[t + 3] = 255;
    }
  }

  int size() const { return texture_->width; }

  // Pixel coordinates wrap around, which makes the texture tile seamlessly.
  void set(int x, int y, const Colour& colour) {
    const int s = size();
    const std::size_t at = (static_cast<std::size_t>((y % s + s) % s) * s + static_cast<std::size_t>((x % s + s) % s)) * 4;
    std::copy(colour.begin(), colour.end(), texture_->rgba.begin() + static_cast<std::ptrdiff_t>(at));
  }

  void fill_disc(float cx, float cy, float radius, const Colour& colour) {
    for (int y = static_cast<int>(cy - radius); y <= static_cast<int>(cy + radius); ++y) {
      for (int x = static_cast<int>(cx - radius); x <= static_cast<int>(cx + radius); ++x) {
        const float dx = static_cast<float>(x) - cx, dy = static_cast<float>(y) - cy;
        if (dx * dx + dy * dy <= radius * radius) set(x, y, colour);
      }
    }
  }

  void fill_rectangle(float cx, float cy, float half_w, float half_h, float angle, const Colour& colour) {
    const float c = std::cos(angle), s = std::sin(angle);
    const float reach = std::hypot(half_w, half_h);
    for (int y = static_cast<int>(cy - reach); y <= static_cast<int>(cy + reach); ++y) {
      for (int x = static_cast<int>(cx - reach); x <= static_cast<int>(cx + reach); ++x) {
        const float dx = static_cast<float>(x) - cx, dy = static_cast<float>(y) - cy;
        const float u = c * dx + s * dy;
        const float v = -s * dx + c * dy;
        if (std::abs(u) <= half_w && std::abs(v) <= half_h) set(x, y, colour);
      }
    }
  }

  std::shared_ptr<const mesh::Texture> finish() { return std::move(texture_); }

 private:
  std::shared_ptr<mesh::Texture> texture_;
};

// Mostly greys, from black to white, and now and then a saturated colour: ORB sees grey
// levels, the colour camera and a human viewer see the colours.
Colour random_colour(SeededRandom& random) {
  if (random.integer(0, 3) == 0) {
    return {static_cast<std::uint8_t>(random.integer(0, 255)), static_cast<std::uint8_t>(random.integer(0, 255)),
            static_cast<std::uint8_t>(random.integer(0, 255))};
  }
  const auto grey = static_cast<std::uint8_t>(random.integer(0, 4) * 63);
  return {grey, grey, grey};
}

}  // namespace

std::shared_ptr<const mesh::Texture> blob_texture(int size_px, int shapes, std::uint32_t seed) {
  SeededRandom random(seed);
  Canvas canvas(size_px, {200, 200, 200});
  const float size = static_cast<float>(size_px);
  for (int i = 0; i < shapes; ++i) {
    // Sizes from large to small, so that later, smaller shapes stay visible on top.
    const float scale = size * 0.12f * std::pow(0.985f, static_cast<float>(i)) + 3.0f;
    const float cx = random.uniform(0.0f, size), cy = random.uniform(0.0f, size);
    const Colour colour = random_colour(random);
    if (random.integer(0, 1) == 0) {
      canvas.fill_disc(cx, cy, random.uniform(0.3f, 1.0f) * scale, colour);
    } else {
      canvas.fill_rectangle(cx, cy, random.uniform(0.3f, 1.0f) * scale, random.uniform(0.2f, 0.8f) * scale,
                            random.uniform(0.0f, 3.14159f), colour);
    }
  }
  return canvas.finish();
}

std::shared_ptr<const mesh::Texture> random_checker_texture(int size_px, int cells, std::uint32_t seed) {
  SeededRandom random(seed);
  Canvas canvas(size_px, {255, 255, 255});
  const int cell = size_px / cells;
  for (int cy = 0; cy < cells; ++cy) {
    for (int cx = 0; cx < cells; ++cx) {
      const bool dark = (cx + cy) % 2 == 0;
      const auto level = static_cast<std::uint8_t>(dark ? random.integer(0, 90) : random.integer(165, 255));
      const Colour colour = random.integer(0, 7) == 0 ? random_colour(random) : Colour{level, level, level};
      for (int y = cy * cell; y < (cy + 1) * cell; ++y) {
        for (int x = cx * cell; x < (cx + 1) * cell; ++x) canvas.set(x, y, colour);
      }
    }
  }
  const float size = static_cast<float>(size_px);
  for (int bar = 0; bar < cells / 2; ++bar) {
    canvas.fill_rectangle(random.uniform(0.0f, size), random.uniform(0.0f, size), random.uniform(0.1f, 0.3f) * size,
                          random.uniform(0.01f, 0.03f) * size, random.uniform(0.0f, 3.14159f), random_colour(random));
  }
  return canvas.finish();
}

}  // namespace vkloco::assets
