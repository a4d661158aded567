#include "vkloco/perception/odometry_check.hpp"

#include <cmath>

#include "vkloco/error.hpp"

namespace vkloco::perception {
namespace {

double angle_rad(const Eigen::Isometry3d& motion) { return Eigen::AngleAxisd(motion.linear()).angle(); }

}  // namespace

std::string_view to_string(Localization localization) {
  switch (localization) {
    case Localization::slam: return "slam";
    case Localization::odometry: return "odometry";
    case Localization::lost: return "lost";
  }
  return "lost";
}

OdometryCheck::OdometryCheck(const OdometryOptions& options) : options_(options) {
  const auto valid = [](double value) { return value >= 0.0 && std::isfinite(value); };
  if (!valid(options.margin_m) || !valid(options.margin_rad) || !valid(options.drift_share) ||
      !valid(options.dead_reckoning_s)) {
    throw Error("perception: the odometry's margin_m, margin_rad, drift_share and dead_reckoning_s must be finite and >= 0");
  }
}

Located OdometryCheck::locate(double time_s, const std::optional<Eigen::Isometry3d>& slam_map_T_depth,
                              const std::optional<Eigen::Isometry3d>& odom_T_depth) {
  Located out;
  std::optional<Eigen::Isometry3d> accepted = slam_map_T_depth;
  std::optional<Eigen::Isometry3d> predicted;
  if (odom_T_depth && anchor_) {
    const Eigen::Isometry3d moved = anchor_->odom_T_depth.inverse() * *odom_T_depth;
    predicted = anchor_->map_T_depth * moved;
    if (accepted) {
      const Eigen::Isometry3d off = predicted->inverse() * *accepted;
      const bool agrees = off.translation().norm() <= options_.margin_m + options_.drift_share * moved.translation().norm() &&
                          angle_rad(off) <= options_.margin_rad + options_.drift_share * angle_rad(moved);
      if (!agrees) {
        out.refused_slam_pose = true;
        accepted.reset();
      }
    }
  }
  if (accepted) {
    out.localization = Localization::slam;
    out.map_T_depth = accepted;
    if (odom_T_depth) {
      anchor_ = Anchor{.time_s = time_s, .map_T_depth = *accepted, .odom_T_depth = *odom_T_depth};
    } else {
      anchor_.reset();
    }
    return out;
  }
  if (!predicted) return out;
  out.prior = predicted;
  if (time_s - anchor_->time_s <= options_.dead_reckoning_s) {
    out.localization = Localization::odometry;
    out.map_T_depth = predicted;
  }
  return out;
}

}  // namespace vkloco::perception
