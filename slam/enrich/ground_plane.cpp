#include "vkloco/slam/ground_plane.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <open3d/geometry/PointCloud.h>
#include <open3d/utility/Random.h>

#include "open3d_cloud.hpp"
#include "vkloco/error.hpp"

namespace vkloco::slam {
namespace {

constexpr double kGravityMps2 = 9.81;

struct Plane {
  Eigen::Vector3d normal;
  double offset_m;
};

// The least-squares plane of `points` (the smallest principal axis of their scatter),
// its normal on the side of `up_w`.
Plane least_squares_plane(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& up_w) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  mean /= double(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
  Eigen::Vector3d normal = solver.eigenvectors().col(0);
  if (normal.dot(up_w) < 0.0) normal = -normal;
  return {normal, -normal.dot(mean)};
}

double distance_m(const Plane& plane, const Eigen::Vector3d& p) { return plane.normal.dot(p) + plane.offset_m; }

}  // namespace

GravityEstimate estimate_gravity(std::span<const SpecificForce> samples) {
  if (samples.empty()) throw Error("gravity: no accelerometer sample falls within the walk's poses");
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const SpecificForce& s : samples) sum += s.force_w;
  const Eigen::Vector3d mean = sum / double(samples.size());
  if (mean.norm() < 5.0) {
    throw Error("gravity: the accelerometer's mean force in the map is " + std::to_string(mean.norm()) +
                " m/s^2, not about 9.81: the samples are not in m/s^2 or do not belong to these poses");
  }
  return {.up_w = mean.normalized(), .consistency = mean.norm() / kGravityMps2, .samples = samples.size()};
}

Eigen::Vector3d up_from_cameras(const Map& map) {
  if (map.keyframes.empty()) throw Error("ground plane: the map has no keyframes to take up from");
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Keyframe& k : map.keyframes) sum -= k.w_T_c.linear().col(1);
  if (sum.norm() < 1e-9) throw Error("ground plane: the keyframes' cameras give no up direction");
  return sum.normalized();
}

GroundPlane fit_ground_plane(const DenseCloud& cloud, const Eigen::Vector3d& up_hint_w, const GroundPlaneOptions& options) {
  if (!(up_hint_w.norm() > 0.0) || !up_hint_w.allFinite()) throw Error("ground plane: the up direction is zero or not finite");
  if (!(options.distance_m > 0.0) || options.planes < 1 || options.iterations < 1) {
    throw Error("ground plane: the distance, plane count and iterations must be > 0");
  }
  const Eigen::Vector3d up_w = up_hint_w.normalized();
  open3d::geometry::PointCloud rest = to_open3d(cloud);
  rest.normals_.clear();
  open3d::utility::random::Seed(int(options.seed));
  std::optional<Plane> floor;
  double floor_height_m = 0.0;
  for (int k = 0; k < options.planes && std::int64_t(rest.points_.size()) >= options.min_inliers; ++k) {
    const auto [model, inliers] = rest.SegmentPlane(options.distance_m, 3, options.iterations);
    if (std::int64_t(inliers.size()) < options.min_inliers) break;
    Plane plane{model.head<3>(), model[3]};
    const double norm = plane.normal.norm();
    plane.normal /= norm;
    plane.offset_m /= norm;
    if (plane.normal.dot(up_w) < 0.0) plane = {-plane.normal, -plane.offset_m};
    const double tilt_rad = std::acos(std::clamp(plane.normal.dot(up_w), -1.0, 1.0));
    // Height along up of the plane's foot: lower planes have smaller heights.
    const double height_m = -plane.offset_m;
    if (tilt_rad <= options.max_tilt_rad && (!floor || height_m < floor_height_m)) {
      floor = plane;
      floor_height_m = height_m;
    }
    rest = *rest.SelectByIndex(inliers, true);
  }
  if (!floor) {
    throw Error("ground plane: no plane within " + std::to_string(options.max_tilt_rad * 180.0 / M_PI) +
                " deg of up holds " + std::to_string(options.min_inliers) + " of the cloud's " +
                std::to_string(cloud.points_w.size()) + " points: the walk did not see enough floor");
  }
  // Least squares on the RANSAC plane's inliers in the whole cloud, twice: the second pass
  // takes the inliers of the first refined plane.
  Plane plane = *floor;
  std::vector<Eigen::Vector3d> inliers;
  for (int pass = 0; pass < 2; ++pass) {
    inliers.clear();
    for (const Eigen::Vector3f& p : cloud.points_w) {
      if (std::abs(distance_m(plane, p.cast<double>())) <= options.distance_m) inliers.push_back(p.cast<double>());
    }
    plane = least_squares_plane(inliers, up_w);
  }
  double sum_sq = 0.0;
  for (const Eigen::Vector3d& p : inliers) sum_sq += distance_m(plane, p) * distance_m(plane, p);
  return {.normal_w = plane.normal,
          .offset_m = plane.offset_m,
          .rms_m = std::sqrt(sum_sq / double(inliers.size())),
          .inliers = std::int64_t(inliers.size()),
          .gravity_angle_rad = std::nullopt};
}

Eigen::Isometry3d floor_frame(const GroundPlane& ground, const Eigen::Isometry3d& w_T_first) {
  const Eigen::Vector3d z = ground.normal_w.normalized();
  Eigen::Vector3d x = w_T_first.linear().col(2);
  x -= x.dot(z) * z;
  // A camera looking straight down: its image's up (-y) gives the direction instead.
  if (x.norm() < 1e-3) x = -w_T_first.linear().col(1) + w_T_first.linear().col(1).dot(z) * z;
  x.normalize();
  Eigen::Isometry3d w_T_floor = Eigen::Isometry3d::Identity();
  w_T_floor.linear().col(0) = x;
  w_T_floor.linear().col(1) = z.cross(x);
  w_T_floor.linear().col(2) = z;
  const Eigen::Vector3d camera_w = w_T_first.translation();
  w_T_floor.translation() = camera_w - (z.dot(camera_w) + ground.offset_m) * z;
  return w_T_floor.inverse();
}

void transform_map(Map& map, const Eigen::Isometry3d& new_T_w) {
  const Eigen::Matrix3d r = new_T_w.linear();
  if (!new_T_w.matrix().allFinite() || !(r.transpose() * r).isIdentity(1e-9) || r.determinant() < 0.0) {
    throw Error("transform_map: the transform is not a rigid motion");
  }
  for (Keyframe& k : map.keyframes) k.w_T_c = new_T_w * k.w_T_c;
  for (MapPoint& p : map.points) p.position_w = new_T_w * p.position_w;
  const Eigen::Matrix3f rf = r.cast<float>();
  for (Eigen::Vector3f& p : map.enrichment.cloud.points_w) p = (new_T_w * p.cast<double>()).cast<float>();
  for (Eigen::Vector3f& n : map.enrichment.cloud.normals_w) n = rf * n;
  if (map.enrichment.ground) {
    GroundPlane& g = *map.enrichment.ground;
    const Eigen::Vector3d on_plane_w = -g.offset_m * g.normal_w;
    g.normal_w = r * g.normal_w;
    g.offset_m = -g.normal_w.dot(new_T_w * on_plane_w);
  }
  for (Machine& m : map.enrichment.machines) m.map_T_machine = new_T_w * m.map_T_machine;
  for (Waypoint& w : map.enrichment.waypoints) w.map_T_waypoint = new_T_w * w.map_T_waypoint;
}

}  // namespace vkloco::slam
