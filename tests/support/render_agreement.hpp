#pragma once
// How far a GPU depth render is from the CPU ray-caster's: the renderer's acceptance
// criterion (depth within 0.5 mm on >= 99 % of the pixels both call valid; silhouettes
// that differ only on edge pixels).

#include <cmath>
#include <ostream>

#include "vkloco/camera/calibration.hpp"
#include "vkloco/render/depth_renderer.hpp"

namespace vkloco::test {

inline camera::Intrinsics wfov_depth_camera() {
  return camera::read_calibration(VKLOCO_ASSETS_DIR "/calibrations/azure_kinect_wfov_2x2binned.json").depth;
}

// A pixel at which the reference's object id changes within its 3 x 3 neighbourhood.
inline bool is_edge(const render::DepthFrame& f, int u, int v) {
  const std::uint32_t id = f.object_id[std::size_t(v) * std::size_t(f.width) + std::size_t(u)];
  for (int dv = -1; dv <= 1; ++dv) {
    for (int du = -1; du <= 1; ++du) {
      const int x = u + du, y = v + dv;
      if (x < 0 || y < 0 || x >= f.width || y >= f.height) continue;
      if (f.object_id[std::size_t(y) * std::size_t(f.width) + std::size_t(x)] != id) return true;
    }
  }
  return false;
}

struct Agreement {
  std::size_t both_valid = 0;
  std::size_t within_half_mm = 0;
  std::size_t silhouette_mismatch_off_edge = 0;
  std::size_t object_pixels = 0;

  bool within_tolerance() const {
    return double(within_half_mm) >= 0.99 * double(both_valid) && silhouette_mismatch_off_edge == 0;
  }
};

inline std::ostream& operator<<(std::ostream& out, const Agreement& a) {
  return out << a.within_half_mm << " of " << a.both_valid << " pixels within 0.5 mm, "
             << a.silhouette_mismatch_off_edge << " silhouette pixels wrong off the edges, " << a.object_pixels
             << " object pixels";
}

inline Agreement compare(const render::DepthFrame& gpu, const render::DepthFrame& cpu) {
  Agreement a;
  for (int v = 0; v < cpu.height; ++v) {
    for (int u = 0; u < cpu.width; ++u) {
      const std::size_t i = std::size_t(v) * std::size_t(cpu.width) + std::size_t(u);
      if (cpu.object_id[i] != 0) ++a.object_pixels;
      if (gpu.object_id[i] != cpu.object_id[i] && !is_edge(cpu, u, v)) ++a.silhouette_mismatch_off_edge;
      if (gpu.depth_m[i] > 0 && cpu.depth_m[i] > 0) {
        ++a.both_valid;
        if (std::abs(gpu.depth_m[i] - cpu.depth_m[i]) <= 0.0005f) ++a.within_half_mm;
      }
    }
  }
  return a;
}

}  // namespace vkloco::test
