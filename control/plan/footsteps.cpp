#include "vkloco/control/footsteps.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <string>

#include "vkloco/error.hpp"

namespace vkloco::control {
namespace {

// Slack on the limits for rounding in the poses' composition.
constexpr double kLimitSlack = 1e-9;

void require_positive(const RobotProfile& profile, const char* field, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw Error("robot profile '" + profile.name + "': " + field +
                " must be a positive number to plan footsteps, got " + std::to_string(value));
  }
}

Side other(Side side) { return side == Side::left ? Side::right : Side::left; }

// Equal steps over `amount`, each at most `per_step`.
int step_count(double amount, double per_step) {
  // The tolerance keeps an exact multiple (0.6 m in 0.2 m steps) from taking one more.
  return static_cast<int>(std::ceil(std::abs(amount) / per_step - 1e-9));
}

// Places the feet as the base moves: each step moves the base to a new pose and puts one
// foot at step_width / 2 beside it.
class FootPlacer {
 public:
  FootPlacer(const Pose2& base, const RobotProfile& profile, std::vector<Footstep>& steps)
      : base_(base), width_m_(profile.step_width_m), duration_s_(profile.step_duration_s), steps_(steps) {}

  const Pose2& base() const { return base_; }

  // Alternating gait (walking, turning): the next foot lands under `base`. At the plan's
  // start `lead` chooses which one goes first; later the feet strictly alternate.
  void alternate_to(const Pose2& base, Side lead) {
    if (steps_.empty()) next_ = lead;
    base_ = base;
    place(next_);
    next_ = other(next_);
    together_ = false;
  }

  // Side / back step: `lead` lands under `base`, the other foot closes beside it. Only
  // from the feet together with `lead` free to go (the plan's start, or after a pair led
  // by the same foot), so the feet still alternate.
  void step_and_close(const Pose2& base, Side lead) {
    assert(together_ && (steps_.empty() || next_ == lead));
    base_ = base;
    place(lead);
    place(other(lead));
    next_ = lead;
  }

  // Brings the trailing foot beside the leading one.
  void close() {
    if (together_) return;
    place(next_);
    next_ = other(next_);
    together_ = true;
  }

 private:
  void place(Side side) { steps_.push_back({side, foot_pose(base_, side, width_m_), duration_s_}); }

  Pose2 base_;
  double width_m_;
  double duration_s_;
  std::vector<Footstep>& steps_;
  Side next_ = Side::left;
  bool together_ = true;
};

// Turning on the spot swings each foot about the base: the landing foot comes
// step_width / 2 * sin(turn) behind (or ahead of) the stance foot and
// step_width / 2 * (1 - cos(turn)) closer to it, both within the limits too.
double spot_turn_per_step_rad(const StepLimits& limits) {
  const double half_width_m = 0.5 * limits.width_m;
  const double along_rad = std::asin(std::min(1.0, std::min(limits.backward_m, limits.forward_m) / half_width_m));
  const double inward_rad = std::acos(std::max(-1.0, 1.0 - limits.inward_m / half_width_m));
  return std::min({limits.turn_rad, along_rad, inward_rad});
}

void turn_on_the_spot(FootPlacer& placer, double yaw_rad, const StepLimits& limits) {
  const Pose2 start = placer.base();
  const double turn_rad = wrap_angle(yaw_rad - start.yaw_rad);
  const int count = step_count(turn_rad, spot_turn_per_step_rad(limits));
  const Side lead = turn_rad >= 0.0 ? Side::left : Side::right;
  for (int i = 1; i <= count; ++i) {
    placer.alternate_to(compose(start, {0.0, 0.0, turn_rad * i / count}), lead);
  }
}

void walk_straight(FootPlacer& placer, double distance_m, const StepLimits& limits) {
  const Pose2 start = placer.base();
  const int count = step_count(distance_m, limits.forward_m);
  for (int i = 1; i <= count; ++i) placer.alternate_to(compose(start, {distance_m * i / count, 0.0, 0.0}), Side::left);
}

// A point this little off the heading is walked to without turning first, each step
// drifting sideways by its share: a turn of a fraction of a degree would take a step in
// place (and a plan made again at every estimate would never get past it).
constexpr double kWalkWithoutTurningRad = 3.0 * std::numbers::pi / 180.0;

// Turns to face `point` and walks straight to it.
void walk_to(FootPlacer& placer, const Eigen::Vector2d& point, const StepLimits& limits,
             const FootstepOptions& options) {
  const Pose2 start = placer.base();
  const Eigen::Vector2d offset = point - start.position();
  const double distance_m = offset.norm();
  if (distance_m <= options.position_tolerance_m) return;
  const double heading_rad = std::atan2(offset.y(), offset.x());
  if (std::abs(wrap_angle(heading_rad - start.yaw_rad)) <= kWalkWithoutTurningRad) {
    const Pose2 point_b = relative(start, {point.x(), point.y(), start.yaw_rad});
    const int count = step_count(distance_m, limits.forward_m);
    for (int i = 1; i <= count; ++i) {
      placer.alternate_to(compose(start, {point_b.x_m * i / count, point_b.y_m * i / count, 0.0}), Side::left);
    }
    return;
  }
  turn_on_the_spot(placer, heading_rad, limits);
  walk_straight(placer, distance_m, limits);
}

// Side and back (or short forward) steps to `offset`, given in the base's frame.
void shuffle(FootPlacer& placer, const Eigen::Vector2d& offset, const StepLimits& limits) {
  const Pose2 start = placer.base();
  const double along_limit_m = offset.x() >= 0.0 ? limits.forward_m : limits.backward_m;
  const int count = std::max(step_count(offset.x(), along_limit_m), step_count(offset.y(), limits.outward_m));
  const Side lead = offset.y() >= 0.0 ? Side::left : Side::right;
  for (int i = 1; i <= count; ++i) {
    const Eigen::Vector2d at = offset * (static_cast<double>(i) / count);
    placer.step_and_close(compose(start, {at.x(), at.y(), 0.0}), lead);
  }
}

}  // namespace

StepLimits step_limits(const RobotProfile& profile) {
  require_positive(profile, "step_length_m", profile.step_length_m);
  require_positive(profile, "step_width_m", profile.step_width_m);
  require_positive(profile, "step_turn_rad", profile.step_turn_rad);
  require_positive(profile, "step_duration_s", profile.step_duration_s);
  require_positive(profile, "foot_width_m", profile.foot_width_m);
  if (profile.foot_width_m >= profile.step_width_m) {
    throw Error("robot profile '" + profile.name + "': foot_width_m (" + std::to_string(profile.foot_width_m) +
                ") must be below step_width_m (" + std::to_string(profile.step_width_m) +
                ") for the feet to stand side by side");
  }
  StepLimits limits;
  limits.forward_m = profile.step_length_m;
  limits.backward_m = 0.5 * profile.step_length_m;
  limits.outward_m = 0.5 * profile.step_length_m;
  limits.inward_m = 0.5 * (profile.step_width_m - profile.foot_width_m);
  limits.turn_rad = profile.step_turn_rad;
  limits.width_m = profile.step_width_m;
  return limits;
}

Pose2 foot_pose(const Pose2& base, Side side, double step_width_m) {
  return compose(base, {0.0, (side == Side::left ? 0.5 : -0.5) * step_width_m, 0.0});
}

std::vector<Footstep> plan_footsteps(const Pose2& base, const Pose2& goal, const RobotProfile& profile,
                                     const FootstepOptions& options) {
  const StepLimits limits = step_limits(profile);
  const Pose2 goal_b = relative(base, goal);
  const double distance_m = std::hypot(goal_b.x_m, goal_b.y_m);
  std::vector<Footstep> steps;
  if (distance_m <= options.position_tolerance_m && std::abs(goal_b.yaw_rad) <= options.angle_tolerance_rad) {
    return steps;
  }
  FootPlacer placer(base, profile, steps);
  if (distance_m < options.short_move_m) {
    if (distance_m > options.position_tolerance_m) shuffle(placer, goal_b.position(), limits);
  } else {
    walk_to(placer, goal.position(), limits, options);
  }
  turn_on_the_spot(placer, goal.yaw_rad, limits);
  placer.close();
  return steps;
}

std::vector<Footstep> plan_footsteps(const Pose2& base, const std::vector<Eigen::Vector2d>& through_m,
                                     const Pose2& goal, const RobotProfile& profile, const FootstepOptions& options) {
  if (through_m.empty()) return plan_footsteps(base, goal, profile, options);
  const StepLimits limits = step_limits(profile);
  std::vector<Footstep> steps;
  FootPlacer placer(base, profile, steps);
  for (const Eigen::Vector2d& point : through_m) walk_to(placer, point, limits, options);
  walk_to(placer, goal.position(), limits, options);
  turn_on_the_spot(placer, goal.yaw_rad, limits);
  placer.close();
  return steps;
}

Pose2 step_in_stance_frame(const Footstep& stance, const Footstep& landing) {
  Pose2 step = relative(stance.foot, landing.foot);
  if (landing.side == Side::right) {
    step.y_m = -step.y_m;
    step.yaw_rad = -step.yaw_rad;
  }
  return step;
}

bool step_within_limits(const Footstep& stance, const Footstep& landing, const StepLimits& limits) {
  const Pose2 step = step_in_stance_frame(stance, landing);
  return landing.side != stance.side && step.x_m <= limits.forward_m + kLimitSlack &&
         -step.x_m <= limits.backward_m + kLimitSlack && step.y_m <= limits.width_m + limits.outward_m + kLimitSlack &&
         step.y_m >= limits.width_m - limits.inward_m - kLimitSlack &&
         std::abs(step.yaw_rad) <= limits.turn_rad + kLimitSlack;
}

}  // namespace vkloco::control
