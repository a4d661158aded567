#include "vkloco/sim/walker.hpp"

#include "vkloco/control/head_camera.hpp"

#include <cmath>
#include <numbers>

namespace vkloco::sim {

namespace {

using control::Pose2;

Pose2 interpolate(const Pose2& a, const Pose2& b, double t) {
  return {a.x_m + t * (b.x_m - a.x_m), a.y_m + t * (b.y_m - a.y_m),
          control::wrap_angle(a.yaw_rad + t * control::wrap_angle(b.yaw_rad - a.yaw_rad))};
}

Pose2 rotate_about(const Pose2& pose, const Eigen::Vector2d& pivot, double angle_rad) {
  const Eigen::Vector2d p = Eigen::Rotation2Dd(angle_rad) * (pose.position() - pivot) + pivot;
  return {p.x(), p.y(), control::wrap_angle(pose.yaw_rad + angle_rad)};
}

Eigen::Vector2d left_of(const Pose2& pose) { return {-std::sin(pose.yaw_rad), std::cos(pose.yaw_rad)}; }

}  // namespace

Walker::Walker(const control::RobotProfile& profile, const control::Pose2& base) : profile_(profile) {
  const Eigen::Vector2d half_width = 0.5 * profile.step_width_m * left_of(base);
  feet_[index(control::Side::left)] = {base.x_m + half_width.x(), base.y_m + half_width.y(), base.yaw_rad};
  feet_[index(control::Side::right)] = {base.x_m - half_width.x(), base.y_m - half_width.y(), base.yaw_rad};
}

void Walker::replan(const std::vector<control::Footstep>& footsteps) {
  plan_.assign(footsteps.begin(), footsteps.end());
  if (!stepping_) start_next_step();
}

void Walker::start_next_step() {
  stepping_ = !plan_.empty();
  if (!stepping_) return;
  step_ = plan_.front();
  plan_.pop_front();
  lift_off_ = feet_[index(step_.side)];
  step_elapsed_s_ = 0.0;
}

void Walker::advance(double dt_s) {
  double left_s = dt_s;
  while (stepping_) {
    const double remaining_s = step_.duration_s - step_elapsed_s_;
    Pose2& swing = feet_[index(step_.side)];
    if (remaining_s > left_s) {
      step_elapsed_s_ += left_s;
      swing = interpolate(lift_off_, step_.foot, step_elapsed_s_ / step_.duration_s);
      return;
    }
    swing = step_.foot;
    left_s -= std::max(remaining_s, 0.0);
    start_next_step();
  }
}

void Walker::slip(double angle_rad) {
  const Eigen::Vector2d pivot = base().position();
  for (Pose2& foot : feet_) foot = rotate_about(foot, pivot, angle_rad);
  lift_off_ = rotate_about(lift_off_, pivot, angle_rad);
}

Pose2 Walker::base() const {
  const Pose2& left = feet_[0];
  const Pose2& right = feet_[1];
  const double mean_yaw_rad = left.yaw_rad + 0.5 * control::wrap_angle(right.yaw_rad - left.yaw_rad);
  return {0.5 * (left.x_m + right.x_m), 0.5 * (left.y_m + right.y_m), control::wrap_angle(mean_yaw_rad)};
}

int Walker::steps_left() const { return static_cast<int>(plan_.size()) + (stepping_ ? 1 : 0); }

Eigen::Vector3d Walker::shoulder(control::Side side) const {
  const Pose2 b = base();
  const double sign = side == control::Side::left ? 1.0 : -1.0;
  const Eigen::Vector2d p = b.position() + sign * 0.5 * profile_.shoulder_width_m * left_of(b);
  return {p.x(), p.y(), profile_.shoulder_height_m};
}

// The centre of mass, and the head with it, shifts over the support foot during each step
// and back to the middle at touch-down: one full left-right sway per two steps.
double Walker::sway_m() const {
  if (!stepping_ || step_.duration_s <= 0.0) return 0.0;
  const double towards_support = step_.side == control::Side::left ? -1.0 : 1.0;
  return towards_support * profile_.head_sway_m * std::sin(std::numbers::pi * step_elapsed_s_ / step_.duration_s);
}

Eigen::Isometry3d Walker::w_T_c() const {
  // The head's kinematics (control::base_T_camera), swayed sideways over the support foot.
  const Eigen::Isometry3d lab_T_base = control::to_isometry(base());
  return lab_T_base * Eigen::Translation3d(0.0, sway_m(), 0.0) * control::base_T_camera(profile_);
}

}  // namespace vkloco::sim
