// The wheelbarrow's world (paper VI-C1: grasp its handles, forward 0.5 m, turn 30 deg,
// forward 0.5 m): it stands on its wheel and feet, the arms lift its grips, push and turn it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>

#include "sim/sim_fixtures.hpp"
#include "vkloco/error.hpp"
#include "vkloco/sim/world.hpp"

namespace vkloco::sim {
namespace {

using namespace testing;

constexpr double kTickS = 0.02;  // the controller's tick in these tests
constexpr double kDegree = std::numbers::pi / 180.0;

// A robot bent over the handles, as HRP-2KAI was in the paper: test_profile() with its
// shoulders at 1.0 m. Standing shoulders (1.35 m here, 1.30-1.40 m in assets/profiles) are
// 0.79 m above grips 0.56 m off the floor, beyond a 0.75 m reach.
control::RobotProfile crouched_profile() {
  control::RobotProfile p = test_profile();
  p.shoulder_height_m = 1.0;
  return p;
}

// The hands on the middle of the grips (left hand on the +y grip).
std::array<Eigen::Vector3d, 2> grip_points_o(const WheelbarrowSpec& w) {
  const double x = 0.5 * (w.grip_end_x_m + w.grip_start_x_m);
  return {Eigen::Vector3d(x, w.grip_y_m, w.grip_z_m), Eigen::Vector3d(x, -w.grip_y_m, w.grip_z_m)};
}

// The robot's base this far behind the grips' middle, facing along the wheelbarrow.
constexpr double kStanceBehindGripsM = 0.35;

WorldSpec wheelbarrow_at(const control::Pose2& start) {
  WorldSpec spec;
  spec.object = control::ObjectKind::wheelbarrow;
  spec.profile = crouched_profile();
  spec.object_start = start;
  const double grips_x = grip_points_o(spec.wheelbarrow)[0].x();
  spec.robot_start = control::compose(start, {grips_x - kStanceBehindGripsM, 0.0, 0.0});
  return spec;
}

// How high the lower foot's sole is above the floor: the lowest corner of the two soles.
double feet_clearance_m(const Truth& truth, const WheelbarrowSpec& w) {
  double lowest_m = std::numeric_limits<double>::infinity();
  for (const double y : {w.foot_y_m, -w.foot_y_m}) {
    for (const double dx : {-0.5, 0.5}) {
      for (const double dy : {-0.5, 0.5}) {
        const Eigen::Vector3d corner(w.foot_x_m + dx * w.foot_length_m, y + dy * w.foot_width_m, 0.0);
        lowest_m = std::min(lowest_m, (truth.lab_T_object * corner).z());
      }
    }
  }
  return lowest_m;
}

double axle_height_m(const Truth& truth, const WheelbarrowSpec& w) {
  return (truth.lab_T_object * Eigen::Vector3d(w.wheel_x_m, 0.0, w.wheel_radius_m)).z();
}

// The floor point under the wheel's axle, where it touches the floor.
Eigen::Vector2d wheel_contact(const Truth& truth, const WheelbarrowSpec& w) {
  return (truth.lab_T_object * Eigen::Vector3d(w.wheel_x_m, 0.0, w.wheel_radius_m)).head<2>();
}

Eigen::Vector2d grips_middle(const Truth& truth, const WheelbarrowSpec& w) {
  const std::array<Eigen::Vector3d, 2> grips = grip_points_o(w);
  return (truth.lab_T_object * (0.5 * (grips[0] + grips[1]))).head<2>();
}

// Holds the grips for duration_s with the arms imposing speed_mps and yaw_rate_radps, the
// robot walking `footsteps` (none: standing).
void hold(World& world, const WorldSpec& spec, double duration_s, double speed_mps = 0.0, double yaw_rate_radps = 0.0,
          const std::vector<control::Footstep>& footsteps = {}) {
  control::Command command = holding_command(grip_points_o(spec.wheelbarrow), speed_mps, yaw_rate_radps);
  command.replan = !footsteps.empty();
  command.footsteps = footsteps;
  world.apply(command);
  command.replan = false;
  for (double t = 0.0; t < duration_s - 1e-9; t += kTickS) {
    world.apply(command);
    world.step(kTickS);
  }
}

// Grasps and holds still until the grips are up.
World lifted(const WorldSpec& spec) {
  World world = World::create(spec);
  hold(world, spec, 1.0);
  return world;
}

// Footsteps keeping the robot's base where it stands relative to the wheelbarrow while that
// turns by turn_rad at yaw_rate_radps about its wheel's contact: a step per step_duration_s.
std::vector<control::Footstep> footsteps_round_the_wheel(const WorldSpec& spec, const Truth& truth, double turn_rad,
                                                         double yaw_rate_radps) {
  const Eigen::Vector2d contact = wheel_contact(truth, spec.wheelbarrow);
  const control::Pose2 pivot{contact.x(), contact.y(), truth.object.yaw_rad};
  const control::Pose2 base_in_pivot = control::relative(pivot, truth.base);
  const double step_s = spec.profile.step_duration_s;
  const int steps = static_cast<int>(std::ceil(turn_rad / (yaw_rate_radps * step_s)));
  std::vector<control::Footstep> plan;
  for (int k = 1; k <= steps + 1; ++k) {
    const double turned_rad = std::min(k, steps) * yaw_rate_radps * step_s;
    const control::Pose2 base =
        control::compose({pivot.x_m, pivot.y_m, pivot.yaw_rad + std::min(turned_rad, turn_rad)}, base_in_pivot);
    const bool left = k % 2 == 1;
    plan.push_back({left ? control::Side::left : control::Side::right,
                    control::compose(base, {0.0, (left ? 0.5 : -0.5) * spec.profile.step_width_m, 0.0}), step_s});
  }
  return plan;
}

TEST(Wheelbarrow, StandsStillOnItsWheelAndFeet) {
  const WorldSpec spec = wheelbarrow_at({1.0, -2.0, 0.7});
  World world = World::create(spec);
  const Truth start = world.truth();
  world.step(2.0);
  const Truth rest = world.truth();
  const double moved_m = (rest.lab_T_object.translation() - start.lab_T_object.translation()).norm();
  const double tipped_rad = Eigen::AngleAxisd(start.lab_T_object.linear().transpose() * rest.lab_T_object.linear()).angle();
  std::cout << "at rest over 2 s: moved " << moved_m << " m, tipped " << tipped_rad << " rad, feet "
            << feet_clearance_m(rest, spec.wheelbarrow) << " m above the floor, axle at "
            << axle_height_m(rest, spec.wheelbarrow) << " m\n";
  EXPECT_LT(moved_m, 1e-3);
  EXPECT_LT(tipped_rad, 1e-3);
  EXPECT_NEAR(feet_clearance_m(rest, spec.wheelbarrow), 0.0, 1e-3);
  EXPECT_NEAR(axle_height_m(rest, spec.wheelbarrow), spec.wheelbarrow.wheel_radius_m, 1e-3);
  EXPECT_LT(rest.object_velocity_mps.norm(), 1e-3);
  // Its floor pose: the origin's floor point and its x axis's yaw.
  EXPECT_NEAR(rest.object.x_m, spec.object_start.x_m, 1e-3);
  EXPECT_NEAR(rest.object.y_m, spec.object_start.y_m, 1e-3);
  EXPECT_NEAR(rest.object.yaw_rad, spec.object_start.yaw_rad, 1e-3);
  EXPECT_TRUE(rest.collisions.empty());
}

// The grips lifted 10 cm tip it about its wheel: its feet, 5/7 of the grips' distance from
// the wheel, rise by 5/7 of the lift less the arms' sag under the grips' share of its weight.
TEST(Wheelbarrow, HeldItsFeetLeaveTheFloorAndItStandsOnItsWheel) {
  const WorldSpec spec = wheelbarrow_at({1.0, -2.0, 0.7});
  const World world = lifted(spec);
  const Truth held = world.truth();
  const WheelbarrowSpec& w = spec.wheelbarrow;
  const std::array<Eigen::Vector3d, 2> grips = grip_points_o(w);
  const double grip_rise_m = (held.lab_T_object * grips[0]).z() - grips[0].z();
  const double feet_m = feet_clearance_m(held, w);
  std::cout << "held: grips up " << grip_rise_m << " m (lift " << w.grip_lift_m << " m), feet " << feet_m
            << " m off the floor, axle at " << axle_height_m(held, w) << " m\n";
  EXPECT_EQ(world.feedback().holding, (std::array<bool, 2>{true, true}));
  EXPECT_GT(feet_m, 0.04);
  EXPECT_LT(feet_m, w.grip_lift_m);
  EXPECT_NEAR(axle_height_m(held, w), w.wheel_radius_m, 2e-3);
  EXPECT_LT(held.object_velocity_mps.norm(), 0.01);
  EXPECT_NEAR(held.object.yaw_rad, spec.object_start.yaw_rad, 1e-3) << "its heading, however its grips tip";
}

// The grips carry about 45 N of its weight (the lift spring's measured sag, 7.6 mm at
// 3000 N/m a hand): arms saturating at 40 N leave it on its feet.
TEST(Wheelbarrow, ArmsWeakerThanTheGripsLoadCannotLiftIt) {
  WorldSpec spec = wheelbarrow_at({1.0, -2.0, 0.7});
  spec.profile.arm_force_n = 40.0;
  const World world = lifted(spec);
  EXPECT_EQ(world.feedback().holding, (std::array<bool, 2>{true, true}));
  EXPECT_NEAR(feet_clearance_m(world.truth(), spec.wheelbarrow), 0.0, 1e-3);
}

TEST(Wheelbarrow, ReleasedItStandsOnItsFeetAgain) {
  const WorldSpec spec = wheelbarrow_at({1.0, -2.0, 0.7});
  World world = lifted(spec);
  const Truth held = world.truth();
  world.apply(control::Command{});
  world.step(1.5);
  const Truth released = world.truth();
  std::cout << "released: feet from " << feet_clearance_m(held, spec.wheelbarrow) << " m to "
            << feet_clearance_m(released, spec.wheelbarrow) << " m off the floor\n";
  EXPECT_EQ(world.feedback().holding, (std::array<bool, 2>{false, false}));
  EXPECT_NEAR(feet_clearance_m(released, spec.wheelbarrow), 0.0, 1e-3);
  EXPECT_LT(released.object_velocity_mps.norm(), 1e-3);
}

// Paper VI-C1's first push: forward 0.5 m, the robot walking behind.
TEST(Wheelbarrow, PushedAtTwentyCentimetresPerSecondItRollsHalfAMetreStraight) {
  const WorldSpec spec = wheelbarrow_at({2.0, 1.0, -0.4});
  World world = lifted(spec);
  const Truth start = world.truth();
  hold(world, spec, 2.5, 0.2, 0.0, straight_footsteps(spec.profile, start.base, 0.5, 0.2));
  const Truth pushed = world.truth();
  const control::Pose2 moved = control::relative(start.object, pushed.object);
  const double heading_deg = control::wrap_angle(pushed.object.yaw_rad - start.object.yaw_rad) / kDegree;
  const double wheel_turn_rad = pushed.object_roll_rad - start.object_roll_rad;
  std::cout << "pushed 0.2 m/s for 2.5 s: " << moved.x_m << " m forward, " << moved.y_m << " m sideways, heading "
            << heading_deg << " deg, wheel turned " << wheel_turn_rad << " rad (no slip "
            << moved.x_m / spec.wheelbarrow.wheel_radius_m << "), feet " << feet_clearance_m(pushed, spec.wheelbarrow)
            << " m up\n";
  EXPECT_EQ(world.feedback().holding, (std::array<bool, 2>{true, true}));
  EXPECT_NEAR(moved.x_m, 0.5, 0.15 * 0.5);
  EXPECT_LT(std::abs(heading_deg), 2.0);
  EXPECT_LT(std::abs(moved.y_m), 0.01);
  EXPECT_NEAR(wheel_turn_rad, moved.x_m / spec.wheelbarrow.wheel_radius_m, 0.03 * moved.x_m / spec.wheelbarrow.wheel_radius_m);
  EXPECT_GT(feet_clearance_m(pushed, spec.wheelbarrow), 0.02);
  EXPECT_TRUE(pushed.collisions.empty()) << pushed.collisions.front().what << " with " << pushed.collisions.front().with;
}

// Paper VI-C1's turn: 30 deg at 10 deg/s, the robot stepping round with the grips, which
// swing about the wheel's contact.
TEST(Wheelbarrow, TurnedThirtyDegreesItPivotsOnItsWheel) {
  const WorldSpec spec = wheelbarrow_at({-1.0, 1.5, 2.0});
  World world = lifted(spec);
  const Truth start = world.truth();
  const double turn_rad = 30.0 * kDegree;
  const double rate_radps = 10.0 * kDegree;
  hold(world, spec, turn_rad / rate_radps, 0.0, rate_radps,
       footsteps_round_the_wheel(spec, start, turn_rad, rate_radps));
  hold(world, spec, 1.0);
  const Truth turned = world.truth();
  const double turned_deg = control::wrap_angle(turned.object.yaw_rad - start.object.yaw_rad) / kDegree;
  const double wheel_moved_m = (wheel_contact(turned, spec.wheelbarrow) - wheel_contact(start, spec.wheelbarrow)).norm();
  const double grips_moved_m = (grips_middle(turned, spec.wheelbarrow) - grips_middle(start, spec.wheelbarrow)).norm();
  std::cout << "turn commanded 30 deg at 10 deg/s: made " << turned_deg << " deg; the wheel's contact moved "
            << wheel_moved_m << " m, the grips " << grips_moved_m << " m\n";
  EXPECT_EQ(world.feedback().holding, (std::array<bool, 2>{true, true}));
  EXPECT_NEAR(turned_deg, 30.0, 6.0);
  EXPECT_LT(wheel_moved_m, 0.25 * grips_moved_m);
  EXPECT_TRUE(turned.collisions.empty()) << turned.collisions.front().what << " with " << turned.collisions.front().with;
}

TEST(Wheelbarrow, GripsOutOfReachLetGoAndItSetsDownOnItsFeet) {
  const WorldSpec spec = wheelbarrow_at({0.0, 0.0, 0.0});
  World world = lifted(spec);
  ASSERT_EQ(world.feedback().holding, (std::array<bool, 2>{true, true}));
  std::vector<control::Footstep> away =
      straight_footsteps(spec.profile, control::compose(world.truth().base, {0.0, 0.0, std::numbers::pi}), 1.0, 0.3);
  for (control::Footstep& step : away) step.foot.yaw_rad = spec.robot_start.yaw_rad;
  hold(world, spec, 5.0, 0.0, 0.0, away);
  EXPECT_EQ(world.feedback().holding, (std::array<bool, 2>{false, false}));
  EXPECT_NEAR(feet_clearance_m(world.truth(), spec.wheelbarrow), 0.0, 1e-3);
}

TEST(Wheelbarrow, HandsOfAStandingRobotDoNotReachTheGrips) {
  WorldSpec spec = wheelbarrow_at({0.0, 0.0, 0.0});
  spec.profile = test_profile();
  World world = World::create(spec);
  world.apply(holding_command(grip_points_o(spec.wheelbarrow), 0.0, 0.0));
  EXPECT_EQ(world.feedback().holding, (std::array<bool, 2>{false, false}));
}

// The pillar lab/pillar0 (x -3.2 to -2.8 m, y -2.7 to -2.3 m) 15 cm in front of its wheel,
// which reaches 30 cm further forward than its tray and touches first: the wheel's body
// counts as the wheelbarrow's.
TEST(Wheelbarrow, PushedIntoAPillarItCollidesAsTheWheelbarrow) {
  const WorldSpec spec = wheelbarrow_at({-4.2, -2.5, 0.0});
  World world = lifted(spec);
  hold(world, spec, 2.5, 0.2, 0.0, straight_footsteps(spec.profile, world.truth().base, 0.5, 0.2));
  const std::vector<Collision> collisions = world.truth().collisions;
  ASSERT_EQ(collisions.size(), 1u);
  EXPECT_EQ(collisions[0].what, "wheelbarrow");
  EXPECT_EQ(collisions[0].with, "lab/pillar0");
  std::cout << "wheelbarrow collision at " << collisions[0].time_s << " s with " << collisions[0].with << "\n";
}

TEST(Wheelbarrow, HasNoInsertionError) {
  const WorldSpec spec = wheelbarrow_at({0.0, 0.0, 0.0});
  const World world = World::create(spec);
  EXPECT_THROW(world.insertion_error(spec.lab_T_unwinder), Error);
}

TEST(Wheelbarrow, RejectsAWheelHeavierThanTheWheelbarrowNamingTheField) {
  WorldSpec spec = wheelbarrow_at({0.0, 0.0, 0.0});
  spec.wheelbarrow.wheel_mass_kg = 13.0;
  try {
    World::create(spec);
    FAIL() << "a 13 kg wheel on a 12 kg wheelbarrow was accepted";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("wheelbarrow.wheel_mass_kg"), std::string::npos) << error.what();
  }
}

TEST(Wheelbarrow, RejectsAWornWheelbarrow) {
  WorldSpec spec = wheelbarrow_at({0.0, 0.0, 0.0});
  spec.worn_bobbin = true;
  try {
    World::create(spec);
    FAIL() << "a worn wheelbarrow was accepted";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("worn_bobbin"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace vkloco::sim
