#include "vkloco/control/stance.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <string>

#include "vkloco/error.hpp"

namespace vkloco::control {
namespace {

constexpr double kPi = std::numbers::pi;

// The robot's clearance to the object's tread when it stands behind it to push.
double clearance_m(const SpokedObject& shape, const RobotProfile& profile) {
  const double gap_m = profile.stance_distance_m - shape.rolling_radius_m;
  if (!(gap_m > 0.0)) {
    throw Error("robot profile '" + profile.name + "': stance_distance_m (" +
                std::to_string(profile.stance_distance_m) + ") must exceed the object's rolling radius (" +
                std::to_string(shape.rolling_radius_m) + ")");
  }
  return gap_m;
}

Pose2 behind(const Pose2& object, double push_m, const RobotProfile& profile) {
  const double push_sign = push_m >= 0.0 ? 1.0 : -1.0;
  return compose(object, {-push_sign * profile.stance_distance_m, 0.0, push_m >= 0.0 ? 0.0 : kPi});
}

// The base's distance from the object's axle line when beside it. Behind it, the tread
// curves away below and above the axle, so the stance's gap to the tread may be less than
// the body's radius; the rims' faces are flat up to the top, so beside it the body keeps
// its whole radius off them.
double beside_offset_m(const SpokedObject& shape, const RobotProfile& profile) {
  return 0.5 * shape.width_m + std::max(clearance_m(shape, profile), profile.body_radius_m);
}

Pose2 beside(const Pose2& object, const SpokedObject& shape, double side_sign, const RobotProfile& profile) {
  const double axle_offset_m = beside_offset_m(shape, profile);
  const double along_m = profile.side_step_before_turn ? profile.side_step_m : 0.0;
  return compose(object, {along_m, side_sign * axle_offset_m, -side_sign * 0.5 * kPi});
}

// The rectangle the stances lie on, in the object's frame: |x| <= half_length_m,
// |y| <= half_width_m.
struct StanceRing {
  double half_length_m = 0.0;
  double half_width_m = 0.0;

  // Whether the segment a-b passes through the rectangle's inside, deeper than
  // kRingSlackM: a walk along its sides, or from a stance a little inside it as estimated,
  // stays clear.
  bool cuts(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
    // Liang-Barsky: the part of a + t (b - a), t in [0, 1], inside the shrunk rectangle.
    const Eigen::Vector2d d = b - a;
    const Eigen::Vector2d half(half_length_m - kRingSlackM, half_width_m - kRingSlackM);
    double enter = 0.0;
    double leave = 1.0;
    for (int axis = 0; axis < 2; ++axis) {
      for (const double side : {-1.0, 1.0}) {
        // Inside the half plane side * p[axis] <= half[axis].
        const double towards = side * d[axis];
        const double room = half[axis] - side * a[axis];
        if (std::abs(towards) < 1e-12) {
          if (room < 0.0) return false;
        } else if (towards > 0.0) {
          leave = std::min(leave, room / towards);
        } else {
          enter = std::max(enter, room / towards);
        }
      }
    }
    return leave - enter > 1e-9;
  }

  bool contains(const Eigen::Vector2d& p) const {
    return std::abs(p.x()) < half_length_m - kRingSlackM && std::abs(p.y()) < half_width_m - kRingSlackM;
  }

  // Counter-clockwise from (+, +).
  Eigen::Vector2d corner(int index) const {
    const int i = ((index % 4) + 4) % 4;
    return {(i == 0 || i == 3 ? 1.0 : -1.0) * half_length_m, (i < 2 ? 1.0 : -1.0) * half_width_m};
  }

  static constexpr double kRingSlackM = 0.02;
};

double path_length_m(const Eigen::Vector2d& from, const std::vector<Eigen::Vector2d>& through,
                     const Eigen::Vector2d& to) {
  double length_m = 0.0;
  Eigen::Vector2d at = from;
  for (const Eigen::Vector2d& point : through) {
    length_m += (point - at).norm();
    at = point;
  }
  return length_m + (to - at).norm();
}

bool path_clear(const StanceRing& ring, const Eigen::Vector2d& from, const std::vector<Eigen::Vector2d>& through,
                const Eigen::Vector2d& to) {
  Eigen::Vector2d at = from;
  for (const Eigen::Vector2d& point : through) {
    if (ring.cuts(at, point)) return false;
    at = point;
  }
  return !ring.cuts(at, to);
}

}  // namespace

Pose2 stance_pose(const Pose2& object, const SpokedObject& shape, const MoveDecision& decision, const Pose2& robot_base,
                  const RobotProfile& profile, const std::vector<FloorObstacle>& obstacles) {
  assert(decision.motion != ObjectMotion::reached && "a reached waypoint needs no stance");
  const double body_m = profile.body_radius_m + 0.05;
  if (decision.motion == ObjectMotion::straight) {
    const Pose2 push = behind(object, decision.distance_m, profile);
    if (disc_clear(push.position(), body_m, obstacles)) return push;
    // Behind it is taken: pull it from the other end, facing it, walking backwards.
    const Pose2 pull = behind(object, -decision.distance_m, profile);
    return disc_clear(pull.position(), body_m, obstacles) ? pull : push;
  }
  const Pose2 robot_o = relative(object, robot_base);
  // Turned from the end of its rolling line the robot stands at (a push's stance, forward or
  // backward), or from the side it stands on.
  const auto place = [&](bool robot_side) {
    if (!profile.side_step_before_turn) {
      const double end_sign = (robot_o.x_m <= 0.0) == robot_side ? 1.0 : -1.0;
      return behind(object, end_sign, profile);
    }
    const double side_sign = (robot_o.y_m >= 0.0) == robot_side ? 1.0 : -1.0;
    return beside(object, shape, side_sign, profile);
  };
  const Pose2 near = place(true);
  if (disc_clear(near.position(), body_m, obstacles)) return near;
  const Pose2 far = place(false);
  return disc_clear(far.position(), body_m, obstacles) ? far : near;
}

std::vector<Eigen::Vector2d> stance_approach(const Pose2& object, const SpokedObject& shape, const Pose2& robot_base,
                                             const Pose2& stance, const RobotProfile& profile) {
  const StanceRing ring{profile.stance_distance_m, beside_offset_m(shape, profile)};
  const Eigen::Vector2d from = relative(object, robot_base).position();
  const Eigen::Vector2d to = relative(object, stance).position();
  if (ring.contains(from) || !ring.cuts(from, to)) return {};
  // Round the rectangle through one corner, or two neighbouring ones either way round.
  std::vector<std::vector<Eigen::Vector2d>> candidates;
  for (int i = 0; i < 4; ++i) {
    candidates.push_back({ring.corner(i)});
    candidates.push_back({ring.corner(i), ring.corner(i + 1)});
    candidates.push_back({ring.corner(i), ring.corner(i - 1)});
  }
  const std::vector<Eigen::Vector2d>* best = nullptr;
  for (const std::vector<Eigen::Vector2d>& candidate : candidates) {
    if (!path_clear(ring, from, candidate, to)) continue;
    if (best == nullptr || path_length_m(from, candidate, to) < path_length_m(from, *best, to)) best = &candidate;
  }
  std::vector<Eigen::Vector2d> through_m;
  if (best == nullptr) return through_m;
  for (const Eigen::Vector2d& corner_o : *best) {
    through_m.push_back(compose(object, {corner_o.x(), corner_o.y(), 0.0}).position());
  }
  return through_m;
}

Pose2 grip_stance(const Pose2& object, const std::array<Eigen::Vector3d, 2>& grips_o, const RobotProfile& profile) {
  const double grips_x_m = 0.5 * (grips_o[0].x() + grips_o[1].x());
  const double centre_y_m = 0.5 * (grips_o[0].y() + grips_o[1].y());
  return compose(object, {grips_x_m - 0.6 * profile.reach_m, centre_y_m, 0.0});
}

}  // namespace vkloco::control
