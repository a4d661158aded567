#pragma once
// The enriched map's floor (map.hpp, GroundPlane) and the frame it gives the map: a robust
// plane fit of the dense cloud (Open3D's RANSAC, then least squares on the inliers),
// guided by an up direction from the IMU's gravity where the walk had one, from the
// cameras otherwise. `vkloco map build` then moves the whole map into a frame that is
// z-up with the floor at z = 0, which is where machines and waypoints are defined.

#include <cstdint>
#include <optional>
#include <span>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vkloco/slam/map.hpp"

namespace vkloco::slam {

// One accelerometer sample turned into the map: R_w_imu times the specific force (m/s^2),
// which at rest is +9.81 m/s^2 up.
struct SpecificForce {
  Eigen::Vector3d force_w = Eigen::Vector3d::Zero();
};

// Up in the map from the accelerometer, and how far to trust it.
struct GravityEstimate {
  Eigen::Vector3d up_w = Eigen::Vector3d::UnitZ();  // unit
  // |mean force| / 9.81: near 1 when the walk's own accelerations averaged out.
  double consistency = 0.0;
  std::size_t samples = 0;
};

// Up in the map from the accelerometer over a whole walk: the mean of the specific forces
// in the map. The walk's own accelerations average out over a walk that ends as it began
// (its mean is the change of velocity over the duration), and centripetal terms turn with
// the walker: what is left is gravity. Throws vkloco::Error for no sample or a mean below
// 5 m/s^2 (not an accelerometer in m/s^2, or poses that do not belong to it).
GravityEstimate estimate_gravity(std::span<const SpecificForce> samples);

// Up from the cameras where there is no IMU: the mean of the keyframes' -y axes (a camera
// held upright has y pointing down). Throws vkloco::Error for a map without keyframes.
Eigen::Vector3d up_from_cameras(const Map& map);

// The RANSAC plane search of fit_ground_plane.
struct GroundPlaneOptions {
  double distance_m = 0.02;         // RANSAC inlier distance
  double max_tilt_rad = 0.35;       // a floor candidate's normal is within 20 deg of up
  std::int64_t min_inliers = 2000;  // ... and holds at least this many points
  int planes = 6;                   // planes segmented one after another, largest first
  int iterations = 2000;            // RANSAC iterations per plane
  unsigned seed = 0;
};

// The floor: of the planes found one after another in `cloud`, the lowest along `up_w`
// among those within max_tilt_rad of it with at least min_inliers points (a table or a
// shelf board is higher), refined by least squares on its inliers; the normal points along
// up. gravity_angle_rad is left unset: the caller sets it where up came from an IMU.
// Throws vkloco::Error when no plane qualifies.
GroundPlane fit_ground_plane(const DenseCloud& cloud, const Eigen::Vector3d& up_w, const GroundPlaneOptions& options = {});

// The floor frame: z along the plane's normal, the origin where `w_T_first` (the first
// keyframe's camera) stands on the floor, x along that camera's view projected onto the
// floor. Returns floor_T_w.
Eigen::Isometry3d floor_frame(const GroundPlane& ground, const Eigen::Isometry3d& w_T_first);

// Moves everything the map holds by new_T_w: keyframes, points, the cloud, the ground
// plane, machines and waypoints (links are relative and stay). Throws vkloco::Error for a
// transform that is not rigid.
void transform_map(Map& map, const Eigen::Isometry3d& new_T_w);

}  // namespace vkloco::slam
