#pragma once
// The values `vkloco-prof run --sweep NAME` runs the pipeline at.

#include <optional>
#include <string>
#include <vector>

#include "vkloco/track/tracker.hpp"

namespace vkloco::prof {

struct SweepPoint {
  double value = 0.0;
  track::TrackerOptions options;
  int object_copies = 1;  // each tracked object this many times
  int width_px = 0;       // the depth camera resized to this width (aspect kept); 0: as it is
  // Grid-stride kernels on at most this many workgroups (gpu::ContextOptions); 0: as the
  // device chooses.
  std::uint32_t grid_workgroups = 0;
  // The models subdivided for the lens from this distance on (<= 0: not subdivided);
  // unset: as the tracker's default (0.5 m).
  std::optional<double> subdivide_nearest_m;
};

// "levels": 1 to 4 pyramid levels (4; 5, 4; 10, 5, 4; 10, 10, 5, 4 iterations);
// "iterations": 1, 2, 5, 10, 20 per level of 3, early stop off so that every step runs;
// "objects": 1 to 4 copies of each tracked object; "resolution": depth widths 256, 384,
// 512, 640; "triangles": the models subdivided from 2, 1, 0.5 and 0.25 m on, or not
// (the value: the first object's triangles, filled in by the caller). vkloco::Error
// listing these for another name.
std::vector<SweepPoint> sweep_points(const std::string& parameter);

}  // namespace vkloco::prof
