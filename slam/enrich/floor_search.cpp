#include "enrich/floor_search.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <memory>
#include <random>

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

}  // namespace

double covered_share(const SurfaceSamples& samples, const Eigen::Isometry3d& map_T_model, const SearchCloud& map,
                     double distance_m, double min_abs_cos) {
  if (samples.size() == 0) return 0.0;
  std::size_t covered = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const int j = map.nearest(map_T_model * samples.points[i], distance_m);
    if (j >= 0 && std::abs(map.normals()[std::size_t(j)].dot(map_T_model.linear() * samples.normals[i])) >= min_abs_cos) {
      ++covered;
    }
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
  namespace registration = open3d::pipelines::registration;
  const SurfaceSamples model_coarse = select_per_voxel(model_samples, search.feature_voxel_m);
  const open3d::geometry::PointCloud model_cloud = cloud_of(model_coarse.points, model_coarse.normals);
  std::shared_ptr<open3d::geometry::PointCloud> map_cloud =
      cloud_of(map.points(), map.normals()).VoxelDownSample(search.feature_voxel_m);
  for (Eigen::Vector3d& n : map_cloud->normals_) n.normalize();
  if (model_cloud.points_.empty() || map_cloud->points_.empty()) return {};
  // About 100 neighbours on a plane at the feature voxel: enough for a stable histogram.
  const open3d::geometry::KDTreeSearchParamHybrid param(search.feature_radius_m, 100);
  const std::shared_ptr<registration::Feature> model_features = registration::ComputeFPFHFeature(model_cloud, param);
  const std::shared_ptr<registration::Feature> map_features = registration::ComputeFPFHFeature(*map_cloud, param);

  // Matches in feature space; the floor fixes the height, so a match must keep it.
  const open3d::geometry::KDTreeFlann feature_tree(*map_features);
  const double height_tolerance_m = 2.0 * search.feature_voxel_m;
  std::vector<std::pair<std::size_t, std::size_t>> matches;
  std::vector<int> indices;
  std::vector<double> distances2;
  for (std::size_t i = 0; i < model_cloud.points_.size(); ++i) {
    const Eigen::VectorXd query = model_features->data_.col(static_cast<Eigen::Index>(i));
    feature_tree.SearchKNN(query, search.matches_per_sample, indices, distances2);
    for (const int j : indices) {
      if (std::abs(map_cloud->points_[std::size_t(j)].z() - model_cloud.points_[i].z()) <= height_tolerance_m) {
        matches.emplace_back(i, std::size_t(j));
      }
    }
  }
  if (matches.size() < 2) return {};

  // Two matches fix x, y and yaw. Draws whose matches disagree in distance or whose normals
  // the yaw does not line up are dropped before the (costly) score.
  std::mt19937 random(search.seed);
  const double distance_tolerance_m = 2.0 * search.feature_voxel_m;
  const double min_normal_cos = std::cos(std::numbers::pi / 4.0);
  std::vector<ScoredPlacement> placements;
  for (int draw = 0; draw < search.draws; ++draw) {
    const auto& [ma, qa] = matches[random() % matches.size()];
    const auto& [mb, qb] = matches[random() % matches.size()];
    const Eigen::Vector2d model_step = (model_cloud.points_[mb] - model_cloud.points_[ma]).head<2>();
    const Eigen::Vector2d map_step = (map_cloud->points_[qb] - map_cloud->points_[qa]).head<2>();
    if (model_step.norm() < search.min_pair_distance_m ||
        std::abs(model_step.norm() - map_step.norm()) > distance_tolerance_m) {
      continue;
    }
    const double yaw_rad = wrapped_rad(std::atan2(map_step.y(), map_step.x()) - std::atan2(model_step.y(), model_step.x()));
    const Eigen::Matrix3d rotation = yaw_rotation(yaw_rad);
    const auto normals_agree = [&](std::size_t m, std::size_t q) {
      return std::abs((rotation * model_cloud.normals_[m]).dot(map_cloud->normals_[q])) >= min_normal_cos;
    };
    if (!normals_agree(ma, qa) || !normals_agree(mb, qb)) continue;
    const Eigen::Vector3d model_mid = 0.5 * (model_cloud.points_[ma] + model_cloud.points_[mb]);
    const Eigen::Vector3d map_mid = 0.5 * (map_cloud->points_[qa] + map_cloud->points_[qb]);
    const Eigen::Vector3d t = map_mid - rotation * model_mid;
    const FloorPlacement p{t.x(), t.y(), yaw_rad};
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
