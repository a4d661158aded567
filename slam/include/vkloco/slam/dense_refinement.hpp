#pragma once
// A final optimization of a map's keyframes with their dense depth (the enriched map's
// `map build`): point-to-plane ICP between keyframes whose views overlap, from the SLAM's
// poses, and a pose graph of those constraints (Open3D's multiway registration: its
// Levenberg-Marquardt with line processes that prune wrong constraints). The sparse
// features pin each keyframe to a few hundred points; the depth of a whole image pins the
// floor, the walls and the machines, which the enriched map is measured on.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "vkloco/slam/map.hpp"

namespace vkloco::slam {

// Which keyframe pairs refine_with_depth constrains, and its ICP's settings.
struct DenseRefinementOptions {
  double voxel_m = 0.04;               // each keyframe's depth points, downsampled
  double max_correspondence_m = 0.05;  // ICP's
  int neighbours = 3;                  // constraints to the next keyframes in time ...
  int overlaps = 2;                    // ... and to this many of the nearest later ones
  double overlap_distance_m = 1.0;     //     within this distance
  double overlap_angle_rad = 0.6;      //     looking this much the same way
  double min_fitness = 0.3;            // an ICP matching a smaller share of points is dropped
  int iterations = 20;                 // per ICP
};

// What refine_with_depth did: its constraints and its largest pose change.
struct DenseRefinementStats {
  std::size_t constraints = 0;  // ICP pairs kept in the pose graph
  double max_correction_m = 0.0;
  double max_correction_rad = 0.0;
};

// Refines the poses of `map`'s keyframes (points_c[i]: keyframe i's depth points in its own
// camera), and moves each map point with the keyframe that created it. Throws vkloco::Error
// when the counts differ.
DenseRefinementStats refine_keyframes(Map& map, const std::vector<std::vector<Eigen::Vector3f>>& points_c,
                                      const DenseRefinementOptions& options = {});

}  // namespace vkloco::slam
