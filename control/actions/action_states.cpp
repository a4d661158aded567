// The task templates as FSM states (vkloco/control/actions.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "vkloco/control/actions.hpp"
#include "vkloco/control/footsteps.hpp"
#include "vkloco/control/stance.hpp"
#include "vkloco/error.hpp"

namespace vkloco::control {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegToRad = kPi / 180.0;

bool estimates_good(const Estimates& e) {
  return e.localization == Quality::good && e.object_quality == Quality::good;
}

bool holding(const RobotFeedback& feedback) { return feedback.holding[0] && feedback.holding[1]; }

void stop_walking(Command& command) {
  command.replan = true;
  command.footsteps.clear();
}

void hold_still(Command& command) {
  command.object_speed_mps = 0.0;
  command.object_yaw_rate_radps = 0.0;
}

double number(const nlohmann::json& config, const char* key, double fallback) {
  return config.contains(key) ? config.at(key).get<double>() : fallback;
}

// How far the object has moved since `start`: along the start's heading for a straight
// motion, its turn for the others (signed as the motion's amounts).
double motion_progress(const Pose2& start, const Pose2& object, bool straight) {
  if (!straight) return wrap_angle(object.yaw_rad - start.yaw_rad);
  return (object.position() - start.position()).dot(Eigen::Vector2d(std::cos(start.yaw_rad), std::sin(start.yaw_rad)));
}

// `object` turned by angle_rad about the point pivot_o of its own frame.
Pose2 turned_about(const Pose2& object, const Eigen::Vector2d& pivot_o, double angle_rad) {
  const Pose2 pivot = compose(object, {pivot_o.x(), pivot_o.y(), 0.0});
  return compose(Pose2{pivot.x_m, pivot.y_m, wrap_angle(pivot.yaw_rad + angle_rad)}, {-pivot_o.x(), -pivot_o.y(), 0.0});
}

// A state that counts the time since its start.
class TimedState : public State {
 public:
  using State::State;
  void start(Tick& tick) override { start_s_ = tick.time_s; }

 protected:
  double elapsed_s(const Tick& tick) const { return tick.time_s - start_s_; }

 private:
  double start_s_ = 0.0;
};

// Stands still until the object and the localization have been good for a few ticks. When
// the object stays out of sight (the robot turned away from it to walk round it) and the
// robot knows where it stands, it turns on the spot to face where the object was last
// estimated: the head camera looks where the base faces.
class LookAtObject : public TimedState {
 public:
  LookAtObject(const std::string& name, const nlohmann::json& config, ActionContext& context)
      : TimedState(name, config),
        context_(context),
        ticks_needed_(config.value("good_ticks", 3)),
        timeout_s_(number(config, "timeout_s", 20.0)),
        turn_after_s_(number(config, "turn_after_s", 1.0)),
        facing_rad_(number(config, "facing_deg", 20.0) * kDegToRad) {}

  void start(Tick& tick) override {
    TimedState::start(tick);
    good_ticks_ = 0;
    stop_walking(tick.command);
    hold_still(tick.command);
  }

  bool run(Tick& tick) override {
    good_ticks_ = estimates_good(tick.estimates) ? good_ticks_ + 1 : 0;
    if (good_ticks_ >= ticks_needed_) {
      set_output("Ready");
      return true;
    }
    if (elapsed_s(tick) > timeout_s_) {
      set_output("Timeout");
      return true;
    }
    if (elapsed_s(tick) >= turn_after_s_ && tick.feedback.steps_left == 0) face_the_object(tick);
    return false;
  }

 private:
  void face_the_object(Tick& tick) const {
    const Estimates& e = tick.estimates;
    const bool holding_any = tick.feedback.holding[0] || tick.feedback.holding[1];
    if (e.localization == Quality::lost || e.object_quality == Quality::good || holding_any) return;
    const Eigen::Vector2d to_object = e.object.position() - e.base.position();
    const double bearing_rad = std::atan2(to_object.y(), to_object.x());
    if (std::abs(wrap_angle(bearing_rad - e.base.yaw_rad)) <= facing_rad_) return;
    tick.command.replan = true;
    tick.command.footsteps = plan_footsteps(e.base, Pose2{e.base.x_m, e.base.y_m, bearing_rad}, context_.profile);
  }

  ActionContext& context_;
  int ticks_needed_;
  double timeout_s_;
  double turn_after_s_;
  double facing_rad_;
  int good_ticks_ = 0;
};

// Walks the base to a goal, re-planning the footsteps from each new estimate.
class GoalWalk : public TimedState {
 public:
  GoalWalk(const std::string& name, const nlohmann::json& config, ActionContext& context)
      : TimedState(name, config),
        context_(context),
        replan_shift_m_(number(config, "replan_shift_m", 0.03)),
        replan_shift_rad_(number(config, "replan_shift_deg", 3.0) * kDegToRad),
        position_tolerance_m_(number(config, "position_tolerance_m", 0.04)),
        angle_tolerance_rad_(number(config, "angle_tolerance_deg", 4.0) * kDegToRad),
        timeout_s_(number(config, "timeout_s", 90.0)) {}

  void start(Tick& tick) override {
    TimedState::start(tick);
    planned_goal_.reset();
    for (const char* column : {"walk_goal_x_m", "walk_goal_y_m", "walk_goal_yaw_deg"}) tick.log.add_number(column);
  }

  bool run(Tick& tick) override {
    if (!usable(tick.estimates)) {
      stop_walking(tick.command);
      ++context_.counts.stops_on_lost;
      set_output("Lost");
      return true;
    }
    const Pose2 goal = goal_pose(tick.estimates);
    tick.log.set("walk_goal_x_m", goal.x_m);
    tick.log.set("walk_goal_y_m", goal.y_m);
    tick.log.set("walk_goal_yaw_deg", goal.yaw_rad / kDegToRad);
    const Pose2 off = relative(tick.estimates.base, goal);
    const bool there = std::hypot(off.x_m, off.y_m) <= position_tolerance_m_ &&
                       std::abs(off.yaw_rad) <= angle_tolerance_rad_;
    if (there && tick.feedback.steps_left == 0) {
      set_output("Arrived");
      return true;
    }
    if (elapsed_s(tick) > timeout_s_) {
      stop_walking(tick.command);
      set_output("Stuck");
      return true;
    }
    // The plan is made again when the goal has moved (the object's estimate changed), or
    // when the robot stands short of it; not at every estimate, whose noise and the head's
    // sway would restart the plan's first steps again and again.
    const bool goal_moved = !planned_goal_ || std::hypot(goal.x_m - planned_goal_->x_m, goal.y_m - planned_goal_->y_m) >
                                                      replan_shift_m_ ||
                            std::abs(wrap_angle(goal.yaw_rad - planned_goal_->yaw_rad)) > replan_shift_rad_;
    if (goal_moved || tick.feedback.steps_left == 0) {
      tick.command.replan = true;
      const std::vector<Eigen::Vector2d> route = around_obstacles(tick.estimates.base, via(tick.estimates, goal), goal);
      tick.command.footsteps = plan_footsteps(tick.estimates.base, route, goal, context_.profile);
      planned_goal_ = goal;
    }
    return false;
  }

 protected:
  // The walk's legs through `through` to the goal, each one that would bring the body
  // within its radius of an obstacle (the goal machine's footprint included: the robot
  // never walks into it) passed round the obstacle's corners (obstacles.hpp).
  std::vector<Eigen::Vector2d> around_obstacles(const Pose2& base, std::vector<Eigen::Vector2d> through,
                                                const Pose2& goal) const {
    if (context_.obstacles.empty()) return through;
    std::vector<FloorObstacle> solid = context_.obstacles;
    for (FloorObstacle& o : solid) o.goal_machine = false;
    through.push_back(goal.position());
    std::vector<Eigen::Vector2d> route;
    Eigen::Vector2d at = base.position();
    for (std::size_t i = 0; i < through.size(); ++i) {
      const std::vector<Eigen::Vector2d> detour = detour_points(at, through[i], context_.profile.body_radius_m, solid);
      route.insert(route.end(), detour.begin(), detour.end());
      if (i + 1 < through.size()) route.push_back(through[i]);
      at = through[i];
    }
    return route;
  }

  virtual bool usable(const Estimates& e) const = 0;
  virtual Pose2 goal_pose(const Estimates& e) const = 0;
  // Points to walk through on the way (round the object).
  virtual std::vector<Eigen::Vector2d> via(const Estimates&, const Pose2&) const { return {}; }
  ActionContext& context_;

 private:
  double replan_shift_m_;
  double replan_shift_rad_;
  double position_tolerance_m_;
  double angle_tolerance_rad_;
  double timeout_s_;
  std::optional<Pose2> planned_goal_;
};

std::optional<Pose2> configured_goal(const nlohmann::json& config) {
  if (!config.contains("goal")) return std::nullopt;
  const nlohmann::json& goal = config.at("goal");
  return Pose2{goal.at("x_m").get<double>(), goal.at("y_m").get<double>(), goal.at("yaw_deg").get<double>() * kDegToRad};
}

// Walk: free hands, to a pose in the map ("goal": {"x_m", "y_m", "yaw_deg"}), or without
// one to the current operator action's.
class Walk : public GoalWalk {
 public:
  Walk(const std::string& name, const nlohmann::json& config, ActionContext& context)
      : GoalWalk(name, config, context), configured_(configured_goal(config)) {}
  void start(Tick& tick) override {
    GoalWalk::start(tick);
    if (configured_) {
      goal_ = *configured_;
    } else if (context_.action && context_.action->kind == ActionKind::walk) {
      goal_ = context_.action->target;
    } else {
      throw Error("Walk state " + name() + ": no \"goal\" in its configuration and no operator Walk action to take it from");
    }
    ++context_.counts.started["Walk"];
  }

 protected:
  // Walks go on, never start, on the odometry alone (a degraded localization).
  bool usable(const Estimates& e) const override { return e.localization != Quality::lost; }
  Pose2 goal_pose(const Estimates&) const override { return goal_; }

 private:
  std::optional<Pose2> configured_;
  Pose2 goal_;
};

// WalkRelative: to the stance for the decided motion of the object (stance.hpp). The stance
// is chosen once, at the start, and then kept in the object's frame: a robot near the
// object's axis would otherwise flip from one side to the other with the estimates' noise.
class WalkRelative : public GoalWalk {
 public:
  using GoalWalk::GoalWalk;
  void start(Tick& tick) override {
    GoalWalk::start(tick);
    const Estimates& e = tick.estimates;
    const Pose2 stance = context_.grips_o ? grip_stance(e.object, *context_.grips_o, context_.profile)
                                          : stance_pose(e.object, context_.object, context_.decision, e.base, context_.profile,
                                                        context_.obstacles);
    stance_o_ = relative(e.object, stance);
    object_ = e.object;
    ++context_.counts.started["WalkRelative"];
  }

  // Walking round the object to a stance beside or behind it, the head camera (fixed to
  // the base's heading) sees it at the edge of its view or not at all, and the tracker
  // calls it degraded or lost; but nobody holds it, and it stands where it was left. The
  // walk goes on towards the stance as the last good estimate placed it, and stops only
  // when the robot no longer knows where it stands itself. The action after it (the
  // grasp) starts only on a good estimate.
  bool run(Tick& tick) override {
    if (tick.estimates.object_quality == Quality::good) object_ = tick.estimates.object;
    return GoalWalk::run(tick);
  }

 protected:
  bool usable(const Estimates& e) const override { return e.localization != Quality::lost; }
  Pose2 goal_pose(const Estimates&) const override { return compose(object_, stance_o_); }
  std::vector<Eigen::Vector2d> via(const Estimates& e, const Pose2& goal) const override {
    if (context_.grips_o) return {};  // behind the grips: the mission's start is there already
    std::vector<Eigen::Vector2d> corners = stance_approach(object_, context_.object, e.base, goal, context_.profile);
    for (Eigen::Vector2d& corner : corners) corner = clear_of_obstacles(corner);
    std::erase_if(corners, [](const Eigen::Vector2d& c) { return !c.allFinite(); });
    return corners;
  }

 private:
  // A corner of the way round the object that an obstacle takes (a pillar beside the
  // object) moves out, away from the object, until the body clears it, by up to a metre;
  // beyond that it is left out (NaN), and the leg past it goes round the obstacle.
  Eigen::Vector2d clear_of_obstacles(const Eigen::Vector2d& corner) const {
    const double body_m = context_.profile.body_radius_m;
    const Eigen::Vector2d out = corner - object_.position();
    if (out.norm() <= 0.0) return corner;
    for (double moved_m = 0.0; moved_m <= 1.0 + 1e-9; moved_m += 0.1) {
      const Eigen::Vector2d moved = corner + moved_m * out.normalized();
      if (disc_clear(moved, body_m, context_.obstacles)) return moved;
    }
    return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  }

 private:
  Pose2 stance_o_;
  Pose2 object_;  // the last good estimate
};

class GraspObject : public TimedState {
 public:
  GraspObject(const std::string& name, const nlohmann::json& config, ActionContext& context)
      : TimedState(name, config), context_(context) {}

  void start(Tick& tick) override {
    TimedState::start(tick);
    ++context_.counts.started["GraspObject"];
    hold_still(tick.command);
  }

  bool run(Tick& tick) override {
    if (!closing_) {
      if (!estimates_good(tick.estimates)) return stop_on_loss();
      const GraspTargets targets =
          context_.grips_o
              ? plan_grip_grasp(*context_.grips_o, tick.estimates.map_T_object, tick.estimates.base, context_.profile)
              : plan_grasp(context_.object, tick.estimates.map_T_object, tick.estimates.base, context_.profile);
      if (!targets.within_reach()) {
        set_output("OutOfReach");
        return true;
      }
      tick.command.close_hands = true;
      tick.command.grasp_points_o = targets.points_o();
      closing_ = true;
      return false;
    }
    if (holding(tick.feedback) && elapsed_s(tick) >= 0.5 * context_.profile.regrasp_time_s) {
      if (!estimates_good(tick.estimates)) return stop_on_loss();
      context_.hold_offset = relative(tick.estimates.object, tick.estimates.base);
      context_.counts.regrasps += context_.counts.grasps > 0 ? 1 : 0;
      ++context_.counts.grasps;
      set_output("Grasped");
      return true;
    }
    if (elapsed_s(tick) > 1.5 * context_.profile.regrasp_time_s) {
      tick.command.close_hands = false;
      set_output("Missed");
      return true;
    }
    return false;
  }

  void teardown(Tick&) override { closing_ = false; }

 private:
  bool stop_on_loss() {
    ++context_.counts.stops_on_lost;
    set_output("Lost");
    return true;
  }

  ActionContext& context_;
  bool closing_ = false;
};

// Opens the hands and waits for them to be off. With "give_up_motion" (after a blocked
// motion) the operator's motion under way is not continued.
class ReleaseObject : public TimedState {
 public:
  ReleaseObject(const std::string& name, const nlohmann::json& config, ActionContext& context)
      : TimedState(name, config), context_(context), give_up_motion_(config.value("give_up_motion", false)) {}

  void start(Tick& tick) override {
    TimedState::start(tick);
    ++context_.counts.started["ReleaseObject"];
    if (give_up_motion_) context_.operator_motion.reset();
    hold_still(tick.command);
    stop_walking(tick.command);
    tick.command.close_hands = false;
  }

  bool run(Tick& tick) override {
    if (!tick.feedback.holding[0] && !tick.feedback.holding[1] &&
        elapsed_s(tick) >= 0.5 * context_.profile.regrasp_time_s) {
      set_output("Released");
      return true;
    }
    return false;
  }

 private:
  ActionContext& context_;
  bool give_up_motion_;
};

// MoveObject's choice for the current waypoint (move_decision.hpp): outputs the motion's
// name, "Reached" when the waypoint is (the next one becomes current) or "Done" after the
// last one.
class MoveObjectDecision : public State {
 public:
  MoveObjectDecision(const std::string& name, const nlohmann::json& config, ActionContext& context)
      : State(name, config), context_(context) {}

  bool run(Tick& tick) override {
    if (context_.waypoint >= context_.waypoints.size()) {
      set_output("Done");
      return true;
    }
    if (!estimates_good(tick.estimates)) {
      set_output("Lost");
      return true;
    }
    insert_detour(tick.estimates.object);
    const MoveTarget& target = context_.waypoints[context_.waypoint].target;
    context_.decision = decide_object_motion(tick.estimates.object, target, context_.previous_motion, context_.thresholds);
    if (push_blocked(tick.estimates)) context_.decision = instead_of_blocked_push(tick.estimates.object, target);
    if (context_.decision.motion == ObjectMotion::reached) {
      ++context_.waypoint;
      // The push that reached it goes on through it; any other motion leaves the object at rest.
      context_.previous_motion = context_.previous_motion == ObjectMotion::straight
                                     ? std::optional<ObjectMotion>(ObjectMotion::straight)
                                     : std::nullopt;
      set_output(context_.waypoint >= context_.waypoints.size() ? "Done" : "Reached");
      return true;
    }
    context_.previous_motion = context_.decision.motion;
    set_output(std::string(to_string(context_.decision.motion)));
    return true;
  }

 private:
  // A push back to an intermediate waypoint the object rolled just past (within twice the
  // reach threshold), towards the next one, whose stance is taken by an obstacle (pushing it
  // back would need the robot between it and the machine), is not made.
  bool push_blocked(const Estimates& e) const {
    if (context_.decision.motion != ObjectMotion::straight || context_.grips_o) return false;
    if (context_.waypoint + 1 >= context_.waypoints.size()) return false;  // the last one must be reached
    const Eigen::Vector2d at = context_.waypoints[context_.waypoint].target.pose.position();
    const Eigen::Vector2d next = context_.waypoints[context_.waypoint + 1].target.pose.position();
    const Eigen::Vector2d past = e.object.position() - at;
    if ((next - at).dot(past) <= 0.0 || past.norm() > 2.0 * context_.thresholds.same_distance_m) return false;
    const Pose2 stance = stance_pose(e.object, context_.object, context_.decision, e.base, context_.profile);
    return !disc_clear(stance.position(), context_.profile.body_radius_m + 0.05, context_.obstacles);
  }

  // Instead: the waypoint's alignment, when it asks for one the object lacks, from a turn
  // stance that is clear; otherwise the waypoint counts as passed, the next one being
  // further along.
  MoveDecision instead_of_blocked_push(const Pose2& object, const MoveTarget& target) const {
    const MoveErrors errors = move_errors(object, target, context_.thresholds.align_modulo_pi);
    MoveDecision decision{.motion = ObjectMotion::reached, .errors = errors};
    if (target.align_required && std::abs(errors.align_rad) > target.tolerance_rad) {
      decision.motion = ObjectMotion::turn_align;
      decision.angle_rad = errors.align_rad;
    }
    return decision;
  }

  // An obstacle between the object and its waypoint (a pillar: the goal machine's slot is
  // where it goes) is passed by a detour: waypoints at its corners, passed through, inserted
  // before the current one. The clearance is the wider of the object's half width and the
  // robot's body, which walks behind it, and 15 cm.
  void insert_detour(const Pose2& object) {
    auto& waypoints = context_.waypoints;
    if (context_.obstacles.empty() || waypoints[context_.waypoint].name == kDetour) return;
    const Pose2& goal = waypoints[context_.waypoint].target.pose;
    const double clearance_m = std::max(0.5 * context_.object.width_m, context_.profile.body_radius_m) + 0.15;
    const std::vector<Eigen::Vector2d> through =
        detour_points(object.position(), goal.position(), clearance_m, context_.obstacles);
    if (through.empty()) return;
    std::vector<NamedTarget> detours;
    for (std::size_t i = 0; i < through.size(); ++i) {
      const Eigen::Vector2d onwards = (i + 1 < through.size() ? through[i + 1] : goal.position()) - through[i];
      detours.push_back({.name = kDetour,
                         .target = {.pose = {through[i].x(), through[i].y(), std::atan2(onwards.y(), onwards.x())},
                                    .tolerance_m = context_.thresholds.same_distance_m,
                                    .align_required = false}});
    }
    waypoints.insert(waypoints.begin() + static_cast<std::ptrdiff_t>(context_.waypoint), detours.begin(), detours.end());
    context_.previous_motion.reset();
  }

  static constexpr const char* kDetour = "detour";
  ActionContext& context_;
};

// StraightObject / TurnObjectFacing / TurnObjectAlign, as decided: one grasp's push or turn
// at most, the arms' speed ramped down near the end, the base following the object at the
// offset it had when the hands closed; done when the object has settled.
class MoveObject : public TimedState {
 public:
  MoveObject(const std::string& name, const nlohmann::json& config, ActionContext& context)
      : TimedState(name, config),
        context_(context),
        braking_mps2_(number(config, "braking_mps2", 0.15)),
        braking_radps2_(number(config, "braking_radps2", 0.15)),
        tolerance_m_(number(config, "tolerance_m", 0.005)),
        tolerance_rad_(number(config, "tolerance_deg", 0.3) * kDegToRad),
        settle_s_(number(config, "settle_s", 1.0)),
        follow_tolerance_m_(number(config, "follow_tolerance_m", 0.03)),
        stall_s_(number(config, "stall_s", 3.0)),
        steer_lookahead_m_(number(config, "steer_lookahead_m", 0.5)),
        steer_gain_per_s_(number(config, "steer_gain_per_s", 1.0)),
        steer_rate_max_radps_(number(config, "steer_rate_max_degps", 3.0) * kDegToRad) {}

  void start(Tick& tick) override {
    TimedState::start(tick);
    const MoveDecision& d = context_.decision;
    straight_ = d.motion == ObjectMotion::straight;
    line_ = steering_line(tick.estimates.object);
    // One grasp on a rolling rim carries the object a push or a turn at most (the hands go
    // round with the rim); hands on grips go along with the object as far as it must.
    const bool gripped = context_.grips_o.has_value();
    const double push_m = gripped ? std::abs(d.distance_m) : context_.profile.push_length_m;
    const double turn_rad = gripped ? std::abs(d.angle_rad) : context_.profile.turn_per_grasp_rad;
    target_ = straight_ ? std::clamp(d.distance_m, -push_m, push_m) : std::clamp(d.angle_rad, -turn_rad, turn_rad);
    start_object_ = tick.estimates.object;
    settling_since_s_.reset();
    planned_ = false;
    stall_progress_ = 0.0;
    stall_since_s_ = tick.time_s;
    context_.moving = to_string(d.motion);
    ++context_.counts.started[context_.moving];
    tick.log.add_number("move_target");
    tick.log.add_number("move_progress");
  }

  bool run(Tick& tick) override {
    Command& command = tick.command;
    if (!estimates_good(tick.estimates)) {
      hold_still(command);
      stop_walking(command);
      ++context_.counts.stops_on_lost;
      set_output("Lost");
      return true;
    }
    if (!holding(tick.feedback)) {
      hold_still(command);
      stop_walking(command);
      set_output("Slipped");
      return true;
    }
    const Pose2& object = tick.estimates.object;
    progress_ = motion_progress(start_object_, object, straight_);
    tick.log.set("move_target", target_);
    tick.log.set("move_progress", progress_);
    // The object not following the arms (blocked by a machine, wedged): stop pushing. Its
    // progress counts only when it goes further towards the target than it has been, by
    // more than the estimates' noise: noise alone went back and forth by a centimetre and
    // kept a bobbin against the chock pushed for ten minutes.
    const double towards = (target_ >= 0.0 ? 1.0 : -1.0) * progress_;
    if (towards > stall_progress_ + (straight_ ? 0.01 : 0.5 * kDegToRad)) {
      stall_progress_ = towards;
      stall_since_s_ = tick.time_s;
    } else if (!settling_since_s_ && tick.time_s - stall_since_s_ > stall_s_) {
      hold_still(command);
      stop_walking(command);
      set_output("Stalled");
      return true;
    }
    const double remaining = target_ - progress_;
    const double direction = target_ >= 0.0 ? 1.0 : -1.0;
    const bool done = direction * remaining <= (straight_ ? tolerance_m_ : tolerance_rad_);
    if (done && !settling_since_s_) settling_since_s_ = tick.time_s;
    if (settling_since_s_) {
      hold_still(command);
      if (tick.time_s - *settling_since_s_ >= settle_s_) {
        set_output("Done");
        return true;
      }
    } else if (straight_) {
      command.object_speed_mps =
          direction * std::min(context_.profile.object_speed_mps, std::sqrt(2.0 * braking_mps2_ * std::abs(remaining)));
      command.object_yaw_rate_radps = steering_radps(object, direction);
    } else {
      command.object_speed_mps = 0.0;
      command.object_yaw_rate_radps =
          direction * std::min(context_.profile.object_turn_rate_radps, std::sqrt(2.0 * braking_radps2_ * std::abs(remaining)));
    }
    follow(tick, remaining);
    return false;
  }

  void teardown(Tick& tick) override {
    hold_still(tick.command);
    context_.moving.clear();
  }

 private:
  // The line a straight push keeps the object on, through the point the object turns about
  // (steering_radps): for a waypoint whose heading it must take (a machine's slot) and that
  // it nearly has, the waypoint's own line; otherwise the line through the waypoint (for an
  // operator's push, through the start) along the heading at the start.
  Pose2 steering_line(const Pose2& object) const {
    if (context_.waypoint >= context_.waypoints.size()) return at_pivot(object);
    const MoveTarget& target = context_.waypoints[context_.waypoint].target;
    const MoveErrors errors = move_errors(object, target, context_.thresholds.align_modulo_pi);
    const Pose2 through = at_pivot(target.pose);
    if (target.align_required && std::abs(errors.align_rad) <= context_.thresholds.same_angle_rad) {
      return {through.x_m, through.y_m, wrap_angle(object.yaw_rad + errors.align_rad)};
    }
    return {through.x_m, through.y_m, object.yaw_rad};
  }

  Pose2 at_pivot(const Pose2& object) const {
    return compose(object, {context_.turn_pivot_o.x(), context_.turn_pivot_o.y(), 0.0});
  }

  // A push drifts off its line (the floor, a worn rim, the arms' yaw spring): the arms steer
  // it back as a wheel is steered (Stanley's law), towards the line at a slope that fades
  // over steer_lookahead_m, the turn rate limited. In the direction of motion, so a
  // backward push steers the other way round. Measured at the point the object turns
  // about (a bobbin's centre, a wheelbarrow's wheel): a wheelbarrow steered by its origin,
  // behind the wheel, would swing its tail the wrong way, as a car steered by its rear.
  double steering_radps(const Pose2& object, double direction) const {
    const double line_yaw_rad = direction > 0.0 ? line_.yaw_rad : wrap_angle(line_.yaw_rad + kPi);
    const double motion_yaw_rad = direction > 0.0 ? object.yaw_rad : wrap_angle(object.yaw_rad + kPi);
    const Pose2 object_l = relative(Pose2{line_.x_m, line_.y_m, line_yaw_rad}, at_pivot(object));
    const double wanted_rad = line_yaw_rad - std::atan(object_l.y_m / steer_lookahead_m_);
    const double rate = steer_gain_per_s_ * wrap_angle(wanted_rad - motion_yaw_rad);
    return std::clamp(rate, -steer_rate_max_radps_, steer_rate_max_radps_);
  }

  // Slows the steps that carry the base (a foot that moves, not one closing where it
  // stands) to share `motion_s` between them.
  void pace(std::vector<Footstep>& steps, const Pose2& base, double motion_s) const {
    std::array<Pose2, 2> feet{foot_pose(base, Side::left, context_.profile.step_width_m),
                              foot_pose(base, Side::right, context_.profile.step_width_m)};
    std::vector<Footstep*> carrying;
    for (Footstep& step : steps) {
      Pose2& before = feet[step.side == Side::left ? 0 : 1];
      const Pose2 move = relative(before, step.foot);
      if (std::hypot(move.x_m, move.y_m) > 0.01 || std::abs(move.yaw_rad) > 1.0 * kDegToRad) carrying.push_back(&step);
      before = step.foot;
    }
    for (Footstep* step : carrying) {
      step->duration_s = std::max(step->duration_s, motion_s / double(carrying.size()));
    }
  }

  // The base keeps the offset it had from the object when the hands closed, or they lose
  // their grip (a few cm of reach to spare). It walks to where the object will be at the
  // motion's end, its steps slowed to last as long as the motion: in step with the
  // object. When that walk is over and the base is more than follow_tolerance_m off (the
  // object rolled more than planned), it is planned again from the estimates.
  void follow(Tick& tick, double remaining) {
    const Pose2& object = tick.estimates.object;
    const Pose2 wanted = compose(object, context_.hold_offset);
    const bool off = std::hypot(wanted.x_m - tick.estimates.base.x_m, wanted.y_m - tick.estimates.base.y_m) >
                     follow_tolerance_m_;
    // A plan made while a step is under way would start again from the feet assumed side
    // by side, and small corrections become turns on the spot: the plan in progress is let
    // run to its end first.
    if (planned_ && (!off || tick.feedback.steps_left > 0)) return;
    const Pose2 end_object =
        straight_ ? Pose2{object.x_m + remaining * std::cos(object.yaw_rad), object.y_m + remaining * std::sin(object.yaw_rad),
                          object.yaw_rad}
                  : turned_about(object, context_.turn_pivot_o, remaining);
    // Hands on grips stay there only if the robot keeps facing them: it side-steps round a
    // turning wheelbarrow instead of turning to walk (the grips would leave its reach). A
    // pull (the object moving towards the robot) is followed walking backwards, facing it.
    FootstepOptions options;
    const bool pulling = straight_ && relative(object, tick.estimates.base).x_m * remaining > 0.0;
    if (context_.grips_o || pulling) options.short_move_m = 2.0;
    std::vector<Footstep> steps =
        plan_footsteps(tick.estimates.base, compose(end_object, context_.hold_offset), context_.profile, options);
    // The object's motion lasts about remaining / speed, plus the ramp down at its end.
    const double speed = straight_ ? context_.profile.object_speed_mps : context_.profile.object_turn_rate_radps;
    const double braking = straight_ ? braking_mps2_ : braking_radps2_;
    const double motion_s = std::abs(remaining) / std::max(speed, 1e-6) + 0.5 * speed / braking;
    pace(steps, tick.estimates.base, motion_s);
    tick.command.replan = true;
    tick.command.footsteps = std::move(steps);
    planned_ = true;
  }

  ActionContext& context_;
  double braking_mps2_;
  double braking_radps2_;
  double tolerance_m_;
  double tolerance_rad_;
  double settle_s_;
  double follow_tolerance_m_;
  double stall_s_;
  double steer_lookahead_m_;
  double steer_gain_per_s_;
  double steer_rate_max_radps_;
  Pose2 line_;
  double stall_progress_ = 0.0;
  double stall_since_s_ = 0.0;
  bool straight_ = true;
  double target_ = 0.0;
  double progress_ = 0.0;
  Pose2 start_object_;
  std::optional<double> settling_since_s_;
  bool planned_ = false;
};

MoveDecision decision_for(const Action& motion) {
  MoveDecision decision;
  decision.motion = motion.kind == ActionKind::straight_object ? ObjectMotion::straight : ObjectMotion::turn_facing;
  decision.distance_m = motion.distance_m;
  decision.angle_rad = motion.angle_rad;
  return decision;
}

// Hands out the operator's next action (ActionContext::feed) as its output: "Walk",
// "WalkRelative", "GraspObject", "ReleaseObject", "StraightObject", "TurnObject", or "Done"
// when there is none left. An operator's motion that the object made only part of (one
// grasp's push or turn is shorter, or a loss stopped it), measured on the estimates from
// where it began, is continued first: released if still held, the stance walked to, grasped
// again, the rest made. A rest within 2 cm / 1 deg, or past the target (the object
// coasted), is not continued.
class OperatorAction : public State {
 public:
  OperatorAction(const std::string& name, const nlohmann::json& config, ActionContext& context)
      : State(name, config), context_(context) {}

  bool run(Tick& tick) override {
    if (context_.feed == nullptr) {
      throw Error("OperatorAction state " + name() + ": the mission has no operator actions (it is not interactive)");
    }
    if (context_.operator_motion && !context_.operator_motion->continuing) {
      if (!estimates_good(tick.estimates)) {
        set_output("Lost");
        return true;
      }
      continue_motion(tick);
    }
    context_.action = context_.feed->next();
    if (!context_.action) {
      set_output("Done");
      return true;
    }
    const Action& action = *context_.action;
    switch (action.kind) {
      case ActionKind::walk: set_output("Walk"); break;
      case ActionKind::walk_relative: {
        // The stance is the next motion's; without one, where a forward push starts.
        const std::optional<Action> motion = context_.feed->next_motion();
        context_.decision = decision_for(motion ? *motion : Action{.kind = ActionKind::straight_object});
        set_output("WalkRelative");
        break;
      }
      case ActionKind::grasp_object: set_output("GraspObject"); break;
      case ActionKind::release_object: set_output("ReleaseObject"); break;
      case ActionKind::straight_object:
      case ActionKind::turn_object:
        if (context_.operator_motion && context_.operator_motion->continuing) {
          context_.operator_motion->continuing = false;
        } else {
          context_.operator_motion = ActionContext::OperatorMotion{.action = action, .origin = tick.estimates.object};
        }
        context_.decision = decision_for(action);
        set_output(std::string(to_string(action.kind)));
        break;
    }
    return true;
  }

 private:
  void continue_motion(const Tick& tick) {
    const ActionContext::OperatorMotion& motion = *context_.operator_motion;
    const bool straight = motion.action.kind == ActionKind::straight_object;
    const double planned = straight ? motion.action.distance_m : motion.action.angle_rad;
    const double rest = planned - motion_progress(motion.origin, tick.estimates.object, straight);
    const bool worth_it = rest * planned > 0.0 && std::abs(rest) > (straight ? 0.02 : 1.0 * kDegToRad);
    if (!worth_it) {
      context_.operator_motion.reset();
      return;
    }
    std::vector<Action> first;
    if (holding(tick.feedback)) first.push_back({.kind = ActionKind::release_object});
    first.push_back({.kind = ActionKind::walk_relative});
    first.push_back({.kind = ActionKind::grasp_object});
    first.push_back(straight ? Action{.kind = ActionKind::straight_object, .distance_m = rest}
                             : Action{.kind = ActionKind::turn_object, .angle_rad = rest});
    context_.feed->put_first(first);
    context_.operator_motion->continuing = true;
  }

  ActionContext& context_;
};

template <class T>
void add_bound(StateFactory& factory, const std::string& type, ActionContext& context) {
  factory.add(type, [&context](const std::string& name, const nlohmann::json& config, const StateFactory&) {
    return std::make_unique<T>(name, config, context);
  });
}

}  // namespace

void register_actions(StateFactory& factory, ActionContext& context) {
  add_bound<LookAtObject>(factory, "LookAtObject", context);
  add_bound<Walk>(factory, "Walk", context);
  add_bound<WalkRelative>(factory, "WalkRelative", context);
  add_bound<GraspObject>(factory, "GraspObject", context);
  add_bound<ReleaseObject>(factory, "ReleaseObject", context);
  add_bound<MoveObjectDecision>(factory, "MoveObjectDecision", context);
  add_bound<MoveObject>(factory, "MoveObject", context);
  add_bound<OperatorAction>(factory, "OperatorAction", context);
}

nlohmann::json waypoint_mission_fsm() {
  return nlohmann::json::parse(R"({
    "initial": "Look",
    "states": {
      "Look": {"base": "LookAtObject"},
      "Decide": {"base": "MoveObjectDecision"},
      "Approach": {"base": "WalkRelative"},
      "Grasp": {"base": "GraspObject"},
      "Move": {"base": "MoveObject"},
      "Release": {"base": "ReleaseObject"},
      "ReleaseAfterLoss": {"base": "ReleaseObject"}
    },
    "transitions": [
      ["Look", "Ready", "Decide"],
      ["Decide", "StraightObject", "Approach"],
      ["Decide", "TurnObjectFacing", "Approach"],
      ["Decide", "TurnObjectAlign", "Approach"],
      ["Decide", "Reached", "Decide"],
      ["Decide", "Lost", "Look"],
      ["Approach", "Arrived", "Grasp"],
      ["Approach", "Lost", "Look"],
      ["Grasp", "Grasped", "Move"],
      ["Grasp", "OutOfReach", "Approach"],
      ["Grasp", "Missed", "Approach"],
      ["Grasp", "Lost", "ReleaseAfterLoss"],
      ["Move", "Done", "Release"],
      ["Move", "Lost", "ReleaseAfterLoss"],
      ["Move", "Slipped", "ReleaseAfterLoss"],
      ["Move", "Stalled", "Release"],
      ["Release", "Released", "Decide"],
      ["ReleaseAfterLoss", "Released", "Look"]
    ]
  })");
}

nlohmann::json interactive_mission_fsm() {
  return nlohmann::json::parse(R"({
    "initial": "Look",
    "states": {
      "Look": {"base": "LookAtObject"},
      "Next": {"base": "OperatorAction"},
      "Walk": {"base": "Walk"},
      "Approach": {"base": "WalkRelative"},
      "Grasp": {"base": "GraspObject"},
      "Move": {"base": "MoveObject"},
      "Release": {"base": "ReleaseObject"},
      "ReleaseAfterLoss": {"base": "ReleaseObject"},
      "ReleaseAfterBlock": {"base": "ReleaseObject", "give_up_motion": true}
    },
    "transitions": [
      ["Look", "Ready", "Next"],
      ["Next", "Lost", "Look"],
      ["Next", "Walk", "Walk"],
      ["Next", "WalkRelative", "Approach"],
      ["Next", "GraspObject", "Grasp"],
      ["Next", "StraightObject", "Move"],
      ["Next", "TurnObject", "Move"],
      ["Next", "ReleaseObject", "Release"],
      ["Walk", "Arrived", "Next"],
      ["Walk", "Lost", "Look"],
      ["Approach", "Arrived", "Next"],
      ["Approach", "Lost", "Look"],
      ["Grasp", "Grasped", "Next"],
      ["Grasp", "OutOfReach", "Approach"],
      ["Grasp", "Missed", "Approach"],
      ["Grasp", "Lost", "ReleaseAfterLoss"],
      ["Move", "Done", "Next"],
      ["Move", "Lost", "ReleaseAfterLoss"],
      ["Move", "Slipped", "ReleaseAfterLoss"],
      ["Move", "Stalled", "ReleaseAfterBlock"],
      ["Release", "Released", "Next"],
      ["ReleaseAfterLoss", "Released", "Look"],
      ["ReleaseAfterBlock", "Released", "Next"]
    ]
  })");
}

}  // namespace vkloco::control
