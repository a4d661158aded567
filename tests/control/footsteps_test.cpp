#include "vkloco/control/footsteps.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "control/plan_test_profiles.hpp"
#include "vkloco/error.hpp"

namespace vkloco::control {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

Side other(Side side) { return side == Side::left ? Side::right : Side::left; }

// Checks what every plan must be: alternating feet, each step within the limits from the
// foot it leaves standing (the first from the feet side by side under `base`), both feet
// together at the goal at the end, every step the profile's duration.
void expect_valid_plan(const std::vector<Footstep>& plan, const Pose2& base, const Pose2& goal,
                       const RobotProfile& profile) {
  ASSERT_GE(plan.size(), 2u);
  const StepLimits limits = step_limits(profile);
  Footstep stance{other(plan.front().side), foot_pose(base, other(plan.front().side), profile.step_width_m), 0.0};
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const Footstep& landing = plan[i];
    EXPECT_NE(landing.side, stance.side) << "step " << i;
    EXPECT_TRUE(step_within_limits(stance, landing, limits)) << "step " << i << ": " << [&] {
      const Pose2 step = step_in_stance_frame(stance, landing);
      return std::to_string(step.x_m) + " " + std::to_string(step.y_m) + " " + std::to_string(step.yaw_rad);
    }();
    EXPECT_DOUBLE_EQ(landing.duration_s, profile.step_duration_s);
    stance = landing;
  }
  for (std::size_t i = plan.size() - 2; i < plan.size(); ++i) {
    const Pose2 expected = foot_pose(goal, plan[i].side, profile.step_width_m);
    EXPECT_NEAR(plan[i].foot.x_m, expected.x_m, 1e-3);
    EXPECT_NEAR(plan[i].foot.y_m, expected.y_m, 1e-3);
    EXPECT_NEAR(wrap_angle(plan[i].foot.yaw_rad - expected.yaw_rad), 0.0, 0.1 * kDeg);
  }
}

TEST(Footsteps, RandomGoalsGivePlansWithinTheLimitsEndingAtTheGoal) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> distance(0.0, 4.0);
  for (const RobotProfile& profile : {testing::hrp2kai_like(), testing::hrp5p_like()}) {
    for (int trial = 0; trial < 400; ++trial) {
      const Pose2 base{distance(random) - 2.0, distance(random) - 2.0, angle(random)};
      // A quarter of the goals within the short-move range, the rest anywhere.
      const double goal_m = trial % 4 == 0 ? 0.3 * distance(random) / 4.0 : distance(random);
      const double direction_rad = angle(random);
      const Pose2 goal{base.x_m + goal_m * std::cos(direction_rad), base.y_m + goal_m * std::sin(direction_rad),
                       angle(random)};
      SCOPED_TRACE(::testing::Message() << profile.name << " trial " << trial << " goal " << goal_m << " m");
      const std::vector<Footstep> plan = plan_footsteps(base, goal, profile);
      expect_valid_plan(plan, base, goal, profile);
      // No detour: the walk is at most one step per forward step length, plus the turns
      // and the final pair (or, shuffling, two steps per half step length).
      const double turn_steps = 2.0 * kPi / profile.step_turn_rad;
      EXPECT_LE(static_cast<double>(plan.size()), goal_m / (0.5 * profile.step_length_m) * 2.0 + turn_steps + 4.0);
    }
  }
}

TEST(Footsteps, ShortMovesAreSideStepsWithoutTurningLedByTheFootOnThatSide) {
  const RobotProfile profile = testing::hrp2kai_like();
  const Pose2 base{1.0, 2.0, 0.5};
  for (const double side_sign : {1.0, -1.0}) {
    const Pose2 goal = compose(base, {-0.05, side_sign * 0.25, 0.0});
    const std::vector<Footstep> plan = plan_footsteps(base, goal, profile);
    expect_valid_plan(plan, base, goal, profile);
    for (const Footstep& step : plan) EXPECT_NEAR(wrap_angle(step.foot.yaw_rad - base.yaw_rad), 0.0, 1e-12);
    EXPECT_EQ(plan.front().side, side_sign > 0.0 ? Side::left : Side::right);
    // 0.25 m sideways in steps of at most half the 0.2 m step length: three pairs.
    EXPECT_EQ(plan.size(), 6u);
  }
}

TEST(Footsteps, LongMovesTurnTowardsTheGoalWalkThenTurnToItsHeading) {
  const RobotProfile profile = testing::hrp2kai_like();
  const Pose2 base{0.0, 0.0, 0.0};
  const Pose2 goal{0.0, 2.0, kPi};
  const std::vector<Footstep> plan = plan_footsteps(base, goal, profile);
  expect_valid_plan(plan, base, goal, profile);
  // 90 deg left in 15 deg steps led by the left foot, 2 m in 0.2 m steps, 90 deg left
  // again, and the trailing foot closing.
  ASSERT_EQ(plan.size(), 6u + 10u + 6u + 1u);
  EXPECT_EQ(plan.front().side, Side::left);
  for (std::size_t i = 6; i < 16; ++i) {
    EXPECT_NEAR(plan[i].foot.yaw_rad, 0.5 * kPi, 1e-12) << i;
  }
  EXPECT_NEAR(plan[15].foot.y_m, 2.0, 0.5 * profile.step_width_m + 1e-12);
}

TEST(Footsteps, TurnsOnTheSpotLedByTheFootOnTheTurnsSide) {
  const RobotProfile profile = testing::hrp5p_like();
  const Pose2 base{0.3, -0.2, 1.0};
  for (const double turn_rad : {70.0 * kDeg, -70.0 * kDeg}) {
    const Pose2 goal{base.x_m, base.y_m, base.yaw_rad + turn_rad};
    const std::vector<Footstep> plan = plan_footsteps(base, goal, profile);
    expect_valid_plan(plan, base, goal, profile);
    EXPECT_EQ(plan.front().side, turn_rad > 0.0 ? Side::left : Side::right);
    // 70 deg in 15 deg steps: five, then the closing one.
    EXPECT_EQ(plan.size(), 6u);
  }
}

TEST(Footsteps, PlansThroughPointsPassEachPointAndStayWithinTheLimits) {
  std::mt19937_64 random(8);
  std::uniform_real_distribution<double> coordinate(-2.0, 2.0);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  const RobotProfile profile = testing::hrp2kai_like();
  for (int trial = 0; trial < 100; ++trial) {
    const Pose2 base{coordinate(random), coordinate(random), angle(random)};
    const std::vector<Eigen::Vector2d> through{{coordinate(random), coordinate(random)},
                                               {coordinate(random), coordinate(random)}};
    const Pose2 goal{coordinate(random), coordinate(random), angle(random)};
    SCOPED_TRACE(::testing::Message() << "trial " << trial);
    const std::vector<Footstep> plan = plan_footsteps(base, through, goal, profile);
    expect_valid_plan(plan, base, goal, profile);
    // The base passes each point: some step puts its foot beside it.
    for (const Eigen::Vector2d& point : through) {
      double nearest_m = INFINITY;
      for (const Footstep& step : plan) {
        const double to_base_m = (step.side == Side::left ? -0.5 : 0.5) * profile.step_width_m;
        nearest_m = std::min(nearest_m, (compose(step.foot, {0.0, to_base_m, 0.0}).position() - point).norm());
      }
      EXPECT_NEAR(nearest_m, 0.0, 1e-9);
    }
  }
}

TEST(Footsteps, AGoalAtTheCurrentPoseNeedsNoStep) {
  const Pose2 base{1.0, 1.0, 1.0};
  EXPECT_TRUE(plan_footsteps(base, base, testing::hrp2kai_like()).empty());
}

TEST(Footsteps, LimitsRejectBadSteps) {
  const RobotProfile profile = testing::hrp2kai_like();
  const StepLimits limits = step_limits(profile);
  const Pose2 base{0.0, 0.0, 0.0};
  const Footstep right{Side::right, foot_pose(base, Side::right, profile.step_width_m), 0.8};
  const auto left_at = [&](const Pose2& base_after) {
    return Footstep{Side::left, foot_pose(base_after, Side::left, profile.step_width_m), 0.8};
  };
  EXPECT_TRUE(step_within_limits(right, left_at({0.2, 0.0, 0.0}), limits));
  EXPECT_FALSE(step_within_limits(right, left_at({0.21, 0.0, 0.0}), limits));
  EXPECT_FALSE(step_within_limits(right, left_at({-0.11, 0.0, 0.0}), limits));
  EXPECT_FALSE(step_within_limits(right, left_at({0.0, 0.11, 0.0}), limits));
  // Inward at most half the 5 cm between the soles (0.19 m apart, 0.14 m wide).
  EXPECT_TRUE(step_within_limits(right, left_at({0.0, -0.024, 0.0}), limits));
  EXPECT_FALSE(step_within_limits(right, left_at({0.0, -0.026, 0.0}), limits));
  EXPECT_FALSE(step_within_limits(right, left_at({0.0, 0.0, 16.0 * kDeg}), limits));
  EXPECT_FALSE(step_within_limits(right, Footstep{Side::right, right.foot, 0.8}, limits));
}

TEST(Footsteps, RejectsAProfileWithoutAStepLength) {
  RobotProfile profile = testing::hrp2kai_like();
  profile.step_length_m = 0.0;
  try {
    plan_footsteps({}, {1.0, 0.0, 0.0}, profile);
    FAIL() << "expected vkloco::Error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("step_length_m"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("hrp2kai-test"), std::string::npos) << error.what();
  }
}

TEST(Footsteps, RejectsSolesWiderThanTheStepWidth) {
  RobotProfile profile = testing::hrp2kai_like();
  profile.foot_width_m = 0.2;
  try {
    step_limits(profile);
    FAIL() << "expected vkloco::Error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("foot_width_m"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace vkloco::control
