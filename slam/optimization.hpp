#pragma once
// The SLAM's three optimizations, all with Ceres on rgbd_residual.hpp's model or on
// relative poses: a frame's pose from its matches, local bundle adjustment of recent
// keyframes and their points, and the pose graph that closes a loop.

#include <cstddef>
#include <map>
#include <set>
#include <vector>

#include <Eigen/Geometry>

#include "rgbd_residual.hpp"
#include "vkloco/slam/map.hpp"

namespace vkloco::slam {

// One match of a frame's feature to a map point.
struct PointMatch {
  Eigen::Vector3d point_w;
  Observation observation;
};

struct PoseEstimate {
  Eigen::Isometry3d w_T_c = Eigen::Isometry3d::Identity();
  std::vector<bool> inlier;  // per match
  int inliers = 0;
};

// The camera pose that best explains the matches, from `w_T_c_guess`: four rounds of a
// Huber-robust Gauss-Newton, each dropping the matches beyond the 95 % chi-square bound
// before the next, as ORB-SLAM2's pose optimization.
PoseEstimate refine_pose(const Eigen::Isometry3d& w_T_c_guess, const std::vector<PointMatch>& matches,
                         const ResidualScale& scale);

// A keyframe's view of a point in a bundle adjustment.
struct BundleObservation {
  KeyframeId keyframe = 0;
  PointId point = 0;
  Observation observation;
};

struct BundleProblem {
  std::map<KeyframeId, Eigen::Isometry3d> w_T_c;  // every keyframe that observes
  std::set<KeyframeId> fixed_keyframes;           // held where they are
  std::map<PointId, Eigen::Vector3d> points_w;
  std::set<PointId> fixed_points;
  std::vector<BundleObservation> observations;
};

struct BundleResult {
  std::vector<bool> outlier;  // per observation, beyond its chi-square bound at the end
};

// Local bundle adjustment in place: the free keyframes' poses and free points move. Two
// passes: robust, then without the outliers of the first.
BundleResult bundle_adjust(BundleProblem& problem, const ResidualScale& scale, int threads);

// A relative-pose constraint of the pose graph.
struct PoseGraphEdge {
  KeyframeId from = 0;
  KeyframeId to = 0;
  Eigen::Isometry3d from_T_to = Eigen::Isometry3d::Identity();
  double weight = 1.0;  // scales the unit information of every row
};

// Moves the free poses of `w_T_c` so that their relative poses agree with the edges
// (translation in metres and rotation in radians weigh alike, times the edge's weight).
void optimize_pose_graph(std::map<KeyframeId, Eigen::Isometry3d>& w_T_c,
                         const std::set<KeyframeId>& fixed, const std::vector<PoseGraphEdge>& edges,
                         int threads);

}  // namespace vkloco::slam
