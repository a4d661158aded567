#include "vkloco/slam/machine_registration.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numbers>
#include <optional>
#include <span>

#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>

#include "enrich/floor_search.hpp"
#include "enrich/one_openmp_thread.hpp"
#include "enrich/surface_samples.hpp"
#include "enrich/surface_visibility.hpp"
#include "vkloco/error.hpp"
#include "vkloco/number_text.hpp"

namespace vkloco::slam {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// The global step's grid around a guess, and the samples and distance that score its
// placements: a placement within half a step of the truth leaves the samples a few
// centimetres off, well inside the ICP's first correspondence distance.
constexpr double kGridStepM = 0.1;
constexpr double kGridStepRad = 5.0 * kDeg;
constexpr double kScoreVoxelM = 0.1;
constexpr double kScoreDistanceM = 0.1;
// Placements refined by ICP, and how far apart they must be before it: ICP pulls
// placements within its basin (about its first correspondence distance) to one pose.
constexpr std::size_t kRefinedPlacements = 6;
constexpr double kSeedSeparationM = 0.25;
constexpr double kSeedSeparationRad = 10.0 * kDeg;
// The ICP's correspondence distances, as multiples of the inlier distance: from the
// global step's accuracy down to the inlier distance's scale. The coarse stages run from
// every seed, on samples kIcpCoarseFactor voxels apart (a quarter of the work, and a pose
// well within the inlier distance, which is all that ranking the placements needs); the
// fine stage, on all samples, from the best placement only.
constexpr double kIcpCoarseDistanceFactors[] = {3.0, 1.5};
constexpr double kIcpFineDistanceFactors[] = {0.75};
// Per stage: the tests' poses are the same as with 30, and hopeless seeds cost half.
constexpr int kIcpIterations = 15;
constexpr double kIcpCoarseFactor = 2.0;
// A mapped point this close (in inlier distances) to the placed model is the machine's;
// farther ones (a wall, a shelf) hide what lies behind them.
constexpr double kExplainedFactor = 2.0;
// A placement refused for its fitness is a partly mapped machine, not a coincidence of
// other surfaces, when its covered samples fit within max_rmse_m and the map covers this
// share of what one viewpoint sees (one that sees kMinViewShare of the visible samples at
// least): on the synthetic lab, a side seen is at least 0.8 covered and a mapping walk's
// glimpse of the unwinder 0.61, while the best placement in a map without it reached 0.49
// (with a 12 mm RMSE).
constexpr double kMappedSideShare = 0.5;
constexpr double kMinViewShare = 0.1;

std::string percent_text(double share) { return fixed_text(100.0 * share, 0) + " %"; }

void require(bool ok, const std::string& option, const std::string& expected, double value) {
  if (ok) return;
  throw Error("machine registration: option " + option + " must be " + expected + ", got " + number_text(value));
}

void validate(const RegistrationOptions& o) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto share = [](double v) { return v > 0.0 && v <= 1.0; };
  if (o.guess) {
    require(std::isfinite(o.guess->x_m), "guess x_m", "finite", o.guess->x_m);
    require(std::isfinite(o.guess->y_m), "guess y_m", "finite", o.guess->y_m);
    require(std::isfinite(o.guess->yaw_rad), "guess yaw_rad", "finite", o.guess->yaw_rad);
  }
  require(std::isfinite(o.guess_radius_m) && o.guess_radius_m >= 0.0, "guess_radius_m", ">= 0", o.guess_radius_m);
  require(o.guess_yaw_rad >= 0.0 && o.guess_yaw_rad <= kPi, "guess_yaw_rad", "in [0, pi]", o.guess_yaw_rad);
  require(positive(o.inlier_distance_m), "inlier_distance_m", "> 0", o.inlier_distance_m);
  require(o.inlier_normal_rad > 0.0 && o.inlier_normal_rad <= kPi / 2.0, "inlier_normal_rad", "in (0, pi/2]",
          o.inlier_normal_rad);
  require(share(o.min_fitness), "min_fitness", "in (0, 1]", o.min_fitness);
  require(positive(o.max_rmse_m), "max_rmse_m", "> 0", o.max_rmse_m);
  require(share(o.ambiguity_ratio), "ambiguity_ratio", "in (0, 1]", o.ambiguity_ratio);
  require(positive(o.distinct_distance_m), "distinct_distance_m", "> 0", o.distinct_distance_m);
  require(positive(o.distinct_rad), "distinct_rad", "> 0", o.distinct_rad);
  require(o.viewpoints >= 4 && o.viewpoints <= 64, "viewpoints", "in [4, 64]", o.viewpoints);
  require(positive(o.viewpoint_height_m), "viewpoint_height_m", "> 0", o.viewpoint_height_m);
  require(positive(o.viewpoint_distance_m), "viewpoint_distance_m", "> 0", o.viewpoint_distance_m);
  require(o.max_incidence_rad > 0.0 && o.max_incidence_rad < kPi / 2.0, "max_incidence_rad", "in (0, pi/2)",
          o.max_incidence_rad);
  require(std::isfinite(o.floor_margin_m) && o.floor_margin_m >= 0.0, "floor_margin_m", ">= 0", o.floor_margin_m);
}

void validate(const DenseCloud& cloud) {
  if (cloud.points_w.empty()) {
    throw Error("machine registration: the map's dense cloud is empty (expected the points that map build fuses)");
  }
  if (cloud.normals_w.size() != cloud.points_w.size()) {
    throw Error("machine registration: the map's dense cloud has " + std::to_string(cloud.normals_w.size()) +
                " normals for " + std::to_string(cloud.points_w.size()) + " points (expected one per point)");
  }
  if (!(std::isfinite(cloud.voxel_m) && cloud.voxel_m > 0.0)) {
    throw Error("machine registration: the map's dense cloud has voxel size " + number_text(cloud.voxel_m) +
                " m (expected > 0)");
  }
  for (std::size_t i = 0; i < cloud.points_w.size(); ++i) {
    if (!cloud.points_w[i].allFinite() || !cloud.normals_w[i].allFinite() || cloud.normals_w[i].norm() < 0.5f) {
      throw Error("machine registration: the map's dense cloud has a NaN, infinite or zero value at point " +
                  std::to_string(i) + " (expected finite points with unit normals)");
    }
  }
}

// The model's surface in its own frame, as registration uses it.
struct ModelSurface {
  SurfaceSamples raw;      // half a map voxel apart: a surface without holes in a voxel grid
  SurfaceSamples all;      // one per map voxel
  SurfaceSamples visible;  // of those, the ones above the floor margin that the ring sees
  SurfaceSamples scoring;  // `visible` thinned out for scoring placements
  open3d::geometry::PointCloud icp_fine;    // `visible`, for the ICP's last stage
  open3d::geometry::PointCloud icp_coarse;  // `visible` thinned out, for its earlier ones
  Eigen::Vector2d centre_xy = Eigen::Vector2d::Zero();  // of the footprint's bounding box
  double footprint_radius_m = 0.0;  // of the circle around the footprint's box
  double bottom_m = 0.0;
  double top_m = 0.0;
  std::vector<Eigen::Vector3d> ring;  // the viewpoints
};

Eigen::Vector3d footprint_centre(const ModelSurface& surface, const Eigen::Isometry3d& map_T_machine) {
  return map_T_machine * Eigen::Vector3d(surface.centre_xy.x(), surface.centre_xy.y(), 0.0);
}

// The box around the ring of viewpoints and the model placed by map_T_machine, from the
// floor up: where sight lines run.
Eigen::AlignedBox3d viewing_box(const ModelSurface& surface, const Eigen::Isometry3d& map_T_machine,
                                const RegistrationOptions& options) {
  const Eigen::Vector3d centre = footprint_centre(surface, map_T_machine);
  const double radius_m = surface.footprint_radius_m + options.viewpoint_distance_m;
  return {Eigen::Vector3d(centre.x() - radius_m, centre.y() - radius_m, std::min(surface.bottom_m, 0.0)),
          Eigen::Vector3d(centre.x() + radius_m, centre.y() + radius_m,
                          std::max(surface.top_m, options.viewpoint_height_m))};
}

ModelSurface model_surface(const mesh::Model& model, double voxel_m, const RegistrationOptions& options) {
  if (surface_area_m2(model) <= 0.0) {
    throw Error("machine registration: the model has no triangle with an area (expected a CAD model's surface)");
  }
  ModelSurface surface;
  // Half a voxel between raw samples leaves no voxel that the surface crosses empty.
  surface.raw = sample_surface(model, 0.5 * voxel_m);
  surface.all = select_per_voxel(surface.raw, voxel_m);
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : surface.all.points) box.extend(p);
  surface.centre_xy = box.center().head<2>();
  surface.footprint_radius_m = 0.5 * (box.max() - box.min()).head<2>().norm();
  surface.bottom_m = box.min().z();
  surface.top_m = box.max().z();
  surface.ring = viewpoint_ring(surface.centre_xy, surface.footprint_radius_m + options.viewpoint_distance_m,
                                options.viewpoint_height_m, options.viewpoints);

  OccupancyGrid self(viewing_box(surface, Eigen::Isometry3d::Identity(), options), voxel_m);
  for (const Eigen::Vector3d& p : surface.raw.points) self.mark(p);
  const std::vector<std::uint64_t> masks =
      visibility_masks(surface.all, surface.ring, self, options.max_incidence_rad, ViewCount::any);
  std::vector<bool> keep(surface.all.size());
  for (std::size_t i = 0; i < keep.size(); ++i) {
    keep[i] = masks[i] != 0 && surface.all.points[i].z() >= options.floor_margin_m;
  }
  surface.visible = selected(surface.all, keep);
  if (surface.visible.size() == 0) {
    throw Error("machine registration: no part of the model above " + number_text(options.floor_margin_m) +
                " m can be seen from " + number_text(options.viewpoint_height_m) +
                " m high around it (expected a machine standing on the floor, z up, in metres)");
  }
  surface.scoring = select_per_voxel(surface.visible, kScoreVoxelM);
  surface.icp_fine.points_ = surface.visible.points;
  surface.icp_coarse.points_ = select_per_voxel(surface.visible, kIcpCoarseFactor * voxel_m).points;
  return surface;
}

struct MapCrop {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;
};

// The map's points with height in [min_z_m, max_z_m] and, with `centre_xy`, within
// radius_m of it horizontally.
MapCrop crop(const DenseCloud& cloud, double min_z_m, double max_z_m, const std::optional<Eigen::Vector2d>& centre_xy,
             double radius_m) {
  MapCrop out;
  for (std::size_t i = 0; i < cloud.points_w.size(); ++i) {
    const Eigen::Vector3d p = cloud.points_w[i].cast<double>();
    if (p.z() < min_z_m || p.z() > max_z_m) continue;
    if (centre_xy && (p.head<2>() - *centre_xy).norm() > radius_m) continue;
    out.points.push_back(p);
    out.normals.push_back(cloud.normals_w[i].cast<double>().normalized());
  }
  return out;
}

// Residual variance times the inverse point-to-plane information of the correspondences,
// for the pose's 6-vector (translation, rotation) in the machine's frame, applied on the
// right: a residual n . (T exp(d) p - q) moves by n_m . (t + w x p), n_m = R^T n, so its
// row is (n_m, p x n_m). Open3D's GetInformationMatrixFromPointClouds is the
// point-to-point information about the target's origin, which would credit sliding along
// a plane with the tangential spread of the samples.
Matrix6d point_to_plane_covariance(const std::vector<Eigen::Vector3d>& source_m,
                                   const open3d::geometry::PointCloud& target, const Eigen::Isometry3d& map_T_machine,
                                   const open3d::pipelines::registration::CorrespondenceSet& pairs) {
  if (pairs.size() <= 6) return Matrix6d::Zero();
  Matrix6d information = Matrix6d::Zero();
  double squares = 0.0;
  for (const Eigen::Vector2i& pair : pairs) {
    const Eigen::Vector3d& p = source_m[std::size_t(pair[0])];
    const Eigen::Vector3d& q = target.points_[std::size_t(pair[1])];
    const Eigen::Vector3d& n = target.normals_[std::size_t(pair[1])];
    const double r = n.dot(map_T_machine * p - q);
    const Eigen::Vector3d n_m = map_T_machine.linear().transpose() * n;
    Vector6d row;
    row << n_m, p.cross(n_m);
    information += row * row.transpose();
    squares += r * r;
  }
  const double variance = squares / double(pairs.size() - 6);
  return variance * information.ldlt().solve(Matrix6d::Identity());
}

// One refined placement and how well the map supports it.
struct Placement {
  Eigen::Isometry3d map_T_machine = Eigen::Isometry3d::Identity();
  Matrix6d covariance = Matrix6d::Zero();
  std::int64_t correspondences = 0;
  double fitness = 0.0;
  std::int64_t visible = 0;
  std::int64_t covered = 0;
  double rmse_m = 0.0;
  bool fine = false;  // aligned by the ICP's fine stage
};

// The ICP's stages from `start`: point-to-plane, the correspondence distance shrinking
// stage by stage, on `samples` (model frame); the map's points within reach of the start.
Placement align_by_icp(const ModelSurface& surface, const DenseCloud& cloud, const Eigen::Isometry3d& start,
                       const open3d::geometry::PointCloud& samples, std::span<const double> distance_factors,
                       const RegistrationOptions& options) {
  namespace registration = open3d::pipelines::registration;
  const double reach_m = distance_factors.front() * options.inlier_distance_m;
  const MapCrop near = crop(cloud, 0.5 * options.floor_margin_m, surface.top_m + reach_m,
                            footprint_centre(surface, start).head<2>().eval(),
                            surface.footprint_radius_m + 2.0 * reach_m);
  Placement placement;
  placement.map_T_machine = start;
  if (near.points.empty()) return placement;
  open3d::geometry::PointCloud target;
  target.points_ = near.points;
  target.normals_ = near.normals;
  Eigen::Matrix4d T = start.matrix();
  registration::RegistrationResult result;
  for (const double factor : distance_factors) {
    result = registration::RegistrationICP(samples, target, factor * options.inlier_distance_m, T,
                                           registration::TransformationEstimationPointToPlane(),
                                           registration::ICPConvergenceCriteria(1e-6, 1e-6, kIcpIterations));
    T = result.transformation_;
  }
  placement.map_T_machine.matrix() = T;
  placement.correspondences = static_cast<std::int64_t>(result.correspondence_set_.size());
  placement.covariance =
      point_to_plane_covariance(samples.points_, target, placement.map_T_machine, result.correspondence_set_);
  return placement;
}

// The model placed in the map, with what its fitness needs: the samples and viewpoints in
// the map frame, the voxels that block views (the model's own surface and the mapped
// points that are not the machine's) and the map's points at the machine.
class PlacedModel {
 public:
  PlacedModel(const ModelSurface& surface, const DenseCloud& cloud, const Eigen::Isometry3d& map_T_machine,
              const RegistrationOptions& options)
      : samples_(transformed(surface.visible, map_T_machine)),
        occupancy_(viewing_box(surface, map_T_machine, options), cloud.voxel_m),
        near_map_(near_points(surface, cloud, map_T_machine, options)),
        options_(options) {
    for (const Eigen::Vector3d& v : surface.ring) ring_.push_back(map_T_machine * v);
    for (const Eigen::Vector3d& p : surface.raw.points) occupancy_.mark(map_T_machine * p);
    const SurfaceSamples all = transformed(surface.all, map_T_machine);
    const SearchCloud machine(all.points, {});
    const Eigen::AlignedBox3d box = viewing_box(surface, map_T_machine, options);
    for (const Eigen::Vector3f& point : cloud.points_w) {
      const Eigen::Vector3d p = point.cast<double>();
      if (p.z() < options.floor_margin_m || !box.contains(p)) continue;
      if (machine.nearest(p, kExplainedFactor * options.inlier_distance_m) < 0) occupancy_.mark(p);
    }
  }

  const SurfaceSamples& samples() const { return samples_; }
  const std::vector<Eigen::Vector3d>& ring() const { return ring_; }

  std::vector<std::uint64_t> visibility(ViewCount count) const {
    return visibility_masks(samples_, ring_, occupancy_, options_.max_incidence_rad, count);
  }

  // Whether sample i has a map point within the inlier distance and angle; if so, its
  // point-to-plane distance to it in `residual_m`.
  bool covered(std::size_t i, double& residual_m) const {
    const int j = near_map_.nearest(samples_.points[i], options_.inlier_distance_m);
    if (j < 0) return false;
    const Eigen::Vector3d& n = near_map_.normals()[std::size_t(j)];
    if (std::abs(n.dot(samples_.normals[i])) < std::cos(options_.inlier_normal_rad)) return false;
    residual_m = n.dot(samples_.points[i] - near_map_.points()[std::size_t(j)]);
    return true;
  }

 private:
  static SearchCloud near_points(const ModelSurface& surface, const DenseCloud& cloud,
                                 const Eigen::Isometry3d& map_T_machine, const RegistrationOptions& options) {
    const MapCrop near = crop(cloud, 0.5 * options.floor_margin_m, surface.top_m + options.inlier_distance_m,
                              footprint_centre(surface, map_T_machine).head<2>().eval(),
                              surface.footprint_radius_m + options.inlier_distance_m);
    return SearchCloud(near.points, near.normals);
  }

  SurfaceSamples samples_;
  std::vector<Eigen::Vector3d> ring_;
  OccupancyGrid occupancy_;
  SearchCloud near_map_;
  const RegistrationOptions& options_;
};

// Fitness and RMSE as RegistrationResult describes them.
void evaluate(const PlacedModel& placed, Placement& placement) {
  const std::vector<std::uint64_t> masks = placed.visibility(ViewCount::any);
  placement.visible = 0;
  placement.covered = 0;
  double squares = 0.0;
  for (std::size_t i = 0; i < masks.size(); ++i) {
    if (masks[i] == 0) continue;
    ++placement.visible;
    double residual_m = 0.0;
    if (!placed.covered(i, residual_m)) continue;
    ++placement.covered;
    squares += residual_m * residual_m;
  }
  placement.fitness = placement.visible > 0 ? double(placement.covered) / double(placement.visible) : 0.0;
  placement.rmse_m = placement.covered > 0 ? std::sqrt(squares / double(placement.covered)) : 0.0;
}

// How well the map covers the model from each side: per viewpoint of the ring, the
// share of the samples it sees that are covered, for the viewpoints that see at least
// kMinViewShare of all visible samples (NaN for the others).
std::vector<double> coverage_per_view(const PlacedModel& placed) {
  const std::vector<std::uint64_t> masks = placed.visibility(ViewCount::each);
  const std::size_t views = placed.ring().size();
  std::vector<std::int64_t> seen(views, 0), covered(views, 0);
  std::int64_t visible = 0;
  for (std::size_t i = 0; i < masks.size(); ++i) {
    if (masks[i] == 0) continue;
    ++visible;
    double residual_m = 0.0;
    const bool is_covered = placed.covered(i, residual_m);
    for (std::size_t v = 0; v < views; ++v) {
      if ((masks[i] >> v & 1u) == 0) continue;
      ++seen[v];
      if (is_covered) ++covered[v];
    }
  }
  std::vector<double> shares(views, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t v = 0; v < views; ++v) {
    if (double(seen[v]) >= kMinViewShare * double(visible)) shares[v] = double(covered[v]) / double(seen[v]);
  }
  return shares;
}

// "+x" / "+y" / "-x" / "-y": the machine's side that the ring's best-covered viewpoint
// faces (machine frame).
std::string best_covered_side(const ModelSurface& surface, const std::vector<double>& shares) {
  std::size_t best = 0;
  for (std::size_t v = 0; v < shares.size(); ++v) {
    if (shares[v] > shares[best] || !(shares[best] >= 0.0)) best = v;
  }
  const Eigen::Vector2d direction = surface.ring[best].head<2>() - surface.centre_xy;
  const char* names[] = {"+x", "+y", "-x", "-y"};
  const long quadrant = (std::lround(std::atan2(direction.y(), direction.x()) / (kPi / 2.0)) + 4) % 4;
  return names[quadrant];
}

// A refusal for too low a fitness: partly mapped when what the map holds of the machine
// fits and some side of it is mapped, else not found.
void refuse_low_fitness(const ModelSurface& surface, const PlacedModel& best, const RegistrationOptions& options,
                        RegistrationResult& result) {
  const std::vector<double> shares = coverage_per_view(best);
  double best_share = 0.0;
  int mapped_sides = 0;
  for (const double share : shares) {
    if (!(share >= 0.0)) continue;
    best_share = std::max(best_share, share);
    if (share >= kMappedSideShare) ++mapped_sides;
  }
  const std::string coverage = "the model's visible surface is only " + percent_text(result.fitness) +
                               " covered by the map (needs " + percent_text(options.min_fitness) + ")";
  if (best_share >= kMappedSideShare && result.rmse_m <= options.max_rmse_m) {
    result.status = RegistrationStatus::partly_mapped;
    result.refusal = coverage + ": the machine looks only partly mapped (seen from its " +
                     best_covered_side(surface, shares) + " side only, from " +
                     std::to_string(mapped_sides) + " of " + std::to_string(shares.size()) +
                     " directions around it); map it from all sides";
  } else {
    const std::string where = options.guess ? " near the guess" : "";
    result.status = RegistrationStatus::not_found;
    result.refusal = coverage + " at the best placement found" + where + ", from no side more than " +
                     percent_text(best_share) + ", and the covered part lies " + fixed_text(100.0 * result.rmse_m, 1) +
                     " cm (RMS) from it: the machine does not seem to be in the map" +
                     (options.guess ? " there" : "");
  }
}

void judge(const ModelSurface& surface, const DenseCloud& cloud, const RegistrationOptions& options,
           RegistrationResult& result) {
  if (result.fitness < options.min_fitness) {
    refuse_low_fitness(surface, PlacedModel(surface, cloud, result.map_T_machine, options), options, result);
  } else if (result.rmse_m > options.max_rmse_m) {
    result.status = RegistrationStatus::poor_fit;
    result.refusal = "the map's points lie " + fixed_text(100.0 * result.rmse_m, 1) +
                     " cm (RMS) from the model's surface (at most " + fixed_text(100.0 * options.max_rmse_m, 1) +
                     " cm allowed): the model does not match the mapped machine's shape";
  } else if (result.runner_up_map_T_machine && result.runner_up_fitness >= options.ambiguity_ratio * result.fitness) {
    const Eigen::Isometry3d d = result.map_T_machine.inverse() * *result.runner_up_map_T_machine;
    result.status = RegistrationStatus::ambiguous;
    result.refusal = "two placements " + fixed_text(d.translation().norm(), 2) + " m and " +
                     fixed_text(Eigen::AngleAxisd(d.linear()).angle() / kDeg, 0) +
                     " deg apart fit almost equally well (fitness " + fixed_text(result.fitness, 2) + " and " +
                     fixed_text(result.runner_up_fitness, 2) +
                     "): the registration is ambiguous; give a guess of the machine's placement";
  } else {
    result.status = RegistrationStatus::registered;
  }
}

// The global step: placements scored by the share of the model's samples near map
// points, from a grid around the guess or from a coarse grid over the whole map.
std::vector<ScoredPlacement> global_search(const ModelSurface& surface, const DenseCloud& cloud,
                                           const RegistrationOptions& options) {
  // Around a guess, wherever its placements put the model's samples.
  std::optional<Eigen::Vector2d> centre;
  double radius_m = 0.0;
  if (options.guess) {
    centre = Eigen::Vector2d(options.guess->x_m, options.guess->y_m);
    radius_m = options.guess_radius_m + surface.centre_xy.norm() + surface.footprint_radius_m + kScoreDistanceM;
  }
  const MapCrop near = crop(cloud, 0.5 * options.floor_margin_m, surface.top_m + kScoreDistanceM, centre, radius_m);
  const SearchCloud map(near.points, near.normals);
  if (map.empty()) return {};
  const double min_cos = std::cos(options.inlier_normal_rad);
  const PlacementScore score = [&](const FloorPlacement& p) {
    return covered_share(surface.scoring, to_pose(p), map, kScoreDistanceM, min_cos);
  };
  std::vector<ScoredPlacement> placements;
  if (options.guess) {
    placements = placements_around(*options.guess, options.guess_radius_m, options.guess_yaw_rad, kGridStepM,
                                   kGridStepRad, score);
  } else {
    placements = placements_everywhere(surface.scoring, map.points(), FloorGridSearch{}, score);
  }
  return distinct_best(std::move(placements), kRefinedPlacements, kSeedSeparationM, kSeedSeparationRad);
}

// The seeds aligned by the ICP's coarse stages, those it pulls to one pose once, scored,
// best first; the best also by the fine stage.
std::vector<Placement> refine(const ModelSurface& surface, const DenseCloud& cloud,
                              const std::vector<ScoredPlacement>& seeds, const RegistrationOptions& options) {
  std::vector<Placement> placements;
  for (const ScoredPlacement& seed : seeds) {
    Placement aligned =
        align_by_icp(surface, cloud, to_pose(seed.placement), surface.icp_coarse, kIcpCoarseDistanceFactors, options);
    const bool is_new = std::all_of(placements.begin(), placements.end(), [&](const Placement& p) {
      return distinct(p.map_T_machine, aligned.map_T_machine, options.distinct_distance_m, options.distinct_rad);
    });
    if (is_new) placements.push_back(std::move(aligned));
  }
  for (Placement& placement : placements) {
    evaluate(PlacedModel(surface, cloud, placement.map_T_machine, options), placement);
  }
  // The best gets the fine stage, also when it will be refused (its RMSE tells a partly
  // mapped machine from none). The stage may change its fitness a little: until the best
  // is one that had it, unless the best is refused for its fitness anyway.
  const auto by_fitness = [](const Placement& l, const Placement& r) { return l.fitness > r.fitness; };
  std::stable_sort(placements.begin(), placements.end(), by_fitness);
  do {
    Placement& best = placements.front();
    best = align_by_icp(surface, cloud, best.map_T_machine, surface.icp_fine, kIcpFineDistanceFactors, options);
    best.fine = true;
    evaluate(PlacedModel(surface, cloud, best.map_T_machine, options), best);
    std::stable_sort(placements.begin(), placements.end(), by_fitness);
  } while (!placements.front().fine && placements.front().fitness >= options.min_fitness);
  return placements;
}

}  // namespace

Eigen::Isometry3d to_pose(const FloorPlacement& placement) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(placement.x_m, placement.y_m, 0.0);
  pose.linear() = Eigen::AngleAxisd(placement.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return pose;
}

std::string_view to_string(RegistrationStatus status) {
  switch (status) {
    case RegistrationStatus::registered: return "registered";
    case RegistrationStatus::not_found: return "not-found";
    case RegistrationStatus::partly_mapped: return "partly-mapped";
    case RegistrationStatus::poor_fit: return "poor-fit";
    case RegistrationStatus::ambiguous: return "ambiguous";
  }
  return "unknown";
}

RegistrationResult register_machine(const DenseCloud& map_cloud, const mesh::Model& model,
                                    const RegistrationOptions& options) {
  validate(options);
  validate(map_cloud);
  const OneOpenMpThread one_thread;
  const ModelSurface surface = model_surface(model, map_cloud.voxel_m, options);
  const std::vector<ScoredPlacement> seeds = global_search(surface, map_cloud, options);

  RegistrationResult result;
  if (seeds.empty()) {
    result.status = RegistrationStatus::not_found;
    result.refusal = std::string("no placement of the model") + (options.guess ? " near the guess" : "") +
                     " meets the map's points: the machine does not seem to be in the map";
    return result;
  }
  const std::vector<Placement> placements = refine(surface, map_cloud, seeds, options);
  const Placement& best = placements.front();
  result.map_T_machine = best.map_T_machine;
  result.fitness = best.fitness;
  result.visible_samples = best.visible;
  result.covered_samples = best.covered;
  result.rmse_m = best.rmse_m;
  result.covariance = best.covariance;
  result.correspondences = best.correspondences;
  result.placements_refined = static_cast<int>(seeds.size());
  if (placements.size() > 1) {
    result.runner_up_map_T_machine = placements[1].map_T_machine;
    result.runner_up_fitness = placements[1].fitness;
  }
  judge(surface, map_cloud, options, result);
  return result;
}

}  // namespace vkloco::slam
