#include "sweep_points.hpp"

#include "vkloco/error.hpp"

namespace vkloco::prof {

std::vector<SweepPoint> sweep_points(const std::string& parameter) {
  std::vector<SweepPoint> points;
  if (parameter == "levels") {
    const std::vector<std::vector<int>> iterations{{4}, {5, 4}, {10, 5, 4}, {10, 10, 5, 4}};
    for (const std::vector<int>& per_level : iterations) {
      SweepPoint p{.value = double(per_level.size())};
      p.options.iterations_coarse_to_fine = per_level;
      points.push_back(p);
    }
  } else if (parameter == "iterations") {
    for (int n : {1, 2, 5, 10, 20}) {
      SweepPoint p{.value = double(n)};
      p.options.iterations_coarse_to_fine = {n, n, n};
      p.options.stop_translation_m = 0.0;
      p.options.stop_rotation_rad = 0.0;
      points.push_back(p);
    }
  } else if (parameter == "objects") {
    for (int copies = 1; copies <= 4; ++copies) points.push_back({.value = double(copies), .object_copies = copies});
  } else if (parameter == "resolution") {
    for (int width : {256, 384, 512, 640}) points.push_back({.value = double(width), .width_px = width});
  } else if (parameter == "triangles") {
    for (double nearest_m : {0.0, 2.0, 1.0, 0.5, 0.25}) points.push_back({.subdivide_nearest_m = nearest_m});
  } else if (parameter == "workgroup") {
    for (std::uint32_t groups : {1u, 2u, 4u, 8u, 16u, 32u}) {
      points.push_back({.value = double(groups), .grid_workgroups = groups});
    }
  } else {
    throw Error("--sweep must be levels, iterations, objects, resolution, triangles or workgroup, got '" + parameter +
                "'");
  }
  return points;
}

}  // namespace vkloco::prof
