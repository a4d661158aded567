// The task-template states driving an ideal world: the object moves exactly as the arms
// command while both hands hold it, the base walks its footsteps at the profile's speed,
// and perception is the truth. What is tested is the controller's sequencing and its
// safety, not the physics (tests/sim) or perception (tests/tools, tests/mission).
#include "vkloco/control/actions.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "vkloco/control/grasp.hpp"
#include "vkloco/control/obstacles.hpp"
#include "vkloco/error.hpp"

namespace vkloco::control {
namespace {

constexpr double kTickS = 0.1;
constexpr double kDegToRad = std::numbers::pi / 180.0;

RobotProfile profile() { return find_robot_profile("hrp5p", VKLOCO_ASSETS_DIR "/profiles"); }

struct IdealWorld {
  RobotProfile robot;
  Pose2 base;
  Pose2 object;
  std::vector<Footstep> plan;
  std::array<bool, 2> holding{false, false};
  std::array<Eigen::Vector3d, 2> grasp_points_o{};
  bool stuck = false;  // the object does not follow the arms (wedged against something)

  Eigen::Isometry3d map_T_object() const { return to_isometry(object, 0.665); }

  void apply(Command& command) {
    if (command.replan) plan = command.footsteps;
    command.replan = false;
    if (command.close_hands && !holding[0]) {
      const SpokedObject shape;
      bool reach = true;
      for (const Side side : {Side::left, Side::right}) {
        const Eigen::Vector3d point_w = map_T_object() * command.grasp_points_o[int(side)];
        reach = reach && (point_w - shoulder_position(base, side, robot)).norm() <= robot.reach_m;
      }
      holding = {reach, reach};
    }
    if (!command.close_hands) holding = {false, false};
    if (holding[0] && holding[1] && !stuck) {
      object.x_m += std::cos(object.yaw_rad) * command.object_speed_mps * kTickS;
      object.y_m += std::sin(object.yaw_rad) * command.object_speed_mps * kTickS;
      object.yaw_rad = wrap_angle(object.yaw_rad + command.object_yaw_rate_radps * kTickS);
    }
    walk();
  }

  // The base moves towards the plan's last pose at walking speed, turning as it goes.
  void walk() {
    if (plan.size() < 2) {
      plan.clear();
      return;
    }
    const Pose2 a = plan[plan.size() - 2].foot, b = plan.back().foot;
    const Pose2 goal{0.5 * (a.x_m + b.x_m), 0.5 * (a.y_m + b.y_m), b.yaw_rad};
    const Pose2 off = relative(base, goal);
    const double step = robot.walk_speed_mps * kTickS;
    const double distance = std::hypot(off.x_m, off.y_m);
    const double turn = std::clamp(off.yaw_rad, -0.3 * kTickS * 10, 0.3 * kTickS * 10);
    if (distance <= step && std::abs(off.yaw_rad) <= std::abs(turn) + 1e-12) {
      base = goal;
      plan.clear();
      return;
    }
    const double f = std::min(1.0, step / std::max(distance, 1e-12));
    base = {base.x_m + f * (goal.x_m - base.x_m), base.y_m + f * (goal.y_m - base.y_m), wrap_angle(base.yaw_rad + turn)};
  }

  Estimates estimates(double time_s) const {
    return {.time_s = time_s, .base = base, .localization = Quality::good, .map_T_object = map_T_object(),
            .object = object, .object_quality = Quality::good};
  }
  RobotFeedback feedback(double time_s) const {
    return {.time_s = time_s, .steps_left = int(plan.size()), .holding = holding};
  }
};

struct MissionRun {
  ActionContext context;
  StateFactory factory;
  IdealWorld world;
  Command command;
  TickLog log;
  std::vector<std::string> states;  // each state as it becomes current
  double time_s = 0.0;
};

void setup(MissionRun& run, const Pose2& object, const Pose2& base, std::vector<NamedTarget> waypoints) {
  run.context.profile = profile();
  run.context.waypoints = std::move(waypoints);
  run.world = {.robot = run.context.profile, .base = base, .object = object};
  register_actions(run.factory, run.context);
}

// Runs the FSM until it finishes or `limit_s`; `lose_object(t)` says when the estimates
// of the object are lost.
template <class Loss>
// While lose_object says so, the estimates' `what` (the object's, or the localization) is
// while_lost.
std::string drive(MissionRun& run, Fsm& fsm, double limit_s, Loss lose_object, Quality while_lost = Quality::lost,
                  Quality Estimates::*what = &Estimates::object_quality) {
  while (!fsm.finished() && run.time_s < limit_s) {
    Estimates estimates = run.world.estimates(run.time_s);
    if (lose_object(run.time_s)) estimates.*what = while_lost;
    const RobotFeedback feedback = run.world.feedback(run.time_s);
    Tick tick{.time_s = run.time_s, .estimates = estimates, .feedback = feedback, .command = run.command, .log = run.log};
    fsm.run(tick);
    if (run.states.empty() || run.states.back() != fsm.current_state()) run.states.push_back(fsm.current_state());
    run.log.record_row(run.time_s);
    run.world.apply(run.command);
    run.time_s += kTickS;
  }
  return fsm.finished() ? fsm.output() : "unfinished";
}

TEST(Actions, RollTheObjectThroughItsWaypointsAndTurnItToTheLast) {
  MissionRun run;
  // Two waypoints ahead on the x axis, the last one with a heading 20 deg off the path.
  setup(run, {0.0, 0.0, 0.0}, {-1.2, 0.4, -0.3},
        {{"middle", {.pose = {1.0, 0.1, 0.0}, .tolerance_m = 0.1, .tolerance_rad = 10 * kDegToRad}},
         {"end", {.pose = {2.0, 0.1, 20 * kDegToRad}, .tolerance_m = 0.05, .tolerance_rad = 4.4 * kDegToRad,
                  .align_required = true}}});
  Fsm fsm(waypoint_mission_fsm(), run.factory, "mission");
  EXPECT_EQ(drive(run, fsm, 600.0, [](double) { return false; }), "Done");
  EXPECT_LT(std::hypot(run.world.object.x_m - 2.0, run.world.object.y_m - 0.1), 0.08);
  EXPECT_LT(std::abs(wrap_angle(run.world.object.yaw_rad - 20 * kDegToRad)), 7.5 * kDegToRad);
  EXPECT_GE(run.context.counts.started["StraightObject"], 3);  // 2 m at most 0.638 m a push
  EXPECT_GE(run.context.counts.started["TurnObjectAlign"], 1);
  EXPECT_EQ(run.context.counts.regrasps, run.context.counts.grasps - 1);
  EXPECT_EQ(run.context.counts.stops_on_lost, 0);
  EXPECT_EQ(run.states.front(), "Look");
}

TEST(Actions, ALossMidPushStopsTheArmsAtOnceAndRegraspsAfterLookingAgain) {
  MissionRun run;
  setup(run, {0.0, 0.0, 0.0}, {-1.0, 0.0, 0.0},
        {{"end", {.pose = {1.5, 0.0, 0.0}, .tolerance_m = 0.05, .tolerance_rad = 4.4 * kDegToRad}}});
  Fsm fsm(waypoint_mission_fsm(), run.factory, "mission");
  // Drive until the first push is under way.
  double loss_start_s = -1.0;
  drive(run, fsm, 200.0, [&](double) {
    if (loss_start_s < 0.0 && fsm.current_state() == "Move" && run.command.object_speed_mps > 0.0) loss_start_s = run.time_s;
    return false;
  });
  ASSERT_EQ(fsm.output(), "Done");
  ASSERT_GT(loss_start_s, 0.0);

  // The same mission again, the object lost for 3 s from that instant.
  MissionRun lossy;
  setup(lossy, {0.0, 0.0, 0.0}, {-1.0, 0.0, 0.0}, run.context.waypoints);
  Fsm lossy_fsm(waypoint_mission_fsm(), lossy.factory, "mission");
  const auto lost = [&](double t) { return t >= loss_start_s + 0.5 && t < loss_start_s + 3.5; };
  std::vector<double> speeds_while_lost;
  std::vector<bool> hands_while_lost;
  while (!lossy_fsm.finished() && lossy.time_s < 300.0) {
    Estimates estimates = lossy.world.estimates(lossy.time_s);
    const bool is_lost = lost(lossy.time_s);
    if (is_lost) estimates.object_quality = Quality::lost;
    const RobotFeedback feedback = lossy.world.feedback(lossy.time_s);
    Tick tick{.time_s = lossy.time_s, .estimates = estimates, .feedback = feedback, .command = lossy.command,
              .log = lossy.log};
    lossy_fsm.run(tick);
    if (is_lost) {
      speeds_while_lost.push_back(std::abs(lossy.command.object_speed_mps) + std::abs(lossy.command.object_yaw_rate_radps));
      hands_while_lost.push_back(lossy.command.close_hands);
    }
    if (lossy.states.empty() || lossy.states.back() != lossy_fsm.current_state()) lossy.states.push_back(lossy_fsm.current_state());
    lossy.log.record_row(lossy.time_s);
    lossy.world.apply(lossy.command);
    lossy.time_s += kTickS;
  }
  ASSERT_FALSE(speeds_while_lost.empty());
  // From the first lost tick on no push, and from the next one the hands open: nothing is
  // moved blindly.
  for (const double s : speeds_while_lost) EXPECT_EQ(s, 0.0);
  for (std::size_t i = 1; i < hands_while_lost.size(); ++i) EXPECT_FALSE(hands_while_lost[i]) << i;
  EXPECT_EQ(lossy.context.counts.stops_on_lost, 1);
  EXPECT_EQ(lossy_fsm.output(), "Done");
  EXPECT_LT(std::abs(lossy.world.object.x_m - 1.5), 0.06);
  // Move, then release, look again and decide anew.
  const auto at = std::find(lossy.states.begin(), lossy.states.end(), "ReleaseAfterLoss");
  ASSERT_NE(at, lossy.states.end());
  ASSERT_NE(at + 1, lossy.states.end());
  EXPECT_EQ(*(at - 1), "Move");
  EXPECT_EQ(*(at + 1), "Look");
}

TEST(Actions, NoActionStartsOnALostEstimate) {
  MissionRun run;
  setup(run, {0.0, 0.0, 0.0}, {-1.0, 0.0, 0.0},
        {{"end", {.pose = {1.5, 0.0, 0.0}, .tolerance_m = 0.05, .tolerance_rad = 4.4 * kDegToRad}}});
  Fsm fsm(waypoint_mission_fsm(), run.factory, "mission");
  EXPECT_EQ(drive(run, fsm, 30.0, [](double) { return true; }), "Timeout");
  EXPECT_EQ(run.states, std::vector<std::string>{"Look"});
  EXPECT_TRUE(run.world.plan.empty());
  EXPECT_FALSE(run.command.close_hands);
}

TEST(Actions, AStraightPushIsSteeredOntoTheLineOfAWaypointWhoseHeadingItMustTake) {
  // 3 cm beside the insertion's line, parallel to it: facing 1.4 deg, so it is pushed
  // straight, and steering brings it onto the line as it rolls.
  for (const double direction : {1.0, -1.0}) {
    MissionRun run;
    const double heading = direction > 0.0 ? 0.0 : std::numbers::pi;
    setup(run, {0.0, 0.03, heading}, {-1.0 * direction, 0.03, heading},
          {{"inserted", {.pose = {1.2, 0.0, 0.0}, .tolerance_m = 0.05, .tolerance_rad = 4.4 * kDegToRad,
                         .align_required = true}}});
    Fsm fsm(waypoint_mission_fsm(), run.factory, "mission");
    EXPECT_EQ(drive(run, fsm, 300.0, [](double) { return false; }), "Done");
    EXPECT_LT(std::abs(run.world.object.y_m), 0.01) << "direction " << direction;
    EXPECT_LT(std::abs(wrap_angle(run.world.object.yaw_rad - heading)), 1.5 * kDegToRad) << "direction " << direction;
    EXPECT_EQ(run.context.counts.started["TurnObjectFacing"], 0);
  }
}

TEST(Actions, AWalkToTheStanceGoesOnWithoutTheObjectInSightButNotWithoutLocalization) {
  // For 3 s while the robot walks to its stance: the object's estimate degraded or lost
  // (out of sight: it stands where it was left), or the localization on the odometry alone
  // (degraded) or lost.
  struct Case {
    Quality Estimates::*what;
    Quality quality;
    bool stops;
  };
  for (const Case& c : {Case{&Estimates::object_quality, Quality::degraded, false},
                        Case{&Estimates::object_quality, Quality::lost, false},
                        Case{&Estimates::localization, Quality::degraded, false},
                        Case{&Estimates::localization, Quality::lost, true}}) {
    MissionRun run;
    setup(run, {0.0, 0.0, 0.0}, {-3.0, 0.0, 0.0},
          {{"end", {.pose = {1.0, 0.0, 0.0}, .tolerance_m = 0.05, .tolerance_rad = 4.4 * kDegToRad}}});
    Fsm fsm(waypoint_mission_fsm(), run.factory, "mission");
    double from_s = -1.0;
    const auto bad = [&](double t) {
      if (from_s < 0.0 && fsm.current_state() == "Approach" && t > 1.0) from_s = t;
      return from_s >= 0.0 && t < from_s + 3.0;
    };
    const std::string what = c.what == &Estimates::object_quality ? "object " : "localization ";
    EXPECT_EQ(drive(run, fsm, 300.0, bad, c.quality, c.what), "Done") << what << to_string(c.quality);
    const bool stopped = std::count(run.states.begin(), run.states.end(), "Look") > 1;  // looked again
    EXPECT_EQ(stopped, c.stops) << what << to_string(c.quality);
  }
}

// The base's way along a footstep plan: the middle of each pair of consecutive steps.
std::vector<Eigen::Vector2d> base_path(const std::vector<Footstep>& plan) {
  std::vector<Eigen::Vector2d> path;
  for (std::size_t i = 1; i < plan.size(); ++i) path.push_back(0.5 * (plan[i - 1].foot.position() + plan[i].foot.position()));
  return path;
}

// The first plan of the walk to the stance.
std::vector<Footstep> first_approach_plan(MissionRun& run) {
  Fsm fsm(waypoint_mission_fsm(), run.factory, "mission");
  while (run.time_s < 10.0) {
    const Estimates estimates = run.world.estimates(run.time_s);
    Tick tick{.time_s = run.time_s, .estimates = estimates, .feedback = run.world.feedback(run.time_s),
              .command = run.command, .log = run.log};
    fsm.run(tick);
    if (fsm.current_state() == "Approach" && run.command.replan) return run.command.footsteps;
    run.log.record_row(run.time_s);
    run.world.apply(run.command);
    run.time_s += kTickS;
  }
  return {};
}

TEST(Actions, AWalkRoundTheObjectGoesRoundAnObstacleOnItsWayInsteadOfThroughIt) {
  // The robot ahead of the object, its stance behind it: the walk goes round the object.
  const Pose2 object{0.0, 0.0, 0.0};
  const Pose2 base{1.3, 0.3, std::numbers::pi};
  const std::vector<NamedTarget> waypoints{
      {"end", {.pose = {1.5, 0.0, 0.0}, .tolerance_m = 0.05, .tolerance_rad = 4.4 * kDegToRad}}};
  MissionRun free_floor;
  setup(free_floor, object, base, waypoints);
  const std::vector<Eigen::Vector2d> free_path = base_path(first_approach_plan(free_floor));
  ASSERT_FALSE(free_path.empty());
  // A pillar on the corner the way turns at behind the object, the stance clear of it.
  const Eigen::Vector2d corner = *std::min_element(free_path.begin(), free_path.end(), [](const auto& a, const auto& b) {
    return a.x() - a.y() < b.x() - b.y();
  });
  ASSERT_LT(corner.x(), -0.5);
  ASSERT_GT(corner.y(), 0.5);
  MissionRun with_pillar;
  with_pillar.context.obstacles = {{.name = "pillar", .centre = {corner.x(), corner.y() + 0.2, 0.0},
                                    .half_length_m = 0.2, .half_width_m = 0.2}};
  setup(with_pillar, object, base, waypoints);
  const std::vector<Eigen::Vector2d> path = base_path(first_approach_plan(with_pillar));
  ASSERT_FALSE(path.empty());
  const double body_m = with_pillar.context.profile.body_radius_m;
  ASSERT_LT(distance_to(with_pillar.context.obstacles[0], corner), body_m);  // the way without it would hit it
  for (const Eigen::Vector2d& p : path) {
    EXPECT_GE(distance_to(with_pillar.context.obstacles[0], p), 0.9 * body_m) << p.transpose();
    // Still round the bobbin (its footprint 1.33 x 0.40 m), not across it: a body's radius
    // from its sides, 0.3 m from its ends (the push stance is 0.335 m behind it).
    EXPECT_TRUE(std::abs(p.x()) > 0.665 + 0.3 || std::abs(p.y()) > 0.2 + 0.9 * body_m) << p.transpose();
  }
}

TEST(Actions, LookingForALostObjectTheRobotTurnsToFaceWhereItWasLastEstimated) {
  MissionRun run;
  // The robot 1.5 m from the object, its back to it; the object out of sight for 8 s.
  setup(run, {0.0, 0.0, 0.0}, {-1.5, 0.0, std::numbers::pi},
        {{"end", {.pose = {1.0, 0.0, 0.0}, .tolerance_m = 0.05, .tolerance_rad = 4.4 * kDegToRad}}});
  Fsm fsm(waypoint_mission_fsm(), run.factory, "mission");
  drive(run, fsm, 8.0, [](double) { return true; });
  EXPECT_EQ(fsm.current_state(), "Look");
  EXPECT_LT(std::abs(wrap_angle(run.world.base.yaw_rad)), 20.0 * kDegToRad);  // facing the object
  EXPECT_NEAR(run.world.base.x_m, -1.5, 0.05);                                 // turned on the spot
  EXPECT_EQ(drive(run, fsm, 300.0, [](double) { return false; }), "Done");
}

TEST(Actions, AnOperatorsActionsAreCarriedOutAndALongPushIsContinuedAfterARegrasp) {
  MissionRun run;
  setup(run, {0.0, 0.0, 0.0}, {-1.2, 0.5, 0.0}, {});
  // 1.0 m forward is more than one grasp's 0.638 m push; the turn needs its own stance.
  ActionFeed feed({{.kind = ActionKind::walk_relative},
                   {.kind = ActionKind::grasp_object},
                   {.kind = ActionKind::straight_object, .distance_m = 1.0},
                   {.kind = ActionKind::release_object},
                   {.kind = ActionKind::walk_relative},
                   {.kind = ActionKind::grasp_object},
                   {.kind = ActionKind::turn_object, .angle_rad = 20.0 * kDegToRad},
                   {.kind = ActionKind::release_object},
                   {.kind = ActionKind::walk, .target = {-0.5, 1.5, 0.5 * std::numbers::pi}}},
                  Pose2{0.5, 0.0, 0.0});
  run.context.feed = &feed;
  Fsm fsm(interactive_mission_fsm(), run.factory, "mission");
  EXPECT_EQ(drive(run, fsm, 600.0, [](double) { return false; }), "Done");
  EXPECT_NEAR(run.world.object.x_m, 1.0, 0.02);
  EXPECT_NEAR(run.world.object.y_m, 0.0, 1e-9);
  EXPECT_NEAR(run.world.object.yaw_rad, 20.0 * kDegToRad, 1.0 * kDegToRad);
  EXPECT_EQ(run.context.counts.started["StraightObject"], 2);
  EXPECT_EQ(run.context.counts.started["TurnObjectFacing"], 1);
  EXPECT_EQ(run.context.counts.grasps, 3);
  // The walk's target is in the machine's frame, the machine at x = 0.5 in the map.
  EXPECT_NEAR(run.world.base.x_m, 0.0, 0.05);
  EXPECT_NEAR(run.world.base.y_m, 1.5, 0.05);
}

TEST(Actions, AnOperatorsPushStoppedByALossIsContinuedAfterLookingAgain) {
  MissionRun run;
  setup(run, {0.0, 0.0, 0.0}, {-1.0, 0.0, 0.0}, {});
  ActionFeed feed({{.kind = ActionKind::walk_relative},
                   {.kind = ActionKind::grasp_object},
                   {.kind = ActionKind::straight_object, .distance_m = 0.5},
                   {.kind = ActionKind::release_object}},
                  Pose2{});
  run.context.feed = &feed;
  Fsm fsm(interactive_mission_fsm(), run.factory, "mission");
  double loss_start_s = -1.0;
  const auto lost = [&](double t) {
    if (loss_start_s < 0.0 && fsm.current_state() == "Move" && run.world.object.x_m > 0.2) loss_start_s = t;
    return loss_start_s >= 0.0 && t < loss_start_s + 2.0;
  };
  EXPECT_EQ(drive(run, fsm, 300.0, lost), "Done");
  ASSERT_GT(loss_start_s, 0.0);
  EXPECT_NEAR(run.world.object.x_m, 0.5, 0.02);
  EXPECT_GE(run.context.counts.stops_on_lost, 1);
  EXPECT_EQ(run.context.counts.grasps, 2);
  EXPECT_EQ(run.context.counts.started["StraightObject"], 2);
}

TEST(Actions, AnOperatorsBlockedPushIsGivenUpAndTheNextActionTaken) {
  MissionRun run;
  setup(run, {0.0, 0.0, 0.0}, {-1.0, 0.0, 0.0}, {});
  run.world.stuck = true;
  ActionFeed feed({{.kind = ActionKind::walk_relative},
                   {.kind = ActionKind::grasp_object},
                   {.kind = ActionKind::straight_object, .distance_m = 0.5},
                   {.kind = ActionKind::walk, .target = {-1.5, 1.0, 0.0}}},
                  Pose2{});
  run.context.feed = &feed;
  Fsm fsm(interactive_mission_fsm(), run.factory, "mission");
  EXPECT_EQ(drive(run, fsm, 120.0, [](double) { return false; }), "Done");
  EXPECT_EQ(run.context.counts.started["StraightObject"], 1);  // not tried again
  EXPECT_EQ(run.context.counts.grasps, 1);
  EXPECT_NEAR(run.world.base.y_m, 1.0, 0.05);  // the operator's next action was made
  EXPECT_NE(std::find(run.states.begin(), run.states.end(), "ReleaseAfterBlock"), run.states.end());
}

TEST(Actions, AnOperatorStateInAnAutonomousMissionIsAClearError) {
  MissionRun run;
  setup(run, {0.0, 0.0, 0.0}, {-1.0, 0.0, 0.0}, {});
  Fsm fsm(interactive_mission_fsm(), run.factory, "mission");
  EXPECT_THROW(drive(run, fsm, 10.0, [](double) { return false; }), Error);
}

}  // namespace
}  // namespace vkloco::control
