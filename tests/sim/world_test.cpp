#include "vkloco/sim/world.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <optional>

#include "sim/sim_fixtures.hpp"
#include "vkloco/error.hpp"
#include "vkloco/sim/scene.hpp"

namespace vkloco::sim {
namespace {

using namespace testing;

constexpr double kTickS = 0.02;  // the controller's tick in these tests
constexpr double kGravity = 9.81;

WorldSpec spec_at(const control::Pose2& bobbin_start) {
  WorldSpec spec;
  spec.profile = test_profile();
  spec.object_start = bobbin_start;
  spec.robot_start = stance_behind(spec.profile, bobbin_start);
  return spec;
}

// Walks the robot behind the bobbin along its start heading while the arms push it at
// speed_mps for duration_s (yaw rate yaw_rate_radps), walking walk_m (by default as far as
// the push at that speed), then opens the hands. A hand whose
// grasp point the rolling rim carried out of its reach closes again behind (a re-grasp
// without the pause a controller takes).
void push(World& world, const WorldSpec& spec, double speed_mps, double duration_s, double yaw_rate_radps = 0.0,
          std::optional<double> walk_m = std::nullopt) {
  control::Command command = holding_command(rim_grasp_points_o(spec.bobbin), speed_mps, yaw_rate_radps);
  command.replan = true;
  command.footsteps =
      straight_footsteps(spec.profile, world.truth().base, walk_m.value_or(speed_mps * duration_s), speed_mps);
  world.apply(command);
  command.replan = false;
  for (double t = 0.0; t < duration_s - 1e-9; t += kTickS) {
    command.grasp_points_o = rim_grasp_points_o(spec.bobbin, world.truth().object_roll_rad);
    world.apply(command);
    world.step(kTickS);
  }
  world.apply(control::Command{});
}

// Steps until the bobbin stands still (or max_s passed); returns the time it took.
double coast(World& world, double max_s) {
  double t = 0.0;
  while (t < max_s) {
    world.step(kTickS);
    t += kTickS;
    if (world.truth().object_velocity_mps.norm() < 1e-3) break;
  }
  return t;
}

// The bobbin's sideways offset from the line through `start` along its heading.
double lateral_offset_m(const control::Pose2& start, const control::Pose2& now) {
  return control::relative(start, now).y_m;
}

TEST(World, PushedBobbinRollsWithoutSlipThenCoastsToAStop) {
  const control::Pose2 start{0.0, 0.0, 0.3};
  const WorldSpec spec = spec_at(start);
  World world = World::create(spec);
  push(world, spec, 0.3, 2.0);
  const Truth pushed = world.truth();
  const double pushed_m = control::relative(start, pushed.object).x_m;
  EXPECT_NEAR(pushed_m, 0.6, 0.15 * 0.6);
  EXPECT_NEAR(pushed.object_roll_rad, pushed_m / spec.bobbin.rim_radius_m, 0.03 * pushed_m / spec.bobbin.rim_radius_m);

  // Energy balance of the coast: the rolling friction's moment mu_r m g over the angle
  // rolled takes the kinetic energy of the rolling bobbin, m_eff v^2 / 2.
  const double speed_mps = pushed.object_velocity_mps.norm();
  const double r = spec.bobbin.rim_radius_m;
  const double m = spec.bobbin.mass_kg;
  const double m_eff = m + 0.5 * m * spec.bobbin.winding_radius_m * spec.bobbin.winding_radius_m / (r * r);
  const double expected_coast_m = m_eff * speed_mps * speed_mps * r / (2.0 * world.friction().rolling_m * m * kGravity);
  const double coast_s = coast(world, 20.0);
  const double coast_m = control::relative(pushed.object, world.truth().object).x_m;
  std::cout << "pushed 0.3 m/s for 2 s: " << pushed_m << " m, roll " << pushed.object_roll_rad << " rad (no slip "
            << pushed_m / r << "), release speed " << speed_mps << " m/s, coast " << coast_m << " m in " << coast_s
            << " s (energy balance " << expected_coast_m << " m)\n";
  EXPECT_LT(coast_s, 20.0);
  EXPECT_NEAR(coast_m, expected_coast_m, 0.3 * expected_coast_m);
}

struct Drift {
  double sideways_m = 0.0;     // to the bobbin's left (+y) of its start line
  double left_end_low_m = 0.0;  // how much lower its axle's left end starts than its right end
};

Drift drift_over_two_metres(bool worn, std::uint64_t seed) {
  const control::Pose2 start{-2.0, -1.0, 0.3};
  WorldSpec spec = spec_at(start);
  spec.worn_bobbin = worn;
  spec.seed = seed;
  World world = World::create(spec);
  const Eigen::Vector3d axle = world.truth().lab_T_object.linear().col(1);
  push(world, spec, 0.3, 2.0 / 0.3);
  return {lateral_offset_m(start, world.truth().object), -2.0 * spec.bobbin.rim_centre_y_m * axle.z()};
}

// A cone rolls about its apex, on the side of its smaller end: a worn bobbin curves towards
// its worn rim.
TEST(World, WornBobbinDriftsSidewaysTowardsItsWornRimANewOneDoesNot) {
  const Drift new_drift = drift_over_two_metres(false, 1);
  EXPECT_LT(std::abs(new_drift.sideways_m), 0.005);
  for (const std::uint64_t seed : {1u, 2u}) {
    const Drift worn = drift_over_two_metres(true, seed);
    std::cout << "sideways drift over a 2 m push: new " << new_drift.sideways_m << " m, worn (5 mm rim, seed " << seed
              << ") " << worn.sideways_m << " m, its left end " << worn.left_end_low_m << " m low\n";
    EXPECT_GT(std::abs(worn.sideways_m), 0.02);
    EXPECT_GT(worn.sideways_m * worn.left_end_low_m, 0.0) << "it drifts away from its worn rim";
  }
}

TEST(World, WornBobbinStartsRestingOnBothRims) {
  for (const std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    WorldSpec spec = spec_at({1.0, 2.0, 0.4});
    spec.worn_bobbin = true;
    spec.seed = seed;
    World world = World::create(spec);
    const Eigen::Vector3d start = world.truth().lab_T_object.translation();
    world.step(0.5);
    const Eigen::Vector3d rest = world.truth().lab_T_object.translation();
    EXPECT_LT((rest - start).norm(), 5e-4) << "seed " << seed;
    EXPECT_LT(world.truth().object_velocity_mps.norm(), 1e-3) << "seed " << seed;
  }
}

TEST(World, CommandedTurnTurnsTheBobbinAndEndsOffItsTarget) {
  const control::Pose2 start{0.0, 1.0, 0.0};
  const WorldSpec spec = spec_at(start);
  World world = World::create(spec);
  const double target_rad = 0.3 * 2.0;
  push(world, spec, 0.0, 2.0, 0.3);
  coast(world, 2.0);
  const double turned_rad = control::wrap_angle(world.truth().object.yaw_rad - start.yaw_rad);
  const double robot_turn_rad = control::wrap_angle(world.truth().base.yaw_rad - spec.robot_start.yaw_rad);
  std::cout << "turn commanded " << target_rad << " rad, made " << turned_rad << " rad (off by "
            << turned_rad - target_rad << " rad), robot slipped " << robot_turn_rad << " rad\n";
  EXPECT_NEAR(turned_rad, target_rad, 0.25 * target_rad);
  EXPECT_NEAR(robot_turn_rad, spec.profile.support_slip_per_turn * turned_rad, 0.01);
}

// The rims skid through a turn in place: below their friction (about 137 N m, world.hpp's
// ArmSpec) the arms only creep the bobbin round.
TEST(World, ArmsWeakerThanTheRimsFrictionCannotTurnTheBobbin) {
  const control::Pose2 start{0.0, 1.0, 0.0};
  WorldSpec spec = spec_at(start);
  spec.profile.arm_torque_nm = 100.0;
  World world = World::create(spec);
  push(world, spec, 0.0, 2.0, 0.3);
  EXPECT_LT(std::abs(control::wrap_angle(world.truth().object.yaw_rad - start.yaw_rad)), 0.05);
}

TEST(World, RobotWalkingAPlanEndsAtItsLastPose) {
  WorldSpec spec = spec_at({0.0, 3.0, 0.0});
  spec.robot_start = {-1.0, 0.0, 0.0};
  World world = World::create(spec);
  control::Command command;
  command.replan = true;
  for (int k = 1; k <= 6; ++k) {
    const control::Pose2 base{-1.0 + 0.15 * k, 0.02 * k, 0.05 * k};
    const bool left = k % 2 == 1;
    command.footsteps.push_back({left ? control::Side::left : control::Side::right,
                                 control::compose(base, {0.0, left ? 0.1 : -0.1, 0.0}), 0.5});
  }
  const control::Pose2 last{-1.0 + 0.15 * 6, 0.02 * 6, 0.05 * 6};
  command.footsteps.push_back({control::Side::left, control::compose(last, {0.0, 0.1, 0.0}), 0.5});
  world.apply(command);
  EXPECT_EQ(world.feedback().steps_left, 7);
  world.step(1.0);
  EXPECT_EQ(world.feedback().steps_left, 5);
  world.step(2.6);
  EXPECT_EQ(world.feedback().steps_left, 0);
  const control::Pose2 base = world.truth().base;
  EXPECT_NEAR(base.x_m, last.x_m, 1e-9);
  EXPECT_NEAR(base.y_m, last.y_m, 1e-9);
  EXPECT_NEAR(base.yaw_rad, last.yaw_rad, 1e-9);
  EXPECT_TRUE(world.truth().collisions.empty());
}

// The plan of RobotWalkingAPlanEndsAtItsLastPose: 0.92 m and 17 deg.
control::Command six_steps_from(const control::Pose2& start) {
  control::Command command;
  command.replan = true;
  for (int k = 1; k <= 6; ++k) {
    const control::Pose2 base = control::compose(start, {0.15 * k, 0.02 * k, 0.05 * k});
    const bool left = k % 2 == 1;
    command.footsteps.push_back({left ? control::Side::left : control::Side::right,
                                 control::compose(base, {0.0, left ? 0.1 : -0.1, 0.0}), 0.5});
  }
  return command;
}

TEST(World, OdometryWithoutErrorsFollowsTheBaseFromTheStart) {
  WorldSpec spec = spec_at({0.0, 3.0, 0.0});
  spec.robot_start = {-1.0, 0.5, 0.4};
  spec.odometry = {.scale_sigma = 0.0, .turn_gain_sigma = 0.0, .drift_rad_per_m_sigma = 0.0};
  World world = World::create(spec);
  EXPECT_EQ(world.feedback().odometry.x_m, 0.0);
  world.apply(six_steps_from(spec.robot_start));
  for (int tick = 0; tick < 200; ++tick) {
    world.step(kTickS);
    const control::Pose2 moved = control::relative(spec.robot_start, world.truth().base);
    const control::Pose2 odometry = world.feedback().odometry;
    ASSERT_NEAR(odometry.x_m, moved.x_m, 1e-9) << "tick " << tick;
    ASSERT_NEAR(odometry.y_m, moved.y_m, 1e-9) << "tick " << tick;
    ASSERT_NEAR(odometry.yaw_rad, moved.yaw_rad, 1e-9) << "tick " << tick;
  }
}

TEST(World, OdometryDriftsByAFewPercentOfTheWalkDrawnFromTheSeed) {
  double sum_error_m = 0.0;
  double largest_error_m = 0.0;
  constexpr int kSeeds = 20;
  for (int seed = 0; seed < kSeeds; ++seed) {
    WorldSpec spec = spec_at({0.0, 3.0, 0.0});
    spec.robot_start = {-1.0, 0.0, 0.0};
    spec.seed = static_cast<std::uint64_t>(seed);
    World world = World::create(spec);
    world.apply(six_steps_from(spec.robot_start));
    world.step(4.0);
    const control::Pose2 moved = control::relative(spec.robot_start, world.truth().base);
    const control::Pose2 odometry = world.feedback().odometry;
    const double error_m = std::hypot(odometry.x_m - moved.x_m, odometry.y_m - moved.y_m);
    sum_error_m += error_m;
    largest_error_m = std::max(largest_error_m, error_m);
  }
  const double walked_m = std::hypot(0.9, 0.12);
  std::cout << "odometry after " << walked_m << " m: mean error " << sum_error_m / kSeeds << " m, largest "
            << largest_error_m << " m\n";
  EXPECT_GT(sum_error_m / kSeeds, 0.002 * walked_m);  // it drifts
  EXPECT_LT(largest_error_m, 0.1 * walked_m);         // by a few percent
}

TEST(World, OdometryDoesNotSeeTheSupportFootSlipWhileTurningTheBobbin) {
  const control::Pose2 start{0.0, 1.0, 0.0};
  const WorldSpec spec = spec_at(start);
  World world = World::create(spec);
  push(world, spec, 0.0, 2.0, 0.3);
  const double slipped_rad = control::wrap_angle(world.truth().base.yaw_rad - spec.robot_start.yaw_rad);
  ASSERT_GT(std::abs(slipped_rad), 0.01);
  EXPECT_NEAR(world.feedback().odometry.yaw_rad, 0.0, 1e-9);
}

TEST(World, RobotWalkingIntoTheUnwinderCountsOneCollision) {
  WorldSpec spec = spec_at({0.0, -3.0, 0.0});
  // Beside the slot's open end (lab x = 4.1 m), walking along the side frame into it.
  spec.robot_start = {2.6, 0.6, 0.0};
  World world = World::create(spec);
  control::Command command;
  command.replan = true;
  command.footsteps = straight_footsteps(spec.profile, spec.robot_start, 1.5, 0.25);
  world.apply(command);
  world.step(8.0);
  const std::vector<Collision> collisions = world.truth().collisions;
  ASSERT_EQ(collisions.size(), 1u);
  EXPECT_EQ(collisions[0].what, "robot body");
  EXPECT_EQ(collisions[0].with.rfind("unwinder/", 0), 0u) << collisions[0].with;
  std::cout << "robot collision at " << collisions[0].time_s << " s: " << collisions[0].what << " with "
            << collisions[0].with << "\n";
}

// The bobbin 1.5 m in front of the slot, pushed at 0.3 m/s into it and on for a second
// against the chock by the robot standing 0.9 m behind its axle, walking no further than the
// slot's open end; then released.
Truth roll_into_slot(double offset_m, InsertionError& error, std::vector<Collision>& collisions) {
  const Eigen::Isometry3d lab_T_unwinder = WorldSpec{}.lab_T_unwinder;
  const control::Pose2 unwinder = control::floor_pose(lab_T_unwinder);
  const control::Pose2 start = control::compose(unwinder, {1.5, offset_m, std::numbers::pi});
  WorldSpec spec = spec_at(start);
  spec.profile.stance_distance_m = 0.9;
  spec.robot_start = stance_behind(spec.profile, start);
  World world = World::create(spec);
  const auto wall_start = std::chrono::steady_clock::now();
  push(world, spec, 0.3, 1.5 / 0.3 + 1.0, 0.0, 1.4);
  coast(world, 5.0);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const Truth truth = world.truth();
  std::cout << "physics real-time factor (bobbin, lab, unwinder, robot): " << truth.time_s / wall_s
            << " simulated s per wall s\n";
  error = world.insertion_error(lab_T_unwinder);
  collisions = truth.collisions;
  return truth;
}

TEST(World, BobbinRolledStraightIntoTheSlotStopsAtTheChock) {
  InsertionError error;
  std::vector<Collision> collisions;
  roll_into_slot(0.0, error, collisions);
  std::cout << "inserted: depth " << error.depth_m << " m, lateral " << error.lateral_m << " m, yaw " << error.yaw_rad
            << " rad\n";
  EXPECT_TRUE(error.in_slot);
  EXPECT_NEAR(error.depth_m, 0.0, 0.03);
  EXPECT_NEAR(error.lateral_m, 0.0, 0.01);
  EXPECT_NEAR(error.yaw_rad, 0.0, 0.02);
  EXPECT_TRUE(collisions.empty()) << collisions.front().what << " with " << collisions.front().with;
}

TEST(World, BobbinTwelveCentimetresOffCentreHitsASideFrame) {
  InsertionError error;
  std::vector<Collision> collisions;
  roll_into_slot(0.12, error, collisions);
  ASSERT_FALSE(collisions.empty());
  EXPECT_EQ(collisions[0].what, "bobbin");
  EXPECT_EQ(collisions[0].with.rfind("unwinder/", 0), 0u) << collisions[0].with;
  std::cout << "off-centre bobbin: " << collisions.size() << " collision(s), first with " << collisions[0].with
            << " at " << collisions[0].time_s << " s; axle at depth " << error.depth_m << " m\n";
}

TEST(World, InsertionErrorIsTheAxleInTheSlotsFrameWithTheYawModuloPi) {
  const Eigen::Isometry3d lab_T_unwinder = WorldSpec{}.lab_T_unwinder;
  const control::Pose2 unwinder = control::floor_pose(lab_T_unwinder);
  const World inserted = World::create(spec_at(control::compose(unwinder, {0.0, 0.03, std::numbers::pi + 0.05})));
  const InsertionError error = inserted.insertion_error(lab_T_unwinder);
  EXPECT_TRUE(error.in_slot);
  EXPECT_NEAR(error.lateral_m, 0.03, 1e-9);
  EXPECT_NEAR(error.depth_m, 0.0, 1e-9);
  EXPECT_NEAR(error.yaw_rad, 0.05, 1e-9);
  const World outside = World::create(spec_at(control::compose(unwinder, {1.0, 0.0, -0.1})));
  EXPECT_FALSE(outside.insertion_error(lab_T_unwinder).in_slot);
  EXPECT_NEAR(outside.insertion_error(lab_T_unwinder).yaw_rad, -0.1, 1e-9);
}

TEST(World, HandsCloseOnlyWithinReachAndLetGoOutOfIt) {
  const WorldSpec spec = spec_at({0.0, 0.0, 0.0});
  World world = World::create(spec);
  std::array<Eigen::Vector3d, 2> far = rim_grasp_points_o(spec.bobbin);
  far[1] = Eigen::Vector3d(0.64, -0.18, 0.0);  // the rim's front, beyond the right arm's reach
  world.apply(holding_command(far, 0.0, 0.0));
  EXPECT_EQ(world.feedback().holding, (std::array<bool, 2>{true, false}));
  const Truth truth = world.truth();
  EXPECT_TRUE(truth.hands[0].isApprox(truth.lab_T_object * far[0], 1e-12));
  EXPECT_NEAR((truth.hands[1] - truth.shoulders[1]).norm(), std::sqrt(0.5) * spec.profile.reach_m, 1e-12);
  EXPECT_NEAR(truth.shoulders[0].z(), spec.profile.shoulder_height_m, 1e-12);

  world.apply(holding_command(rim_grasp_points_o(spec.bobbin), 0.0, 0.0));
  EXPECT_EQ(world.feedback().holding, (std::array<bool, 2>{true, true}));
  control::Command walk_away = holding_command(rim_grasp_points_o(spec.bobbin), 0.0, 0.0);
  walk_away.replan = true;
  walk_away.footsteps = straight_footsteps(spec.profile, control::compose(spec.robot_start, {0.0, 0.0, std::numbers::pi}),
                                           1.0, 0.3);
  for (control::Footstep& step : walk_away.footsteps) step.foot.yaw_rad = spec.robot_start.yaw_rad;
  world.apply(walk_away);
  world.step(4.0);
  EXPECT_EQ(world.feedback().holding, (std::array<bool, 2>{false, false}));
}

TEST(World, RejectsATimeStepOutOfRangeNamingTheField) {
  WorldSpec spec = spec_at({0.0, 0.0, 0.0});
  spec.time_step_s = -0.001;
  try {
    World::create(spec);
    FAIL() << "a negative time step was accepted";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("time_step_s"), std::string::npos) << error.what();
  }
}

TEST(World, RejectsAnOdometryErrorThatIsNotANumberNamingTheField) {
  WorldSpec spec = spec_at({0.0, 0.0, 0.0});
  spec.odometry.turn_gain_sigma = std::nan("");
  try {
    World::create(spec);
    FAIL() << "a NaN odometry error was accepted";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("odometry.turn_gain_sigma"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace vkloco::sim
