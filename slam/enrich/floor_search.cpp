#include "enrich/floor_search.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>

#include <open3d/geometry/KDTreeFlann.h>
#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/Feature.h>

namespace vkloco::slam {
namespace {

open3d::geometry::PointCloud cloud_of(const std::vector<Eigen::Vector3d>& points,
                                      const std::vector<Eigen::Vector3d>& normals) {
  open3d::geometry::PointCloud cloud;
  cloud.points_ = points;
  cloud.normals_ = normals;
  return cloud;
}

double wrapped_rad(double angle_rad) { return std::remainder(angle_rad, 2.0 * std::numbers::pi); }

Eigen::Matrix3d yaw_rotation(double yaw_rad) {
  return Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

struct FeatureMatches {
  SurfaceSamples model;  // both subsampled to the feature voxel
  SurfaceSamples map;
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  // (model, map) indices
};

// For each of the model's samples, its nearest map points in FPFH feature space that lie
// at its height (the floor fixes it).
FeatureMatches match_features(const SurfaceSamples& model_samples, const SearchCloud& map,
                              const FeatureSearch& search) {
  namespace registration = open3d::pipelines::registration;
  FeatureMatches matches;
  matches.model = select_per_voxel(model_samples, search.feature_voxel_m);
  const open3d::geometry::PointCloud model_cloud = cloud_of(matches.model.points, matches.model.normals);
  const std::shared_ptr<open3d::geometry::PointCloud> map_cloud =
      cloud_of(map.points(), map.normals()).VoxelDownSample(search.feature_voxel_m);
  for (Eigen::Vector3d& n : map_cloud->normals_) n.normalize();
  matches.map.points = map_cloud->points_;
  matches.map.normals = map_cloud->normals_;
  if (matches.model.size() == 0 || matches.map.size() == 0) return matches;
  // About 100 neighbours on a plane at the feature voxel: enough for a stable histogram.
  const open3d::geometry::KDTreeSearchParamHybrid param(search.feature_radius_m, 100);
  const std::shared_ptr<registration::Feature> model_features = registration::ComputeFPFHFeature(model_cloud, param);
  const std::shared_ptr<registration::Feature> map_features = registration::ComputeFPFHFeature(*map_cloud, param);
  const open3d::geometry::KDTreeFlann feature_tree(*map_features);
  std::vector<int> indices;
  std::vector<double> distances2;
  for (std::size_t i = 0; i < matches.model.size(); ++i) {
    const Eigen::VectorXd query = model_features->data_.col(static_cast<Eigen::Index>(i));
    feature_tree.SearchKNN(query, search.matches_per_sample, indices, distances2);
    for (const int j : indices) {
      if (std::abs(matches.map.points[std::size_t(j)].z() - matches.model.points[i].z()) <= search.height_tolerance_m) {
        matches.pairs.emplace_back(i, std::size_t(j));
      }
    }
  }
  return matches;
}

}  // namespace

double covered_share(const SurfaceSamples& samples, const Eigen::Isometry3d& map_T_model, const SearchCloud& map,
                     double distance_m, double min_abs_cos) {
  if (samples.size() == 0) return 0.0;
  std::size_t covered = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const int j = map.nearest(map_T_model * samples.points[i], distance_m);
    if (j < 0) continue;
    const Eigen::Vector3d normal = map_T_model.linear() * samples.normals[i];
    if (std::abs(map.normals()[std::size_t(j)].dot(normal)) >= min_abs_cos) ++covered;
  }
  return double(covered) / double(samples.size());
}

std::vector<ScoredPlacement> placements_around(const FloorPlacement& guess, double radius_m, double yaw_rad,
                                               double step_m, double step_rad, const PlacementScore& score) {
  const int xy_steps = static_cast<int>(std::floor(radius_m / step_m));
  const int yaw_steps = static_cast<int>(std::floor(yaw_rad / step_rad));
  std::vector<ScoredPlacement> placements;
  for (int ix = -xy_steps; ix <= xy_steps; ++ix) {
    for (int iy = -xy_steps; iy <= xy_steps; ++iy) {
      if (std::hypot(ix * step_m, iy * step_m) > radius_m) continue;
      for (int k = -yaw_steps; k <= yaw_steps; ++k) {
        const FloorPlacement p{guess.x_m + ix * step_m, guess.y_m + iy * step_m, guess.yaw_rad + k * step_rad};
        placements.push_back({p, score(p)});
      }
    }
  }
  return placements;
}

std::vector<ScoredPlacement> placements_from_features(const SurfaceSamples& model_samples,
                                                      const SearchCloud& map, const FeatureSearch& search,
                                                      const PlacementScore& score) {
  const FeatureMatches matches = match_features(model_samples, map, search);
  // One match fixes x, y and yaw where the normals lean away from the vertical: the yaw
  // turns the model's normal onto the map's, horizontally, and x, y then bring the points
  // together. Every correct match votes for the machine's placement, wrong ones scatter;
  // a placement from two matches (RANSAC) needs both right, and 20000 draws missed the
  // unwinder mapped from one side in one seed of three, where the votes never did.
  const double min_horizontal = std::cos(search.max_normal_tilt_rad);
  const int yaw_bins = static_cast<int>(std::lround(2.0 * std::numbers::pi / search.vote_bin_rad));
  const auto yaw_bin = [&](int k) { return (k % yaw_bins + yaw_bins) % yaw_bins; };
  std::map<std::array<int, 3>, int> votes;
  for (const auto& [m, q] : matches.pairs) {
    const Eigen::Vector3d& nm = matches.model.normals[m];
    const Eigen::Vector3d& nq = matches.map.normals[q];
    if (nm.head<2>().norm() < min_horizontal || nq.head<2>().norm() < min_horizontal) continue;
    const double yaw_rad = std::atan2(nq.y(), nq.x()) - std::atan2(nm.y(), nm.x());
    const Eigen::Vector3d t = matches.map.points[q] - yaw_rotation(yaw_rad) * matches.model.points[m];
    ++votes[{static_cast<int>(std::floor(t.x() / search.vote_bin_m)),
             static_cast<int>(std::floor(t.y() / search.vote_bin_m)),
             yaw_bin(static_cast<int>(std::floor(yaw_rad / search.vote_bin_rad)))}];
  }
  // A bin's votes with its neighbours', so that a placement on a bin's edge loses none.
  std::vector<std::pair<int, std::array<int, 3>>> peaks;
  for (const auto& [bin, count] : votes) {
    int sum = 0;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dyaw = -1; dyaw <= 1; ++dyaw) {
          const auto it = votes.find({bin[0] + dx, bin[1] + dy, yaw_bin(bin[2] + dyaw)});
          if (it != votes.end()) sum += it->second;
        }
      }
    }
    peaks.emplace_back(sum, bin);
  }
  std::stable_sort(peaks.begin(), peaks.end(), [](const auto& l, const auto& r) { return l.first > r.first; });
  if (peaks.size() > search.scored_peaks) peaks.resize(search.scored_peaks);
  std::vector<ScoredPlacement> placements;
  for (const auto& [sum, bin] : peaks) {
    const FloorPlacement p{(bin[0] + 0.5) * search.vote_bin_m, (bin[1] + 0.5) * search.vote_bin_m,
                           wrapped_rad((bin[2] + 0.5) * search.vote_bin_rad)};
    placements.push_back({p, score(p)});
  }
  return placements;
}

bool distinct(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double distance_m, double angle_rad) {
  const Eigen::Isometry3d d = a.inverse() * b;
  return (a.translation() - b.translation()).norm() > distance_m || Eigen::AngleAxisd(d.linear()).angle() > angle_rad;
}

std::vector<ScoredPlacement> distinct_best(std::vector<ScoredPlacement> placements, std::size_t count,
                                           double distance_m, double angle_rad) {
  // Stable, so that equal scores keep the search's order and the result never depends on
  // the sort's implementation.
  std::stable_sort(placements.begin(), placements.end(),
                   [](const ScoredPlacement& l, const ScoredPlacement& r) { return l.score > r.score; });
  std::vector<ScoredPlacement> kept;
  for (const ScoredPlacement& candidate : placements) {
    if (kept.size() == count) break;
    const Eigen::Isometry3d pose = to_pose(candidate.placement);
    const bool is_new = std::all_of(kept.begin(), kept.end(), [&](const ScoredPlacement& k) {
      return distinct(pose, to_pose(k.placement), distance_m, angle_rad);
    });
    if (is_new) kept.push_back(candidate);
  }
  return kept;
}

}  // namespace vkloco::slam
