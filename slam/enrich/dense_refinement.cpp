#include "vkloco/slam/dense_refinement.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>

#include <Eigen/Eigenvalues>
#include <open3d/geometry/KDTreeFlann.h>
#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/GlobalOptimization.h>
#include <open3d/pipelines/registration/PoseGraph.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/utility/Logging.h>

#include "one_openmp_thread.hpp"
#include "vkloco/error.hpp"

namespace vkloco::slam {
namespace {

namespace reg = open3d::pipelines::registration;

std::shared_ptr<open3d::geometry::PointCloud> keyframe_cloud(const std::vector<Eigen::Vector3f>& points_c, double voxel_m) {
  open3d::geometry::PointCloud raw;
  raw.points_.reserve(points_c.size());
  for (const Eigen::Vector3f& p : points_c) raw.points_.push_back(p.cast<double>());
  auto cloud = raw.VoxelDownSample(voxel_m);
  cloud->EstimateNormals(open3d::geometry::KDTreeSearchParamHybrid(2.5 * voxel_m, 30));
  cloud->OrientNormalsTowardsCameraLocation(Eigen::Vector3d::Zero());
  return cloud;
}

// Open3D's pose graph optimization reports each iteration at its default verbosity.
class QuietOpen3d {
 public:
  QuietOpen3d() : previous_(open3d::utility::GetVerbosityLevel()) {
    open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);
  }
  ~QuietOpen3d() { open3d::utility::SetVerbosityLevel(previous_); }
  QuietOpen3d(const QuietOpen3d&) = delete;
  QuietOpen3d& operator=(const QuietOpen3d&) = delete;

 private:
  open3d::utility::VerbosityLevel previous_;
};

// What a point-to-plane alignment of `source` onto `target` knows, in the pose graph's
// order (rotation, then translation, in the target's frame): the sum over the
// correspondences within max_distance_m of J^T J, with J = [p x n, n] for the target's
// point p and normal n. A bare floor gives nothing along itself or about the vertical,
// where the ICP slides freely; Open3D's GetInformationMatrixFromPointClouds counts point
// to point and calls those directions certain.
Eigen::Matrix6d point_to_plane_information(const open3d::geometry::PointCloud& source,
                                           const open3d::geometry::PointCloud& target,
                                           const open3d::geometry::KDTreeFlann& tree, double max_distance_m,
                                           const Eigen::Matrix4d& target_T_source) {
  Eigen::Matrix6d information = Eigen::Matrix6d::Zero();
  std::vector<int> index(1);
  std::vector<double> distance2(1);
  for (const Eigen::Vector3d& p : source.points_) {
    const Eigen::Vector3d q = (target_T_source * p.homogeneous()).head<3>();
    if (tree.SearchHybrid(q, max_distance_m, 1, index, distance2) == 0) continue;
    const Eigen::Vector3d& t = target.points_[std::size_t(index[0])];
    const Eigen::Vector3d& n = target.normals_[std::size_t(index[0])];
    Eigen::Matrix<double, 6, 1> j;
    j << t.cross(n), n;
    information += j * j.transpose();
  }
  return information;
}

// The ICP's correction of `guess` (both target_T_source) kept only along the directions
// its information holds: at least kHeldShare of the strongest (rotations counted at a
// metre's lever). Along the others (a bare floor's slide and turn) the ICP moved by
// whatever its noise said; there the edge keeps the guess, the SLAM's features' answer.
// Measured on analytic scenes (tests/slam/dense_refinement_test.cpp): a room's corner
// holds its weakest direction at 0.5-2.6 % of its strongest, a bare floor its three free
// ones at 0.0002-0.004 % and the others at 2.4 % or more.
constexpr double kHeldShare = 1e-3;

Eigen::Matrix4d held_correction(const Eigen::Matrix4d& guess, const Eigen::Matrix4d& icp,
                                const Eigen::Matrix6d& information) {
  const Eigen::Isometry3d delta(icp * guess.inverse());  // a motion in the target's frame
  Eigen::Matrix<double, 6, 1> xi;
  const Eigen::AngleAxisd rotation(delta.linear());
  xi << rotation.angle() * rotation.axis(), delta.translation();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix6d> eigen(information);
  const double strongest = eigen.eigenvalues().maxCoeff();
  Eigen::Matrix<double, 6, 1> held = Eigen::Matrix<double, 6, 1>::Zero();
  for (int k = 0; k < 6; ++k) {
    if (eigen.eigenvalues()(k) < kHeldShare * strongest) continue;
    const Eigen::Matrix<double, 6, 1> v = eigen.eigenvectors().col(k);
    held += v * v.dot(xi);
  }
  Eigen::Isometry3d kept = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d omega = held.head<3>();
  if (omega.norm() > 0.0) kept.linear() = Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
  kept.translation() = held.tail<3>();
  return kept.matrix() * guess;
}

bool overlaps(const Keyframe& a, const Keyframe& b, const DenseRefinementOptions& o) {
  const double distance = (a.w_T_c.translation() - b.w_T_c.translation()).norm();
  const double cos_angle = a.w_T_c.linear().col(2).dot(b.w_T_c.linear().col(2));
  return distance <= o.overlap_distance_m && cos_angle >= std::cos(o.overlap_angle_rad);
}

}  // namespace

DenseRefinementStats refine_keyframes(Map& map, const std::vector<std::vector<Eigen::Vector3f>>& points_c,
                                      const DenseRefinementOptions& o) {
  if (points_c.size() != map.keyframes.size()) {
    throw Error("dense refinement: " + std::to_string(points_c.size()) + " depth clouds for " +
                std::to_string(map.keyframes.size()) + " keyframes");
  }
  const QuietOpen3d quiet;
  const OneOpenMpThread one_thread;
  const std::size_t n = map.keyframes.size();
  std::vector<std::shared_ptr<open3d::geometry::PointCloud>> clouds;
  for (const auto& p : points_c) clouds.push_back(keyframe_cloud(p, o.voxel_m));
  // Each cloud is the target of several constraints: its search tree is built once.
  std::vector<std::unique_ptr<open3d::geometry::KDTreeFlann>> trees;
  for (const auto& cloud : clouds) trees.push_back(std::make_unique<open3d::geometry::KDTreeFlann>(*cloud));
  reg::PoseGraph graph;
  for (const Keyframe& k : map.keyframes) graph.nodes_.emplace_back(k.w_T_c.matrix());
  DenseRefinementStats stats;
  const auto constrain = [&](std::size_t i, std::size_t j, bool sequential) {
    if (clouds[i]->points_.size() < 100 || clouds[j]->points_.size() < 100) return;
    // Source i into target j: j_T_i.
    const Eigen::Matrix4d guess = (map.keyframes[j].w_T_c.inverse() * map.keyframes[i].w_T_c).matrix();
    const reg::RegistrationResult icp =
        reg::RegistrationICP(*clouds[i], *clouds[j], o.max_correspondence_m, guess,
                             reg::TransformationEstimationPointToPlane(), reg::ICPConvergenceCriteria(1e-6, 1e-6, o.iterations));
    if (icp.fitness_ < o.min_fitness) return;
    const Eigen::Matrix6d information =
        point_to_plane_information(*clouds[i], *clouds[j], *trees[j], o.max_correspondence_m, icp.transformation_);
    const Eigen::Matrix4d j_T_i = held_correction(guess, icp.transformation_, information);
    // Constraints between keyframes far apart in time may be wrong (a repeated structure):
    // the optimization may prune them.
    graph.edges_.emplace_back(int(i), int(j), j_T_i, information, !sequential);
    ++stats.constraints;
  };
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < std::min(n, i + 1 + std::size_t(o.neighbours)); ++j) constrain(i, j, true);
    std::vector<std::pair<double, std::size_t>> near;
    for (std::size_t j = i + 1 + std::size_t(o.neighbours); j < n; ++j) {
      if (overlaps(map.keyframes[i], map.keyframes[j], o)) {
        near.emplace_back((map.keyframes[i].w_T_c.translation() - map.keyframes[j].w_T_c.translation()).norm(), j);
      }
    }
    std::sort(near.begin(), near.end());
    for (std::size_t k = 0; k < std::min(near.size(), std::size_t(o.overlaps)); ++k) constrain(i, near[k].second, false);
  }
  reg::GlobalOptimization(graph, reg::GlobalOptimizationLevenbergMarquardt(), reg::GlobalOptimizationConvergenceCriteria(),
                          reg::GlobalOptimizationOption(o.max_correspondence_m, 0.25, 1.0, 0));
  std::map<KeyframeId, Eigen::Isometry3d> correction;  // new_w_T_old_w per keyframe
  for (std::size_t i = 0; i < n; ++i) {
    Keyframe& k = map.keyframes[i];
    Eigen::Isometry3d refined(graph.nodes_[i].pose_);
    const Eigen::Isometry3d c = refined * k.w_T_c.inverse();
    stats.max_correction_m = std::max(stats.max_correction_m, (refined.translation() - k.w_T_c.translation()).norm());
    stats.max_correction_rad = std::max(stats.max_correction_rad, Eigen::AngleAxisd(c.linear()).angle());
    correction[k.id] = c;
    k.w_T_c = refined;
  }
  for (MapPoint& p : map.points) {
    const auto it = correction.find(p.reference_keyframe);
    if (it != correction.end()) p.position_w = it->second * p.position_w;
  }
  return stats;
}

}  // namespace vkloco::slam
