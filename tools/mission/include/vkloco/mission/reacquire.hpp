#pragma once
// Re-acquiring a lost object (issue 10, deliverable 4): never by guessing, but from its last
// good pose in the map, searched around as the object can have moved since. A bobbin
// rolls along its heading (turning about its axle as it rolls) and turns on the spot a
// little; so the hypotheses step along the heading and about the vertical, nearest first.
// The tracker is restarted from one hypothesis at a time, a few frames each, from the
// camera's current pose; its own quality test says whether the object is found.

#include <Eigen/Geometry>
#include <cstddef>
#include <numbers>
#include <vector>

namespace vkloco::mission {

struct ReacquireOptions {
  double step_m = 0.10;           // along the heading, each way
  int steps = 3;                  // so up to 0.3 m
  double turn_rad = 5.0 * std::numbers::pi / 180.0;  // about the vertical, each way
  int turns = 1;
};

// The poses to try, the last good one first, then by growing displacement (one step along
// counts as one turn). `rolling_axis_o`: the object's axle in its frame; `rolling_radius_m`
// > 0 for an object that rolls on it (a bobbin: a step along the heading turns it by
// step / radius about the axle, forward rolling), 0 for one that does not (a wheelbarrow's
// body).
std::vector<Eigen::Isometry3d> reacquisition_hypotheses(const Eigen::Isometry3d& map_T_object_last,
                                                        const Eigen::Vector3d& rolling_axis_o, double rolling_radius_m,
                                                        const ReacquireOptions& options = {});

}  // namespace vkloco::mission
