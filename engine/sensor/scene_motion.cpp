#include "scene_motion.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "vkloco/error.hpp"

namespace vkloco::sensor {

Eigen::Isometry3d look_at(const Eigen::Vector3d& eye_w, const Eigen::Vector3d& target_w) {
  const Eigen::Vector3d z = (target_w - eye_w).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();  // right of the view
  const Eigen::Vector3d y = z.cross(x);                                        // down
  Eigen::Isometry3d w_T_c = Eigen::Isometry3d::Identity();
  w_T_c.linear().col(0) = x;
  w_T_c.linear().col(1) = y;
  w_T_c.linear().col(2) = z;
  w_T_c.translation() = eye_w;
  return w_T_c;
}

Eigen::Isometry3d yawed(const Eigen::Vector3d& position_w, double yaw_rad) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = position_w;
  pose.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return pose;
}

RolledPose rolled_pose(const RollingPath& path, double t_s) {
  // Midpoint steps of 1/300 s, far below a frame, on a grid fixed at t = 0; the last step
  // ends at t. The pose is then a pure and smooth function of t, smooth enough for the
  // IMU's derivatives (synthetic_imu.hpp). Steps of t / ceil(t / step) instead moved the
  // whole grid with t, which across a jump of the speed (bobbin-robot's) made the position
  // jitter by up to the jump times a step.
  constexpr double kStep = 1.0 / 300.0;
  Eigen::Vector2d p = path.start_w;
  double heading = path.start_heading_rad;
  double distance = 0.0;
  const auto step = [&](double from_s, double dt) {
    const double t = from_s + 0.5 * dt;
    const double v = path.speed_mps(t);
    const double mid_heading = heading + 0.5 * dt * path.turn_rate_radps(t);
    p += v * dt * Eigen::Vector2d(std::cos(mid_heading), std::sin(mid_heading));
    heading += dt * path.turn_rate_radps(t);
    distance += v * dt;
  };
  const long full_steps = t_s > 0.0 ? static_cast<long>(std::floor(t_s / kStep)) : 0;
  for (long k = 0; k < full_steps; ++k) step(double(k) * kStep, kStep);
  const double last_from_s = double(full_steps) * kStep;
  if (t_s > last_from_s) step(last_from_s, t_s - last_from_s);
  RolledPose pose;
  pose.w_T_heading = yawed(Eigen::Vector3d(p.x(), p.y(), path.wheel_radius_m), heading);
  // Rolling forward (+x) turns the top forward: a positive rotation about +y.
  pose.w_T_o = pose.w_T_heading * Eigen::AngleAxisd(distance / path.wheel_radius_m, Eigen::Vector3d::UnitY());
  return pose;
}

namespace {

// Samples per spline segment: segments of a few metres, so that the arc-length table is
// finer than a millimetre and the walk's speed is constant to far below the IMU's noise.
constexpr int kSamplesPerSegment = 4000;

// The uniform cubic B-spline segment of control points p0..p3: curvature is continuous
// across segments, so the centripetal acceleration a walk at constant speed feels is too
// (an IMU would see a Catmull-Rom spline's curvature jumps as steps).
Eigen::Vector2d b_spline(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, const Eigen::Vector2d& p2,
                         const Eigen::Vector2d& p3, double u) {
  const double u2 = u * u, u3 = u2 * u, v = 1.0 - u;
  return (v * v * v * p0 + (3.0 * u3 - 6.0 * u2 + 4.0) * p1 + (-3.0 * u3 + 3.0 * u2 + 3.0 * u + 1.0) * p2 + u3 * p3) /
         6.0;
}

}  // namespace

LoopPath::LoopPath(std::vector<Eigen::Vector2d> points, double speed_mps) : speed_mps_(speed_mps) {
  if (points.size() < 3) throw Error("LoopPath: needs at least 3 points, got " + std::to_string(points.size()));
  if (!(speed_mps > 0.0)) throw Error("LoopPath: the speed must be > 0 m/s");
  const std::size_t n = points.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& p0 = points[(i + n - 1) % n];
    const Eigen::Vector2d& p1 = points[i];
    const Eigen::Vector2d& p2 = points[(i + 1) % n];
    const Eigen::Vector2d& p3 = points[(i + 2) % n];
    for (int k = 0; k < kSamplesPerSegment; ++k) samples_.push_back(b_spline(p0, p1, p2, p3, double(k) / kSamplesPerSegment));
  }
  samples_.push_back(samples_.front());
  arc_m_.assign(samples_.size(), 0.0);
  for (std::size_t i = 1; i < samples_.size(); ++i) arc_m_[i] = arc_m_[i - 1] + (samples_[i] - samples_[i - 1]).norm();
}

Eigen::Vector2d LoopPath::at_arc(double s_m) const {
  s_m = std::fmod(s_m, length_m());
  if (s_m < 0.0) s_m += length_m();
  const auto it = std::upper_bound(arc_m_.begin(), arc_m_.end(), s_m);
  const std::size_t i = std::clamp<std::size_t>(std::size_t(it - arc_m_.begin()), 1, arc_m_.size() - 1);
  const double span = arc_m_[i] - arc_m_[i - 1];
  const double f = span > 0.0 ? (s_m - arc_m_[i - 1]) / span : 0.0;
  return samples_[i - 1] + f * (samples_[i] - samples_[i - 1]);
}

Eigen::Vector2d LoopPath::position(double t_s) const { return at_arc(speed_mps_ * t_s); }

Eigen::Vector2d LoopPath::direction(double t_s) const {
  // A central difference over 5 cm of the walk: smooth where the table's chords are not.
  const double s = speed_mps_ * t_s;
  return (at_arc(s + 0.025) - at_arc(s - 0.025)).normalized();
}

}  // namespace vkloco::sensor
