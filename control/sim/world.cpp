#include "vkloco/sim/world.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <sstream>

#include "mjcf.hpp"
#include "vkloco/control/grasp.hpp"
#include "vkloco/error.hpp"
#include "vkloco/sim/scene.hpp"
#include "vkloco/sim/walker.hpp"

namespace vkloco::sim {

namespace {

using control::Pose2;
using control::Side;

constexpr std::array<Side, 2> kSides{Side::left, Side::right};

struct ModelDeleter {
  void operator()(mjModel* model) const { mj_deleteModel(model); }
};
struct DataDeleter {
  void operator()(mjData* data) const { mj_deleteData(data); }
};

void require(bool ok, const std::string& field, const std::string& expected, double value) {
  if (ok) return;
  std::ostringstream message;
  message << "sim::WorldSpec: " << field << " must be " << expected << ", got " << value;
  throw Error(message.str());
}

void validate_bobbin(const WorldSpec& spec) {
  const BobbinSpec& b = spec.bobbin;
  require(b.mass_kg > 0.0, "bobbin.mass_kg", "> 0", b.mass_kg);
  require(b.rim_radius_m > 0.0, "bobbin.rim_radius_m", "> 0", b.rim_radius_m);
  require(b.rim_thickness_m > 0.0, "bobbin.rim_thickness_m", "> 0", b.rim_thickness_m);
  require(b.rim_centre_y_m > b.rim_thickness_m / 2.0, "bobbin.rim_centre_y_m", "> half the rim's thickness",
          b.rim_centre_y_m);
  require(b.winding_radius_m > 0.0 && b.winding_radius_m <= b.rim_radius_m, "bobbin.winding_radius_m",
          "in (0, rim_radius_m]", b.winding_radius_m);
  require(b.hub_radius_m > 0.0 && b.hub_radius_m < b.rim_radius_m, "bobbin.hub_radius_m", "in (0, rim_radius_m)",
          b.hub_radius_m);
  require(b.axle_radius_m > 0.0 && b.axle_radius_m < b.rim_radius_m, "bobbin.axle_radius_m",
          "in (0, rim_radius_m)", b.axle_radius_m);
  require(!spec.worn_bobbin || (b.worn_radius_loss_m > 0.0 && b.worn_radius_loss_m < 0.1 * b.rim_radius_m),
          "bobbin.worn_radius_loss_m", "in (0, rim_radius_m / 10) for a worn bobbin", b.worn_radius_loss_m);
}

void validate_wheelbarrow(const WorldSpec& spec) {
  if (spec.worn_bobbin) throw Error("sim::WorldSpec: worn_bobbin must be false for a wheelbarrow, got true");
  const WheelbarrowSpec& w = spec.wheelbarrow;
  require(w.mass_kg > 0.0, "wheelbarrow.mass_kg", "> 0", w.mass_kg);
  require(w.wheel_mass_kg > 0.0 && w.wheel_mass_kg < w.mass_kg, "wheelbarrow.wheel_mass_kg", "in (0, mass_kg)",
          w.wheel_mass_kg);
  require(w.wheel_radius_m > 0.0, "wheelbarrow.wheel_radius_m", "> 0", w.wheel_radius_m);
  require(w.wheel_width_m > 0.0, "wheelbarrow.wheel_width_m", "> 0", w.wheel_width_m);
  require(w.tube_radius_m > 0.0, "wheelbarrow.tube_radius_m", "> 0", w.tube_radius_m);
  require(w.fork_y_m >= 0.5 * w.wheel_width_m + w.tube_radius_m, "wheelbarrow.fork_y_m",
          ">= half the wheel's width plus the tube's radius (the tubes clear the wheel)", w.fork_y_m);
  require(w.tray_wall_thickness_m > 0.0, "wheelbarrow.tray_wall_thickness_m", "> 0", w.tray_wall_thickness_m);
  require(w.tray_bottom_length_m > 0.0, "wheelbarrow.tray_bottom_length_m", "> 0", w.tray_bottom_length_m);
  require(w.tray_bottom_width_m > 0.0, "wheelbarrow.tray_bottom_width_m", "> 0", w.tray_bottom_width_m);
  require(w.tray_rim_length_m > 0.0, "wheelbarrow.tray_rim_length_m", "> 0", w.tray_rim_length_m);
  require(w.tray_rim_width_m > 0.0, "wheelbarrow.tray_rim_width_m", "> 0", w.tray_rim_width_m);
  require(w.tray_bottom_z_m > w.tray_wall_thickness_m, "wheelbarrow.tray_bottom_z_m", "> tray_wall_thickness_m",
          w.tray_bottom_z_m);
  require(w.tray_rim_z_m > w.tray_bottom_z_m, "wheelbarrow.tray_rim_z_m", "> tray_bottom_z_m", w.tray_rim_z_m);
  require(w.grip_end_x_m < w.grip_start_x_m, "wheelbarrow.grip_end_x_m", "< grip_start_x_m", w.grip_end_x_m);
  require(w.grip_z_m > w.tube_radius_m, "wheelbarrow.grip_z_m", "> tube_radius_m", w.grip_z_m);
  require(w.leg_top_x_m > w.grip_start_x_m && w.leg_top_x_m < w.wheel_x_m, "wheelbarrow.leg_top_x_m",
          "between grip_start_x_m and wheel_x_m", w.leg_top_x_m);
  // Behind the wheel and ahead of the grips, or it would not stand on them.
  require(w.foot_x_m > w.grip_start_x_m && w.foot_x_m < w.wheel_x_m - w.wheel_radius_m, "wheelbarrow.foot_x_m",
          "between grip_start_x_m and wheel_x_m - wheel_radius_m", w.foot_x_m);
  require(w.foot_y_m > 0.0, "wheelbarrow.foot_y_m", "> 0", w.foot_y_m);
  require(w.foot_length_m > 0.0, "wheelbarrow.foot_length_m", "> 0", w.foot_length_m);
  require(w.foot_width_m > 0.0, "wheelbarrow.foot_width_m", "> 0", w.foot_width_m);
  require(w.foot_height_m > 0.0, "wheelbarrow.foot_height_m", "> 0", w.foot_height_m);
  require(w.grip_lift_m >= 0.0, "wheelbarrow.grip_lift_m", ">= 0", w.grip_lift_m);
}

void validate(const WorldSpec& spec) {
  const control::RobotProfile& p = spec.profile;
  require(spec.time_step_s > 0.0 && spec.time_step_s <= 0.01, "time_step_s", "in (0, 0.01] s", spec.time_step_s);
  require(spec.collision_gap_s >= 0.0, "collision_gap_s", ">= 0", spec.collision_gap_s);
  if (spec.object == control::ObjectKind::bobbin) {
    validate_bobbin(spec);
  } else {
    validate_wheelbarrow(spec);
  }
  const FrictionSpec& f = spec.friction;
  require(f.sliding > 0.0, "friction.sliding", "> 0", f.sliding);
  require(f.torsional_m >= 0.0, "friction.torsional_m", ">= 0", f.torsional_m);
  require(f.rolling_m >= 0.0, "friction.rolling_m", ">= 0", f.rolling_m);
  require(f.spread >= 0.0 && f.spread < 1.0, "friction.spread", "in [0, 1)", f.spread);
  const OdometrySpec& o = spec.odometry;
  require(o.scale_sigma >= 0.0 && o.scale_sigma < 0.2, "odometry.scale_sigma", "in [0, 0.2)", o.scale_sigma);
  require(o.turn_gain_sigma >= 0.0 && o.turn_gain_sigma < 0.2, "odometry.turn_gain_sigma", "in [0, 0.2)",
          o.turn_gain_sigma);
  require(o.drift_rad_per_m_sigma >= 0.0 && std::isfinite(o.drift_rad_per_m_sigma), "odometry.drift_rad_per_m_sigma",
          "finite and >= 0", o.drift_rad_per_m_sigma);
  require(spec.arms.speed_gain_n_per_mps >= 0.0, "arms.speed_gain_n_per_mps", ">= 0", spec.arms.speed_gain_n_per_mps);
  require(spec.arms.yaw_stiffness_nm_per_rad >= 0.0, "arms.yaw_stiffness_nm_per_rad", ">= 0",
          spec.arms.yaw_stiffness_nm_per_rad);
  require(spec.arms.yaw_rate_gain_nm_per_radps >= 0.0, "arms.yaw_rate_gain_nm_per_radps", ">= 0",
          spec.arms.yaw_rate_gain_nm_per_radps);
  require(spec.arms.lift_stiffness_n_per_m >= 0.0, "arms.lift_stiffness_n_per_m", ">= 0",
          spec.arms.lift_stiffness_n_per_m);
  require(spec.arms.lift_damping_n_per_mps >= 0.0, "arms.lift_damping_n_per_mps", ">= 0",
          spec.arms.lift_damping_n_per_mps);
  require(p.reach_m > 0.0, "profile.reach_m", "> 0", p.reach_m);
  require(p.arm_force_n >= 0.0, "profile.arm_force_n", ">= 0", p.arm_force_n);
  require(p.arm_torque_nm >= 0.0, "profile.arm_torque_nm", ">= 0", p.arm_torque_nm);
  require(p.camera_height_m > 0.0, "profile.camera_height_m", "> 0", p.camera_height_m);
  require(p.body_radius_m >= 0.0, "profile.body_radius_m", ">= 0", p.body_radius_m);
  require(p.foot_length_m >= 0.0, "profile.foot_length_m", ">= 0", p.foot_length_m);
  require(p.foot_width_m >= 0.0, "profile.foot_width_m", ">= 0", p.foot_width_m);
}

// The seed's draw: the floor's friction within its spread, which rim is worn, the odometry's errors.
// The odometry's errors (OdometrySpec).
struct OdometryErrors {
  double scale = 1.0;
  double turn_gain = 1.0;
  double drift_rad_per_m = 0.0;
};

struct SeededDraw {
  FrictionSpec friction;
  bool left_rim_worn = false;
  OdometryErrors odometry;
};

SeededDraw draw(const WorldSpec& spec) {
  std::mt19937_64 random(spec.seed);
  std::uniform_real_distribution<double> factor(1.0 - spec.friction.spread, 1.0 + spec.friction.spread);
  SeededDraw result{spec.friction, false};
  result.friction.sliding *= factor(random);
  result.friction.torsional_m *= factor(random);
  result.friction.rolling_m *= factor(random);
  result.left_rim_worn = std::bernoulli_distribution(0.5)(random);
  // Drawn last, so that the floor and the rim are what they were before odometry existed.
  std::normal_distribution<double> normal(0.0, 1.0);
  result.odometry.scale = 1.0 + spec.odometry.scale_sigma * normal(random);
  result.odometry.turn_gain = 1.0 + spec.odometry.turn_gain_sigma * normal(random);
  result.odometry.drift_rad_per_m = spec.odometry.drift_rad_per_m_sigma * normal(random);
  return result;
}

// The bobbin upright on the floor: yaw, then the tilt of a worn bobbin's cone about its
// heading (the worn rim down), then its roll about its axle.
BobbinBuild place_bobbin(const WorldSpec& spec, bool left_rim_worn) {
  const BobbinSpec& b = spec.bobbin;
  const double loss_m = spec.worn_bobbin ? b.worn_radius_loss_m : 0.0;
  BobbinBuild build{b.rim_radius_m - (left_rim_worn ? loss_m : 0.0), b.rim_radius_m - (left_rim_worn ? 0.0 : loss_m),
                    Eigen::Isometry3d::Identity()};
  // Negative about the heading tips the +y (left) end of the axle down.
  const double tilt_rad = std::atan2(build.left_rim_radius_m - build.right_rim_radius_m, 2.0 * b.rim_centre_y_m);
  const double axle_height_m = 0.5 * (build.left_rim_radius_m + build.right_rim_radius_m) * std::cos(tilt_rad);
  build.lab_T_bobbin = control::to_isometry(spec.object_start, axle_height_m);
  build.lab_T_bobbin.rotate(Eigen::AngleAxisd(tilt_rad, Eigen::Vector3d::UnitX()));
  build.lab_T_bobbin.rotate(Eigen::AngleAxisd(spec.bobbin_roll_rad, Eigen::Vector3d::UnitY()));
  return build;
}

// A collision episode between a mover ("robot", the object) and a static object.
struct Episode {
  bool active = false;
  double last_contact_s = 0.0;
};

struct Touch {
  std::string what;
  std::string with;
};

}  // namespace

struct World::State {
  WorldSpec spec;
  FrictionSpec friction;
  std::vector<StaticBox> boxes;
  std::unique_ptr<mjModel, ModelDeleter> model;
  std::unique_ptr<mjData, DataDeleter> data;
  // "bobbin" or "wheelbarrow": its MuJoCo body and what touched in its collisions.
  std::string object_name;
  int object_body = -1;
  int object_qpos = 0;
  int object_qvel = 0;
  // Its centre of mass in its own frame, where MuJoCo applies the arms' wrench.
  Eigen::Vector3d com_o = Eigen::Vector3d::Zero();
  int wheel_qpos = -1;  // the wheelbarrow's wheel's hinge angle
  // MuJoCo geom id -> index into `boxes`, -1 for the floor and the object's own geoms.
  std::vector<int> geom_box;
  // The unwinder's chock, the bobbin's goal (-1 for a wheelbarrow, for which it is a collider).
  int chock_box = -1;
  // The boxes the robot's footprint is tested against (those below its head): their
  // footprints and the radius of the circle about each footprint's centre that holds it.
  struct Obstacle {
    std::size_t box = 0;
    FloorRectangle footprint;
    double bounding_radius_m = 0.0;
  };
  std::vector<Obstacle> robot_obstacles;

  Walker walker;
  std::array<bool, 2> holding{false, false};
  std::array<Eigen::Vector3d, 2> grasp_o{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  double object_speed_mps = 0.0;
  double object_yaw_rate_radps = 0.0;
  // The yaw the arms steer the object to: its yaw when both hands closed, advanced by the
  // commanded yaw rate since.
  double yaw_target_rad = 0.0;
  double roll_rad = 0.0;
  OdometryErrors odometry_errors;
  control::Pose2 odometry{0.0, 0.0, 0.0};

  std::map<std::string, Episode> episodes;
  std::vector<Collision> collisions;

  State(const WorldSpec& s, const Walker& w) : spec(s), walker(w) {}

  Eigen::Isometry3d lab_T_object() const;
  Eigen::Vector3d velocity() const;
  Eigen::Vector3d angular_velocity() const;  // in the lab
  double object_yaw() const;
  bool is_wheelbarrow() const { return spec.object == control::ObjectKind::wheelbarrow; }
  double object_roll() const;
  Eigen::Vector3d hand(Side side) const;
  bool within_reach(Side side, const Eigen::Vector3d& point_lab) const;

  void close_hands(const control::Command& command);
  void release_out_of_reach();
  double lift_force(const Eigen::Isometry3d& pose, const Eigen::Vector3d& point_o) const;
  void apply_arm_wrench();
  void substep();
  void integrate_odometry(const control::Pose2& motion);
  void check_physics() const;
  void record_touches(const std::string& mover, const std::vector<Touch>& touches);
  std::vector<Touch> robot_touches() const;
  std::vector<Touch> object_touches() const;
};

Eigen::Isometry3d World::State::lab_T_object() const {
  const mjtNum* q = data->qpos + object_qpos;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(q[0], q[1], q[2]);
  pose.linear() = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
  return pose;
}

Eigen::Vector3d World::State::velocity() const {
  const mjtNum* v = data->qvel + object_qvel;
  return {v[0], v[1], v[2]};
}

// A free joint's angular velocity is in the body's own frame.
Eigen::Vector3d World::State::angular_velocity() const {
  const mjtNum* v = data->qvel + object_qvel;
  return lab_T_object().linear() * Eigen::Vector3d(v[3], v[4], v[5]);
}

double World::State::object_roll() const { return is_wheelbarrow() ? data->qpos[wheel_qpos] : roll_rad; }

double World::State::object_yaw() const {
  return control::rolling_floor_pose(lab_T_object(), Eigen::Vector3d::UnitY()).yaw_rad;
}

Eigen::Vector3d World::State::hand(Side side) const {
  const std::size_t i = Walker::index(side);
  if (holding[i]) return lab_T_object() * grasp_o[i];
  // An open hand rests half its reach ahead of and below its shoulder.
  const Pose2 base = walker.base();
  const Eigen::Vector3d forward(std::cos(base.yaw_rad), std::sin(base.yaw_rad), 0.0);
  return walker.shoulder(side) + 0.5 * spec.profile.reach_m * (forward - Eigen::Vector3d::UnitZ());
}

bool World::State::within_reach(Side side, const Eigen::Vector3d& point_lab) const {
  const Eigen::Vector3d shoulder = control::reaching_shoulder(walker.shoulder(side), point_lab, spec.profile.crouch_m);
  return (point_lab - shoulder).norm() <= spec.profile.reach_m;
}

void World::State::close_hands(const control::Command& command) {
  const bool held = holding[0] && holding[1];
  const Eigen::Isometry3d pose = lab_T_object();
  for (const Side side : kSides) {
    const std::size_t i = Walker::index(side);
    if (!command.close_hands) {
      holding[i] = false;
    } else if (!holding[i] && within_reach(side, pose * command.grasp_points_o[i])) {
      holding[i] = true;
      grasp_o[i] = command.grasp_points_o[i];
    }
  }
  if (!held && holding[0] && holding[1]) yaw_target_rad = object_yaw();
}

void World::State::release_out_of_reach() {
  const Eigen::Isometry3d pose = lab_T_object();
  for (const Side side : kSides) {
    const std::size_t i = Walker::index(side);
    if (holding[i] && !within_reach(side, pose * grasp_o[i])) holding[i] = false;
  }
}

// A hand's vertical spring and damper holding a wheelbarrow's grip up (ArmSpec).
double World::State::lift_force(const Eigen::Isometry3d& pose, const Eigen::Vector3d& point_o) const {
  const Eigen::Vector3d lever = pose.linear() * point_o;
  const double height_m = (pose.translation() + lever).z();
  const double rise_mps = (velocity() + angular_velocity().cross(lever)).z();
  const double target_m = point_o.z() + spec.wheelbarrow.grip_lift_m;
  const double limit_n = 0.5 * spec.profile.arm_force_n;
  return std::clamp(spec.arms.lift_stiffness_n_per_m * (target_m - height_m) - spec.arms.lift_damping_n_per_mps * rise_mps,
                    -limit_n, limit_n);
}

// While both hands hold, each pushes half the force along the object's floor heading at its
// grasp point (and lifts a wheelbarrow's grip), and twists half the torque about the vertical.
void World::State::apply_arm_wrench() {
  mjtNum* wrench = data->xfrc_applied + 6 * object_body;
  std::fill(wrench, wrench + 6, 0.0);
  if (!holding[0] || !holding[1]) return;
  const Eigen::Isometry3d pose = lab_T_object();
  const Pose2 floor = control::rolling_floor_pose(pose, Eigen::Vector3d::UnitY());
  const Eigen::Vector3d heading(std::cos(floor.yaw_rad), std::sin(floor.yaw_rad), 0.0);
  const control::RobotProfile& p = spec.profile;
  const double force_n = std::clamp(spec.arms.speed_gain_n_per_mps * (object_speed_mps - velocity().dot(heading)),
                                    -p.arm_force_n, p.arm_force_n);
  const double yaw_error_rad = control::wrap_angle(yaw_target_rad - floor.yaw_rad);
  const double torque_nm =
      std::clamp(spec.arms.yaw_stiffness_nm_per_rad * yaw_error_rad +
                     spec.arms.yaw_rate_gain_nm_per_radps * (object_yaw_rate_radps - angular_velocity().z()),
                 -p.arm_torque_nm, p.arm_torque_nm);
  Eigen::Vector3d torque = torque_nm * Eigen::Vector3d::UnitZ();
  Eigen::Vector3d force = force_n * heading;
  for (const Eigen::Vector3d& point_o : grasp_o) {
    Eigen::Vector3d hand_force = 0.5 * force_n * heading;
    if (is_wheelbarrow()) {
      const double lift_n = lift_force(pose, point_o);
      hand_force.z() += lift_n;
      force.z() += lift_n;
    }
    torque += (pose.linear() * (point_o - com_o)).cross(hand_force);
  }
  std::copy(force.data(), force.data() + 3, wrench);
  std::copy(torque.data(), torque.data() + 3, wrench + 3);
}

std::vector<Touch> World::State::robot_touches() const {
  const control::RobotProfile& p = spec.profile;
  const Pose2 base = walker.base();
  // The robot's footprint within this of its base: its body and its soles.
  double robot_radius_m = p.body_radius_m;
  for (const Side side : kSides) {
    robot_radius_m = std::max(robot_radius_m, (walker.foot(side).position() - base.position()).norm() +
                                                  0.5 * std::hypot(p.foot_length_m, p.foot_width_m));
  }
  std::vector<Touch> touches;
  for (const Obstacle& obstacle : robot_obstacles) {
    const double distance_m = (obstacle.footprint.centre.position() - base.position()).norm();
    if (distance_m > obstacle.bounding_radius_m + robot_radius_m) continue;
    const std::string& name = boxes[obstacle.box].name();
    if (disc_overlaps(base.position(), p.body_radius_m, obstacle.footprint)) touches.push_back({"robot body", name});
    for (const Side side : kSides) {
      const FloorRectangle sole{walker.foot(side), 0.5 * p.foot_length_m, 0.5 * p.foot_width_m};
      if (rectangles_overlap(sole, obstacle.footprint)) {
        touches.push_back({side == Side::left ? "robot left_foot" : "robot right_foot", name});
      }
    }
  }
  return touches;
}

// The object's contacts with anything static but the floor (the slot's floor included) and
// the chock, which the bobbin is meant to reach. The wheelbarrow's wheel is a body of its own.
std::vector<Touch> World::State::object_touches() const {
  std::vector<Touch> touches;
  for (int c = 0; c < data->ncon; ++c) {
    const mjContact& contact = data->contact[c];
    if (contact.dist > 0.0) continue;
    for (const auto& [mine, other] : {std::pair{contact.geom1, contact.geom2}, std::pair{contact.geom2, contact.geom1}}) {
      if (model->body_rootid[model->geom_bodyid[mine]] != object_body) continue;
      const int box = geom_box[other];
      if (box >= 0 && box != chock_box) touches.push_back({object_name, boxes[box].name()});
    }
  }
  return touches;
}

// An episode per mover and static object (the unwinder, the lab): it opens at the first
// touch and closes after collision_gap_s without any.
void World::State::record_touches(const std::string& mover, const std::vector<Touch>& touches) {
  const double now_s = data->time;
  std::map<std::string, const Touch*> first_by_object;
  for (const Touch& touch : touches) {
    const std::string object = touch.with.substr(0, touch.with.find('/'));
    first_by_object.emplace(object, &touch);
  }
  for (const auto& [object, touch] : first_by_object) {
    Episode& episode = episodes[mover + "|" + object];
    if (!episode.active) collisions.push_back({now_s, touch->what, touch->with});
    episode = {true, now_s};
  }
  for (auto& [key, episode] : episodes) {
    if (key.rfind(mover + "|", 0) == 0 && episode.active && now_s - episode.last_contact_s > spec.collision_gap_s) {
      episode.active = false;
    }
  }
}

// MuJoCo resets a simulation whose accelerations blow up and drops contacts beyond its
// lists' sizes, warning but going on: a world that did either is no longer the one simulated.
void World::State::check_physics() const {
  const std::array<std::pair<int, const char*>, 5> fatal{{{mjWARN_CONTACTFULL, "too many contacts"},
                                                          {mjWARN_CNSTRFULL, "too many constraints"},
                                                          {mjWARN_BADQPOS, "a bad position"},
                                                          {mjWARN_BADQVEL, "a bad velocity"},
                                                          {mjWARN_BADQACC, "a bad acceleration"}}};
  for (const auto& [warning, what] : fatal) {
    if (data->warning[warning].number == 0) continue;
    std::ostringstream message;
    message << "sim::World: the physics failed at t = " << data->time << " s: MuJoCo found " << what
            << " (is time_step_s = " << spec.time_step_s << " s too large?)";
    throw Error(message.str());
  }
}

// Only the steps' motion: the slip is applied to the walker after it, out of the joints' sight.
void World::State::integrate_odometry(const control::Pose2& motion) {
  const double distance_m = std::hypot(motion.x_m, motion.y_m);
  const OdometryErrors& e = odometry_errors;
  odometry = control::compose(odometry, {e.scale * motion.x_m, e.scale * motion.y_m,
                                         e.turn_gain * motion.yaw_rad + e.drift_rad_per_m * distance_m});
}

void World::State::substep() {
  const double dt_s = model->opt.timestep;
  const control::Pose2 base_before = walker.base();
  walker.advance(dt_s);
  integrate_odometry(control::relative(base_before, walker.base()));
  release_out_of_reach();
  apply_arm_wrench();
  const double yaw_before_rad = object_yaw();
  mj_step(model.get(), data.get());
  check_physics();
  if (!is_wheelbarrow()) roll_rad += data->qvel[object_qvel + 4] * dt_s;
  if (holding[0] && holding[1]) {
    yaw_target_rad = control::wrap_angle(yaw_target_rad + object_yaw_rate_radps * dt_s);
    walker.slip(spec.profile.support_slip_per_turn * control::wrap_angle(object_yaw() - yaw_before_rad));
  }
  record_touches("robot", robot_touches());
  record_touches(object_name, object_touches());
}

World::World(std::unique_ptr<State> state) : state_(std::move(state)) {}
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;
World::~World() = default;

namespace {

std::unique_ptr<mjModel, ModelDeleter> load_model(const std::string& mjcf) {
  constexpr const char* kFile = "vkloco_world.xml";
  // mjVFS holds a thousand file names inline: too large for the stack.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), kFile, static_cast<int>(mjcf.size())) != 0) {
    throw Error("sim::World: MuJoCo's virtual file system refused the model");
  }
  const int file = mj_findFileVFS(vfs.get(), kFile);
  std::copy(mjcf.begin(), mjcf.end(), static_cast<char*>(vfs->filedata[file]));
  std::array<char, 1000> error{};
  std::unique_ptr<mjModel, ModelDeleter> model(mj_loadXML(kFile, vfs.get(), error.data(), static_cast<int>(error.size())));
  mj_deleteVFS(vfs.get());
  if (!model) throw Error(std::string("sim::World: MuJoCo refused the world's model: ") + error.data());
  return model;
}

}  // namespace

World World::create(const WorldSpec& spec) {
  validate(spec);
  auto state = std::make_unique<State>(spec, Walker(spec.profile, spec.robot_start));
  const SeededDraw drawn = draw(spec);
  state->friction = drawn.friction;
  state->odometry_errors = drawn.odometry;
  state->boxes = unwinder_boxes(spec.lab_T_unwinder);
  const std::vector<StaticBox> lab = lab_boxes();
  state->boxes.insert(state->boxes.end(), lab.begin(), lab.end());

  const bool wheelbarrow = spec.object == control::ObjectKind::wheelbarrow;
  const std::string object_body = wheelbarrow
                                      ? wheelbarrow_mjcf(spec.wheelbarrow, control::to_isometry(spec.object_start))
                                      : bobbin_mjcf(spec.bobbin, place_bobbin(spec, drawn.left_rim_worn));
  state->model = load_model(world_mjcf(spec, drawn.friction, state->boxes, object_body));
  mjModel* m = state->model.get();
  state->data.reset(mj_makeData(m));
  state->object_name = wheelbarrow ? kWheelbarrowBody : kBobbinBody;
  state->object_body = mj_name2id(m, mjOBJ_BODY, state->object_name.c_str());
  const int joint = m->body_jntadr[state->object_body];
  state->object_qpos = m->jnt_qposadr[joint];
  state->object_qvel = m->jnt_dofadr[joint];
  const mjtNum* com_o = m->body_ipos + 3 * state->object_body;
  state->com_o = Eigen::Vector3d(com_o[0], com_o[1], com_o[2]);
  if (wheelbarrow) state->wheel_qpos = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, kWheelbarrowAxle)];
  state->geom_box.assign(static_cast<std::size_t>(m->ngeom), -1);
  for (std::size_t b = 0; b < state->boxes.size(); ++b) {
    const int geom = mj_name2id(m, mjOBJ_GEOM, state->boxes[b].name().c_str());
    state->geom_box[static_cast<std::size_t>(geom)] = static_cast<int>(b);
    if (!wheelbarrow && state->boxes[b].name() == "unwinder/chock") state->chock_box = static_cast<int>(b);
    if (state->boxes[b].bottom_z_m() < spec.profile.camera_height_m) {
      const FloorRectangle box = footprint(state->boxes[b]);
      state->robot_obstacles.push_back({b, box, std::hypot(box.half_length_m, box.half_width_m)});
    }
  }
  mj_forward(m, state->data.get());
  return World(std::move(state));
}

void World::apply(const control::Command& command) {
  if (command.replan) state_->walker.replan(command.footsteps);
  state_->close_hands(command);
  state_->object_speed_mps = command.object_speed_mps;
  state_->object_yaw_rate_radps = command.object_yaw_rate_radps;
}

void World::step(double dt_s) {
  const long substeps = std::lround(dt_s / state_->model->opt.timestep);
  for (long i = 0; i < substeps; ++i) state_->substep();
}

control::RobotFeedback World::feedback() const {
  return {state_->data->time, state_->walker.steps_left(), state_->holding, state_->odometry};
}

Truth World::truth() const {
  const State& s = *state_;
  Truth truth;
  truth.time_s = s.data->time;
  truth.lab_T_object = s.lab_T_object();
  truth.object = control::rolling_floor_pose(truth.lab_T_object, Eigen::Vector3d::UnitY());
  truth.object_velocity_mps = s.velocity();
  truth.object_angular_velocity_radps = s.angular_velocity();
  truth.object_roll_rad = s.object_roll();
  truth.base = s.walker.base();
  for (const Side side : kSides) {
    const std::size_t i = Walker::index(side);
    truth.feet[i] = s.walker.foot(side);
    truth.shoulders[i] = s.walker.shoulder(side);
    truth.hands[i] = s.hand(side);
  }
  truth.holding = s.holding;
  truth.w_T_c = s.walker.w_T_c();
  truth.collisions = s.collisions;
  return truth;
}

InsertionError World::insertion_error(const Eigen::Isometry3d& lab_T_unwinder) const {
  if (state_->is_wheelbarrow()) throw Error("sim::World: insertion_error is the bobbin's; this world holds a wheelbarrow");
  const Eigen::Isometry3d unwinder_T_bobbin = lab_T_unwinder.inverse() * state_->lab_T_object();
  const Eigen::Vector3d axle = unwinder_T_bobbin.translation();
  const Pose2 floor = control::rolling_floor_pose(unwinder_T_bobbin, Eigen::Vector3d::UnitY());
  double yaw_rad = std::remainder(floor.yaw_rad, std::numbers::pi);
  if (yaw_rad <= -std::numbers::pi / 2.0) yaw_rad += std::numbers::pi;
  // On the floor: not lifted onto the chock or a side frame.
  const bool on_floor = std::abs(axle.z() - state_->spec.bobbin.rim_radius_m) < 0.05;
  const bool in_slot = on_floor && axle.x() > SlotGeometry::back_x_m && axle.x() < SlotGeometry::front_x_m &&
                       std::abs(axle.y()) < SlotGeometry::half_width_m;
  return {axle.y(), axle.x(), yaw_rad, in_slot};
}

const FrictionSpec& World::friction() const { return state_->friction; }

}  // namespace vkloco::sim
