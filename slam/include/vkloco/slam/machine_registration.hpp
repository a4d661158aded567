#pragma once
// Registers a machine's CAD model into the map's dense cloud (issue 9, `vkloco map
// register`; paper III-C1): a floor-constrained global search over position and yaw (or a
// local one around a guess), point-to-plane ICP from the best few placements, and a
// verdict. The verdict refuses a placement that the map does not support: too little of
// the surface that a walking camera could see is mapped (a machine seen from one side
// only, the paper's failure case ii, or one that is not in the map), the surfaces do not
// agree, or a distinct second placement fits almost as well.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vkloco/mesh/mesh.hpp"
#include "vkloco/slam/map.hpp"

namespace vkloco::slam {

// A machine standing on the map's floor: its model's origin at (x, y, 0), its z along the
// map's z, turned by yaw about it.
struct FloorPlacement {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

// The placement as a pose, map_T_machine.
Eigen::Isometry3d to_pose(const FloorPlacement& placement);

// The search, ICP and verdict thresholds of register_machine.
struct RegistrationOptions {
  // Where the machine roughly stands. With it, only placements within guess_radius_m and
  // guess_yaw_rad of it are searched; without it, the whole map is.
  std::optional<FloorPlacement> guess;
  double guess_radius_m = 0.5;
  double guess_yaw_rad = 0.52;  // 30 deg

  // A model surface sample is covered by the map when a map point lies within this
  // distance and its normal within inlier_normal_rad of the sample's (either side).
  // About two voxels of the 2 cm cloud `map build` fuses.
  double inlier_distance_m = 0.04;
  double inlier_normal_rad = 1.05;  // 60 deg

  // Refusals. min_fitness: the share of the visible surface the map must cover (the
  // unwinder in clouds ray cast from every side a person reaches scores 0.99, from a 60 deg
  // arc in front of it 0.60; in maps that `map build` made of the lab-map walks 0.93, of
  // lab-map-partial 0.31). max_rmse_m: the point-to-plane RMS of the covered
  // samples. ambiguity_ratio: a second placement farther than distinct_distance_m or
  // distinct_rad from the best one, whose fitness is at least this share of the best's,
  // makes the result ambiguous.
  double min_fitness = 0.8;
  double max_rmse_m = 0.01;
  double ambiguity_ratio = 0.9;
  double distinct_distance_m = 0.10;
  double distinct_rad = 0.087;  // 5 deg

  // What a walking camera could see, which the fitness counts (RegistrationResult::
  // fitness): `viewpoints` camera positions on a ring at viewpoint_height_m,
  // viewpoint_distance_m outside the circle around the model's footprint; a surface seen
  // more obliquely than max_incidence_rad is not measured; samples below floor_margin_m
  // are neither counted nor matched, because a map cannot tell a machine's foot from the
  // floor there.
  int viewpoints = 36;  // 4 to 64
  double viewpoint_height_m = 1.5;
  double viewpoint_distance_m = 1.0;
  double max_incidence_rad = 1.22;  // 70 deg
  double floor_margin_m = 0.05;
};

// The verdict of register_machine.
enum class RegistrationStatus {
  registered,
  not_found,      // too little is covered, and that does not fit closely or covers no side
  partly_mapped,  // too little is covered, but that fits within max_rmse_m and covers a side
  poor_fit,       // the covered surface lies too far from the model's (RMSE)
  ambiguous,      // a distinct second placement fits almost as well
};

// "registered" / "not-found" / "partly-mapped" / "poor-fit" / "ambiguous".
std::string_view to_string(RegistrationStatus status);

// A registration's placement, verdict and the figures it was judged on.
struct RegistrationResult {
  RegistrationStatus status = RegistrationStatus::not_found;
  // Why the registration was refused, for a user; empty when registered.
  std::string refusal;

  // The best placement found, also when refused (for diagnostics); the ICP's, so it need
  // not stand exactly on the floor.
  Eigen::Isometry3d map_T_machine = Eigen::Isometry3d::Identity();
  // The share of the model's visible surface samples (one per map voxel) that the map
  // covers. A sample is visible when it is above floor_margin_m and one of the ring's
  // viewpoints sees it within max_incidence_rad, with neither the model itself nor a
  // mapped surface that is not the machine's (a wall close behind it) in between. So
  // faces that touch the floor or another part, interiors, and a back against a wall do
  // not count: a machine mapped from every side that a person can walk to scores near 1,
  // one seen from one side far less.
  double fitness = 0.0;
  std::int64_t visible_samples = 0;
  std::int64_t covered_samples = 0;  // the fitness's numerator
  // Point-to-plane RMS distance of the covered samples to their map points.
  double rmse_m = 0.0;
  // Of the pose's 6-vector (translation m, rotation rad, in the machine's frame, applied
  // on the right of map_T_machine): the residual variance times the inverse of the final
  // ICP's point-to-plane information. Zero without correspondences. It knows the depth
  // noise only, not the biases of voxels and fused edges: on the synthetic lab its
  // standard deviations (0.13 mm, 0.007 deg) are a tenth of the errors (1 to 2.4 mm).
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  std::int64_t correspondences = 0;  // the final ICP's sample-to-map pairs

  // The best placement distinct from map_T_machine (see RegistrationOptions), if any.
  std::optional<Eigen::Isometry3d> runner_up_map_T_machine;
  double runner_up_fitness = 0.0;  // 0 without a runner-up
  int placements_refined = 0;      // the global search's best placements that ICP refined

  // Whether the machine was registered (status registered).
  bool registered() const { return status == RegistrationStatus::registered; }
};

// Registers `model` (metres, its frame's origin on the floor, z up) into `map_cloud` (the
// map frame, z up, floor at z = 0). Deterministic: the same inputs give the same result,
// bit for bit (no random draws; Open3D's loops run in one thread). A refusal is a result,
// not an exception. Throws
// vkloco::Error naming the input for an empty or malformed cloud, a model without a
// surface, and options out of range.
RegistrationResult register_machine(const DenseCloud& map_cloud, const mesh::Model& model,
                                    const RegistrationOptions& options = {});

}  // namespace vkloco::slam
