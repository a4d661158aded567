#pragma once
// Procedural, high-contrast textures for the laboratory scene: ORB needs corners and
// blobs at many scales, and place recognition needs every poster to differ. Each is
// deterministic by its seed (its own generator, never std::uniform_*_distribution, whose
// output differs between standard libraries), so the same command writes the same bytes.

#include <cstdint>
#include <memory>
#include <random>

#include "vkloco/mesh/mesh.hpp"

namespace vkloco::assets {

// Uniform numbers from a std::mt19937, whose sequence the C++ standard fixes.
class SeededRandom {
 public:
  explicit SeededRandom(std::uint32_t seed) : engine_(seed) {}
  // In [low, high).
  float uniform(float low, float high) {
    return low + (high - low) * static_cast<float>(engine_() >> 8) / 16777216.0f;
  }
  int integer(int low, int high_inclusive) {
    return low + static_cast<int>(engine_() % static_cast<std::uint32_t>(high_inclusive - low + 1));
  }

 private:
  std::mt19937 engine_;
};

// Overlapping filled discs and rotated rectangles of random grey levels and colours on a
// plain background; wraps around at the borders, so it tiles without seams.
std::shared_ptr<const mesh::Texture> blob_texture(int size_px, int shapes, std::uint32_t seed);

// A checkerboard whose cells carry random intensities, with a few random bars across:
// corners on a regular and an irregular grid.
std::shared_ptr<const mesh::Texture> random_checker_texture(int size_px, int cells, std::uint32_t seed);

}  // namespace vkloco::assets
