#pragma once
// The simulated robot's legs and head, kinematic: the footstep plan is executed step by step
// (the swing foot interpolated over the step's duration), the base is the midpoint of the
// feet with their mean heading, and the head camera sways sideways over the support foot
// while walking. No dynamics: the humanoid's balance is not what the controller is tested on.

#include <Eigen/Geometry>
#include <array>
#include <deque>
#include <vector>

#include "vkloco/control/interfaces.hpp"
#include "vkloco/control/robot_profile.hpp"

namespace vkloco::sim {

class Walker {
 public:
  // Standing at `base`, the feet step_width_m apart across its heading.
  Walker(const control::RobotProfile& profile, const control::Pose2& base);

  // Replaces the steps after the one in progress (all of them when standing).
  void replan(const std::vector<control::Footstep>& footsteps);
  void advance(double dt_s);
  // The support foot slipping while the robot turns the object: the stance (both feet and
  // the step in progress' start) turns by angle_rad about the base.
  void slip(double angle_rad);

  control::Pose2 base() const;
  const control::Pose2& foot(control::Side side) const { return feet_[index(side)]; }
  // The step in progress and those after it.
  int steps_left() const;
  // A shoulder joint in the lab: shoulder_height_m above the floor, shoulder_width_m / 2 to
  // the side of the base.
  Eigen::Vector3d shoulder(control::Side side) const;
  // The head's depth camera in the lab, OpenCV axes (z forward, x right, y down): above the
  // base at camera_height_m, camera_forward_m ahead, pitched down by camera_pitch_rad, swayed
  // sideways towards the support foot by up to head_sway_m during each step.
  Eigen::Isometry3d w_T_c() const;

  static std::size_t index(control::Side side) { return side == control::Side::left ? 0 : 1; }

 private:
  void start_next_step();
  double sway_m() const;

  control::RobotProfile profile_;
  std::array<control::Pose2, 2> feet_;
  std::deque<control::Footstep> plan_;
  // The step in progress: where its swing foot lifted off, and how far it is.
  bool stepping_ = false;
  control::Footstep step_;
  control::Pose2 lift_off_;
  double step_elapsed_s_ = 0.0;
};

}  // namespace vkloco::sim
