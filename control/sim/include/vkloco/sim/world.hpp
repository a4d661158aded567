#pragma once
// The simulated world the controller drives (issue 10, DESIGN.md "Controller"): the 140 kg
// cable bobbin rolls on the lab's floor on MuJoCo, with friction and inertia, among the
// unwinder and the lab as static colliders; the robot is kinematic (vkloco/sim/walker.hpp)
// and its arms act on the bobbin through forces at the grasp points. What the physics gives
// is the imperfection the paper met: the bobbin rolls less or more than commanded (the arms'
// force limit, coasting after release), a worn bobbin drifts sideways, a turn ends off its
// target. The other object of the paper, the wheelbarrow (VI-C1), rolls on its wheel while
// the arms hold its grips up, and turns about its wheel's contact. The controller sees only
// feedback(); truth() is for rendering and judging.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "vkloco/control/interfaces.hpp"
#include "vkloco/control/mission.hpp"
#include "vkloco/control/pose2.hpp"
#include "vkloco/control/robot_profile.hpp"

namespace vkloco::sim {

// The cable bobbin (assets/models/README.md, "bobbin.glb"): frame at the axle's centre, y
// along the axle. Its collision shapes are the two rims and the hubs and axle as cylinders.
struct BobbinSpec {
  double rim_radius_m = 0.665;
  double rim_centre_y_m = 0.18;     // the rims' mid-planes at y = +-0.18 m
  double rim_thickness_m = 0.04;
  double hub_radius_m = 0.09;
  double hub_thickness_m = 0.07;
  double axle_radius_m = 0.03;
  double axle_half_length_m = 0.23;
  double mass_kg = 140.0;
  // The inertia is that of a full bobbin: the cable wound between the rims as a solid
  // cylinder of this radius and the rims' span, carrying the whole mass (rims, spokes and
  // hub of a 140 kg cable bobbin weigh little beside its cable). I_axle = m r^2 / 2.
  double winding_radius_m = 0.60;
  // A worn bobbin (WorldSpec::worn_bobbin): one rim this much smaller in radius. The bobbin
  // then rolls on a cone, tilted by atan(loss / rim span), and curves to the worn side on a
  // circle of radius about rim_radius * span / loss (48 m for 5 mm): the sideways drift of
  // the paper, from geometry and friction rather than scripted noise.
  double worn_radius_loss_m = 0.005;
};

// The wheelbarrow of the paper's mission VI-C1 (assets/models/README.md, "wheelbarrow.glb";
// tools/make_assets/wheelbarrow.cpp has the mesh): frame on the floor under its bounding box's
// centre, x towards the wheel, y left, z up; standing, it rests level on its wheel and two
// feet. Its collision shapes: the tray's bottom and four walls as boxes, the two frame tubes
// (grip to the wheel's fork) and the legs as capsules, the feet as boxes, the wheel a
// cylinder on a hinge about y. The mass is spread over the frame's shapes at one density
// (MuJoCo computes the inertia from them), the wheel's over its cylinder.
struct WheelbarrowSpec {
  // The tray: a trough flaring from its bottom to its rim, both centred on x = tray_centre_x_m.
  double tray_centre_x_m = 0.05;
  double tray_rim_length_m = 1.00;  // along x
  double tray_rim_width_m = 0.68;
  double tray_rim_z_m = 0.66;
  double tray_bottom_length_m = 0.50;
  double tray_bottom_width_m = 0.40;
  double tray_bottom_z_m = 0.43;
  double tray_wall_thickness_m = 0.015;
  // The frame: a tube each side from the grip's end over the grip's start down to the fork at
  // the wheel's axle (y = +-fork_y_m); the grips horizontal at y = +-grip_y_m, z = grip_z_m.
  double grip_end_x_m = -0.85;
  double grip_start_x_m = -0.65;
  double grip_y_m = 0.28;
  double grip_z_m = 0.56;
  double fork_y_m = 0.07;
  double tube_radius_m = 0.02;
  // The legs: from the feet up to the tubes at x = leg_top_x_m; the feet's soles on the floor,
  // centred on x = foot_x_m, y = +-foot_y_m.
  double leg_top_x_m = -0.30;
  double foot_x_m = -0.35;
  double foot_y_m = 0.24;
  double foot_length_m = 0.10;
  double foot_width_m = 0.06;
  double foot_height_m = 0.02;
  // The wheel: its axle along y at x = wheel_x_m, wheel_radius_m above the floor.
  double wheel_x_m = 0.65;
  double wheel_radius_m = 0.20;
  double wheel_width_m = 0.08;
  double mass_kg = 12.0;       // all of it (assets/missions/wheelbarrow.json), the wheel's included
  double wheel_mass_kg = 2.0;  // a tyre on a steel hub
  // How far the hands lift the points they hold above their resting height (their height
  // when it stands on its feet). The wheelbarrow tips about its wheel's contact: its feet
  // rise by the lift times their distance from the wheel over the hands' (5/7 with the hands
  // at the grips' middle), less the sag of the arms' lift spring under the grips' share of
  // the weight (ArmSpec).
  double grip_lift_m = 0.10;
};

// Friction of the steel rims on the concrete floor and on the steel unwinder, in MuJoCo's
// terms: sliding (Coulomb, dimensionless), torsional and rolling (a moment per newton of
// normal force, in metres). Rolling 0.005 m is a rolling resistance of 0.75 % at the rim's
// radius, a steel wheel on a dusty shop floor; torsional 0.01 m is a contact patch of a few cm.
struct FrictionSpec {
  double sliding = 0.5;
  double torsional_m = 0.01;
  double rolling_m = 0.005;
  // Each world draws its floor's coefficients from its seed, scaled by a factor uniform in
  // [1 - spread, 1 + spread]: no two floors are alike (0: exactly the values above).
  double spread = 0.1;
};

// The arms' impedance on the held object, saturated by the profile's arm_force_n and
// arm_torque_nm. Along the object's heading a damper tracks the commanded speed: nothing
// pulls the object back to where it should be, so it rolls less than commanded while it
// accelerates and more when it coasts. About the vertical a spring and damper track the
// commanded yaw rate's integral since the hands closed: a bobbin turns only by skidding its
// rims, so the spring must wind up past the rims' friction before it moves, and it stops
// short of its target by about that friction over the stiffness. The rims' friction is
// about (sliding * rim_centre_y_m + torsional_m) * m g, 137 N m for the defaults (a turn in
// place starts between 120 and 140 N m of arm torque): a profile's arm_torque_nm below it
// cannot turn a standing bobbin, only creep it round. The spring is too soft
// to hold a worn bobbin off its cone, as the paper's robot did not either. A held
// wheelbarrow stands on its wheel alone: the same damper takes its 12 kg to speed in a few
// ms, and it turns with hardly any friction, the wheel's contact staying put.
struct ArmSpec {
  double speed_gain_n_per_mps = 2000.0;         // about 0.1 s for the 200 kg of a rolling bobbin
  double yaw_stiffness_nm_per_rad = 1000.0;
  double yaw_rate_gain_nm_per_radps = 150.0;    // with the stiffness, damping 0.6 on 14 kg m^2
  // The wheelbarrow only: each hand holds its grip up with a vertical spring and damper to
  // WheelbarrowSpec::grip_lift_m above its resting height, saturated at half arm_force_n (the
  // other half is the other hand's). The grips carry about 45 N of a 12 kg wheelbarrow: the
  // spring sags 7.5 mm under it; the damper gives damping 0.6 on the 1.7 kg each grip moves
  // as the wheelbarrow tips about its wheel.
  double lift_stiffness_n_per_m = 3000.0;
  double lift_damping_n_per_mps = 85.0;
};

// The legs' odometry (control::RobotFeedback::odometry): the base's motion between two
// instants as the joints give it, integrated. It cannot see a support foot slip on the
// floor (the profile's support_slip_per_turn), and it is off by errors each world draws
// from its seed, normal with these deviations: a scale of the distance, a gain of the
// turns, and a heading drift per metre walked. A humanoid's kinematic odometry drifts by
// a few percent of the distance walked.
struct OdometrySpec {
  double scale_sigma = 0.02;
  double turn_gain_sigma = 0.02;
  double drift_rad_per_m_sigma = 0.01;  // about 0.6 deg per metre
};

struct WorldSpec {
  control::RobotProfile profile;
  // The object the robot handles: the world holds either the bobbin or the wheelbarrow.
  control::ObjectKind object = control::ObjectKind::bobbin;
  BobbinSpec bobbin;
  WheelbarrowSpec wheelbarrow;
  // The object's floor pose at the start: the bobbin upright, its axle horizontal, heading
  // along its rolling direction (control::rolling_floor_pose); the wheelbarrow standing on
  // its wheel and feet, its origin's floor point and the yaw of its x axis.
  control::Pose2 object_start{0.0, 0.0, 0.0};
  // The bobbin only: its roll angle about its axle at the start, and whether it is worn
  // (a worn wheelbarrow is refused).
  double bobbin_roll_rad = 0.0;
  bool worn_bobbin = false;
  // The unwinder in the lab (engine/sensor/scenarios_static.cpp): its slot opening towards
  // the lab's centre.
  Eigen::Isometry3d lab_T_unwinder =
      Eigen::Translation3d(4.6, 0.0, 0.0) * Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ());
  control::Pose2 robot_start{0.0, 0.0, 0.0};
  FrictionSpec friction;
  ArmSpec arms;
  OdometrySpec odometry;
  // Draws the floor's friction within FrictionSpec::spread, which rim is worn and the
  // odometry's errors.
  std::uint64_t seed = 0;
  double time_step_s = 0.002;
  // A collision episode ends after this long without contact: a rim rubbing along a side
  // frame, making and breaking contact, counts once.
  double collision_gap_s = 0.25;
};

// One collision episode: when it began and the first two things that touched.
struct Collision {
  double time_s = 0.0;
  std::string what;  // "robot body", "robot left_foot", "robot right_foot", "bobbin", "wheelbarrow"
  std::string with;  // the static box, "unwinder/side_plate_left", "lab/pillar2", ...
};

// The world's ground truth at one instant, in the lab's frame.
struct Truth {
  double time_s = 0.0;
  Eigen::Isometry3d lab_T_object = Eigen::Isometry3d::Identity();
  // control::rolling_floor_pose about its axle (the wheelbarrow's: its wheel's): its origin
  // on the floor, heading across the axle (the wheelbarrow's x axis, however its grips tip).
  control::Pose2 object;
  // Its origin's velocity and its angular velocity.
  Eigen::Vector3d object_velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d object_angular_velocity_radps = Eigen::Vector3d::Zero();
  // The bobbin's rotation about its own axle since the start, the wheelbarrow's wheel's on
  // its axle (positive rolling forward).
  double object_roll_rad = 0.0;
  control::Pose2 base;
  std::array<control::Pose2, 2> feet;  // left, right
  // The arms (left, right), for rendering them: each shoulder joint, and each hand on its
  // grasp point while holding, else resting half the reach ahead of and below its shoulder.
  std::array<Eigen::Vector3d, 2> shoulders{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<Eigen::Vector3d, 2> hands{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<bool, 2> holding{false, false};
  Eigen::Isometry3d w_T_c = Eigen::Isometry3d::Identity();
  std::vector<Collision> collisions;  // every episode so far, in order
};

// The bobbin against the unwinder's slot, in the unwinder's frame.
struct InsertionError {
  double lateral_m = 0.0;  // the axle's centre off the slot's centre line (+y)
  double depth_m = 0.0;    // the axle's centre along the slot from the inserted pose (+x: out)
  double yaw_rad = 0.0;    // the axle's yaw against the slot's cross direction, in (-pi/2, pi/2]
  bool in_slot = false;    // the axle's centre between the side frames, portal and open end
};

class World {
 public:
  // Builds the MuJoCo model (an MJCF string loaded through MuJoCo's virtual file system) and
  // places the object and the robot. vkloco::Error naming the field for a spec out of range,
  // or with MuJoCo's message when it refuses the model.
  static World create(const WorldSpec& spec);
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;
  ~World();

  // Takes the controller's command: a replan replaces the steps after the current one; the
  // hands close on their grasp points (each within reach of its shoulder) or open. While both
  // hold, the arms push and turn the object (ArmSpec) and hold a wheelbarrow's grips up.
  void apply(const control::Command& command);
  // Advances by dt_s in substeps of the spec's time step (rounded to a whole number of them).
  void step(double dt_s);

  control::RobotFeedback feedback() const;
  Truth truth() const;
  // The bobbin's; vkloco::Error in a wheelbarrow's world, which has nothing to insert.
  InsertionError insertion_error(const Eigen::Isometry3d& lab_T_unwinder) const;
  // The floor's friction this world drew from its seed.
  const FrictionSpec& friction() const;

 private:
  struct State;
  explicit World(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace vkloco::sim
