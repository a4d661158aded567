#pragma once
// The robot's odometry against the SLAM (perception::Pipeline): the odometry drifts but
// never jumps, the SLAM does not drift but can jump when it relocalizes on repeated
// texture. A SLAM pose is accepted when it lies within the odometry's prediction (the last
// accepted pose moved on by the odometry since); while the SLAM has none, or its pose is
// refused, the prediction stands in for it for a while. Pure: tested without a GPU.

#include <Eigen/Geometry>
#include <optional>
#include <string_view>

namespace vkloco::perception {

struct OdometryOptions {
  // A SLAM pose farther from the prediction than these margins plus drift_share of the
  // motion since the last accepted pose is refused.
  double margin_m = 0.15;
  double margin_rad = 0.1745;  // 10 deg
  double drift_share = 0.1;
  // The prediction stands in for the SLAM for at most this long after the last accepted
  // pose; lost after.
  double dead_reckoning_s = 5.0;
};

// Where a frame's camera pose in the map came from.
enum class Localization {
  slam,      // the SLAM's (within the odometry's prediction, where there is one)
  odometry,  // the odometry's prediction: the SLAM had no pose, or its pose was refused
  lost,
};

std::string_view to_string(Localization localization);

struct Located {
  Localization localization = Localization::lost;
  std::optional<Eigen::Isometry3d> map_T_depth;  // unless lost
  bool refused_slam_pose = false;
  // Where the SLAM should look for the next frame's camera (Slam::set_pose_prior): the
  // prediction, whenever the SLAM's own pose was not accepted.
  std::optional<Eigen::Isometry3d> prior;
};

class OdometryCheck {
 public:
  // vkloco::Error for a negative or NaN option.
  explicit OdometryCheck(const OdometryOptions& options);

  // One frame: the SLAM's pose of the depth camera in the map (none when it lost
  // tracking) and the odometry's of the depth camera in its own frame (none without
  // odometry: the SLAM's poses are then taken as they come).
  Located locate(double time_s, const std::optional<Eigen::Isometry3d>& slam_map_T_depth,
                 const std::optional<Eigen::Isometry3d>& odom_T_depth);

 private:
  struct Anchor {
    double time_s = 0.0;
    Eigen::Isometry3d map_T_depth = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d odom_T_depth = Eigen::Isometry3d::Identity();
  };
  OdometryOptions options_;
  std::optional<Anchor> anchor_;
};

}  // namespace vkloco::perception
