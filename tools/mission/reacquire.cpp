#include "vkloco/mission/reacquire.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "vkloco/control/pose2.hpp"

namespace vkloco::mission {
namespace {

struct Offset {
  int along = 0;
  int turn = 0;
};

// The turn about the axle that rolls the object forward along `heading_map`: the one that
// carries its top point forward.
double forward_roll_sign(const Eigen::Isometry3d& map_T_object, const Eigen::Vector3d& axis_o,
                         const Eigen::Vector3d& heading_map) {
  const Eigen::Vector3d top_o = map_T_object.linear().transpose() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d top_motion_map = map_T_object.linear() * axis_o.cross(top_o);
  return top_motion_map.dot(heading_map) >= 0.0 ? 1.0 : -1.0;
}

}  // namespace

std::vector<Eigen::Isometry3d> reacquisition_hypotheses(const Eigen::Isometry3d& map_T_object_last,
                                                        const Eigen::Vector3d& rolling_axis_o, double rolling_radius_m,
                                                        const ReacquireOptions& options) {
  const Eigen::Vector3d axis_o = rolling_axis_o.normalized();
  const double heading_rad = control::rolling_floor_pose(map_T_object_last, axis_o).yaw_rad;
  const Eigen::Vector3d heading_map(std::cos(heading_rad), std::sin(heading_rad), 0.0);
  const double roll_sign = forward_roll_sign(map_T_object_last, axis_o, heading_map);
  std::vector<Offset> offsets;
  for (int along = -options.steps; along <= options.steps; ++along) {
    for (int turn = -options.turns; turn <= options.turns; ++turn) offsets.push_back({along, turn});
  }
  // Nearest first; at equal distance forward before backward, left before right.
  std::stable_sort(offsets.begin(), offsets.end(), [](const Offset& a, const Offset& b) {
    const int da = std::abs(a.along) + std::abs(a.turn);
    const int db = std::abs(b.along) + std::abs(b.turn);
    if (da != db) return da < db;
    if (a.along != b.along) return a.along > b.along;
    return a.turn > b.turn;
  });
  std::vector<Eigen::Isometry3d> hypotheses;
  const Eigen::Vector3d centre = map_T_object_last.translation();
  for (const Offset& offset : offsets) {
    const double along_m = offset.along * options.step_m;
    Eigen::Isometry3d pose = map_T_object_last;
    if (rolling_radius_m > 0.0) pose.rotate(Eigen::AngleAxisd(roll_sign * along_m / rolling_radius_m, axis_o));
    // Turned about the vertical through its centre, then moved along its (old) heading.
    const Eigen::Isometry3d turn = Eigen::Translation3d(centre) *
                                   Eigen::AngleAxisd(offset.turn * options.turn_rad, Eigen::Vector3d::UnitZ()) *
                                   Eigen::Translation3d(-centre);
    hypotheses.push_back(Eigen::Translation3d(along_m * heading_map) * turn * pose);
  }
  return hypotheses;
}

}  // namespace vkloco::mission
