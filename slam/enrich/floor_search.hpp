#pragma once
// The global step of machine registration (machine_registration.hpp): candidate
// placements of a model standing on the map's floor (x, y, yaw), each scored by the share
// of the model's samples near a map point, from a grid around a guess or from FPFH
// feature matches.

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

// Placements from matches of FPFH features between the model's samples and the map's
// points (both subsampled to feature_voxel_m): each match whose normals are within
// max_normal_tilt_rad of horizontal votes for an x, y and yaw in bins of vote_bin_m and
// vote_bin_rad; the scored_peaks bins with the most votes (counting their neighbours')
// are scored.
struct FeatureSearch {
  double feature_voxel_m = 0.05;
  double feature_radius_m = 0.25;
  int matches_per_sample = 5;
  double height_tolerance_m = 0.1;
  double max_normal_tilt_rad = 0.8;  // 46 deg
  double vote_bin_m = 0.1;
  double vote_bin_rad = 0.087;  // 5 deg
  std::size_t scored_peaks = 100;
};
std::vector<ScoredPlacement> placements_from_features(const SurfaceSamples& model_samples,
                                                      const SearchCloud& map, const FeatureSearch& search,
                                                      const PlacementScore& score);

// The best-scoring placements, at most `count`, none within distance_m and angle_rad of a
// better one, best first.
std::vector<ScoredPlacement> distinct_best(std::vector<ScoredPlacement> placements, std::size_t count,
                                           double distance_m, double angle_rad);

// Whether two poses differ by more than distance_m or angle_rad.
bool distinct(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double distance_m, double angle_rad);

}  // namespace vkloco::slam
