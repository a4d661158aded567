#pragma once
// The global step of machine registration (machine_registration.hpp): candidate
// placements of a model standing on the map's floor (x, y, yaw), each scored by the share
// of the model's samples near a map point, from a grid around a guess or, without one,
// from a coarse grid over the whole map.

#include <cstddef>
#include <functional>
#include <vector>

#include "enrich/search_cloud.hpp"
#include "enrich/surface_samples.hpp"
#include "vkloco/slam/machine_registration.hpp"

namespace vkloco::slam {

// The share of `samples` (model frame) that, placed by map_T_model, have their nearest map
// point within distance_m with a normal whose |cos| to theirs is at least min_abs_cos.
double covered_share(const SurfaceSamples& samples, const Eigen::Isometry3d& map_T_model, const SearchCloud& map,
                     double distance_m, double min_abs_cos);

struct ScoredPlacement {
  FloorPlacement placement;
  double score = 0.0;
};

using PlacementScore = std::function<double(const FloorPlacement&)>;

// Every placement within radius_m and yaw_rad of `guess` on a grid of step_m and
// step_rad, scored.
std::vector<ScoredPlacement> placements_around(const FloorPlacement& guess, double radius_m, double yaw_rad,
                                               double step_m, double step_rad, const PlacementScore& score);

// Every placement of the model over the whole map, on a grid of step_m (the cell of an
// occupancy grid of the map's points) and step_rad, ranked by the share of the model's
// samples that fall into an occupied cell or one of its 26 neighbours; the `candidates`
// best of them that lie more than separation_m or separation_rad from a better one are
// scored by `score`. The grid's cells and their neighbours accept samples up to about two
// steps from a map point, so the ranking is coarse, but it sees every placement: FPFH
// matches, which this replaced, missed the unwinder in a map of a whole lab, where
// walls, pillars and shelves gave the model's features more look-alikes than true
// matches.
struct FloorGridSearch {
  double step_m = 0.1;
  double step_rad = 0.087;  // 5 deg
  std::size_t candidates = 50;
  double separation_m = 0.25;
  double separation_rad = 0.175;  // 10 deg
};
std::vector<ScoredPlacement> placements_everywhere(const SurfaceSamples& model_samples,
                                                   const std::vector<Eigen::Vector3d>& map_points,
                                                   const FloorGridSearch& search, const PlacementScore& score);

// The best-scoring placements, at most `count`, none within distance_m and angle_rad of a
// better one, best first.
std::vector<ScoredPlacement> distinct_best(std::vector<ScoredPlacement> placements, std::size_t count,
                                           double distance_m, double angle_rad);

// Whether two poses differ by more than distance_m or angle_rad.
bool distinct(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double distance_m, double angle_rad);

}  // namespace vkloco::slam
