#include "optimization.hpp"

#include <array>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

namespace vkloco::slam {
namespace {

// c_T_w as Ceres parameters: a quaternion (Eigen's x, y, z, w order) and a translation.
struct PoseParameters {
  std::array<double, 4> q_cw{};
  std::array<double, 3> t_cw{};

  static PoseParameters from_w_T_c(const Eigen::Isometry3d& w_T_c) {
    const Eigen::Isometry3d c_T_w = w_T_c.inverse();
    PoseParameters p;
    Eigen::Map<Eigen::Quaterniond>(p.q_cw.data()) = Eigen::Quaterniond(c_T_w.rotation()).normalized();
    Eigen::Map<Eigen::Vector3d>(p.t_cw.data()) = c_T_w.translation();
    return p;
  }

  Eigen::Isometry3d w_T_c() const {
    Eigen::Isometry3d c_T_w = Eigen::Isometry3d::Identity();
    c_T_w.linear() = Eigen::Map<const Eigen::Quaterniond>(q_cw.data()).normalized().toRotationMatrix();
    c_T_w.translation() = Eigen::Map<const Eigen::Vector3d>(t_cw.data());
    return c_T_w.inverse();
  }
};

struct RgbdCost {
  Observation obs;
  ResidualScale scale;

  template <typename T>
  bool operator()(const T* q_cw, const T* t_cw, const T* p_w, T* residual) const {
    return rgbd_residual(obs, scale, q_cw, t_cw, p_w, residual);
  }

  static ceres::CostFunction* create(const Observation& obs, const ResidualScale& scale) {
    if (obs.depth_m > 0.0) {
      return new ceres::AutoDiffCostFunction<RgbdCost, 3, 4, 3, 3>(new RgbdCost{obs, scale});
    }
    return new ceres::AutoDiffCostFunction<RgbdCost, 2, 4, 3, 3>(new RgbdCost{obs, scale});
  }
};

// The same residual with the point held fixed, for the pose-only refinement: its
// derivatives are those of RgbdCost in the pose, without the three of the point that a
// constant parameter block would still have computed.
struct RgbdPoseCost {
  Observation obs;
  ResidualScale scale;
  Eigen::Vector3d point_w;

  template <typename T>
  bool operator()(const T* q_cw, const T* t_cw, T* residual) const {
    const T p_w[3] = {T(point_w.x()), T(point_w.y()), T(point_w.z())};
    return rgbd_residual(obs, scale, q_cw, t_cw, p_w, residual);
  }

  static ceres::CostFunction* create(const Observation& obs, const ResidualScale& scale,
                                     const Eigen::Vector3d& point_w) {
    if (obs.depth_m > 0.0) {
      return new ceres::AutoDiffCostFunction<RgbdPoseCost, 3, 4, 3>(new RgbdPoseCost{obs, scale, point_w});
    }
    return new ceres::AutoDiffCostFunction<RgbdPoseCost, 2, 4, 3>(new RgbdPoseCost{obs, scale, point_w});
  }
};

ceres::LossFunction* robust_loss(const Observation& obs) {
  return new ceres::HuberLoss(std::sqrt(chi2_threshold(obs)));
}

ceres::Solver::Options solver_options(ceres::LinearSolverType solver, int iterations, int threads) {
  ceres::Solver::Options options;
  options.linear_solver_type = solver;
  options.max_num_iterations = iterations;
  options.num_threads = threads;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  return options;
}

}  // namespace

PoseEstimate refine_pose(const Eigen::Isometry3d& w_T_c_guess, const std::vector<PointMatch>& matches,
                         const ResidualScale& scale) {
  constexpr int kRounds = 4;
  constexpr int kIterationsPerRound = 10;
  PoseEstimate estimate;
  estimate.w_T_c = w_T_c_guess;
  estimate.inlier.assign(matches.size(), true);
  if (matches.empty()) return estimate;

  std::vector<Eigen::Vector3d> points(matches.size());
  for (std::size_t i = 0; i < matches.size(); ++i) points[i] = matches[i].point_w;
  PoseParameters pose = PoseParameters::from_w_T_c(w_T_c_guess);
  for (int round = 0; round < kRounds; ++round) {
    ceres::Problem::Options problem_options;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::EigenQuaternionManifold quaternion;
    ceres::Problem problem(problem_options);
    problem.AddParameterBlock(pose.q_cw.data(), 4, &quaternion);
    problem.AddParameterBlock(pose.t_cw.data(), 3);
    int used = 0;
    for (std::size_t i = 0; i < matches.size(); ++i) {
      if (!estimate.inlier[i]) continue;
      const Observation& obs = matches[i].observation;
      // The last round has only inliers left and refines them without the robust loss.
      ceres::LossFunction* loss = round + 1 < kRounds ? robust_loss(obs) : nullptr;
      problem.AddResidualBlock(RgbdPoseCost::create(obs, scale, points[i]), loss, pose.q_cw.data(),
                               pose.t_cw.data());
      ++used;
    }
    if (used < 3) break;
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options(ceres::DENSE_QR, kIterationsPerRound, 1), &problem, &summary);
    const Eigen::Isometry3d c_T_w = pose.w_T_c().inverse();
    estimate.inliers = 0;
    for (std::size_t i = 0; i < matches.size(); ++i) {
      const Observation& obs = matches[i].observation;
      estimate.inlier[i] = rgbd_chi2(obs, scale, c_T_w, points[i]) <= chi2_threshold(obs);
      estimate.inliers += estimate.inlier[i] ? 1 : 0;
    }
  }
  estimate.w_T_c = pose.w_T_c();
  return estimate;
}

BundleResult bundle_adjust(BundleProblem& bundle, const ResidualScale& scale, int threads) {
  std::map<KeyframeId, PoseParameters> poses;
  for (const auto& [id, w_T_c] : bundle.w_T_c) poses.emplace(id, PoseParameters::from_w_T_c(w_T_c));
  BundleResult result;
  result.outlier.assign(bundle.observations.size(), false);

  for (int pass = 0; pass < 2; ++pass) {
    ceres::Problem::Options problem_options;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::EigenQuaternionManifold quaternion;
    ceres::Problem problem(problem_options);
    for (auto& [id, pose] : poses) {
      problem.AddParameterBlock(pose.q_cw.data(), 4, &quaternion);
      problem.AddParameterBlock(pose.t_cw.data(), 3);
      if (bundle.fixed_keyframes.contains(id)) {
        problem.SetParameterBlockConstant(pose.q_cw.data());
        problem.SetParameterBlockConstant(pose.t_cw.data());
      }
    }
    for (std::size_t i = 0; i < bundle.observations.size(); ++i) {
      if (result.outlier[i]) continue;
      const BundleObservation& o = bundle.observations[i];
      PoseParameters& pose = poses.at(o.keyframe);
      double* point = bundle.points_w.at(o.point).data();
      problem.AddResidualBlock(RgbdCost::create(o.observation, scale), robust_loss(o.observation),
                               pose.q_cw.data(), pose.t_cw.data(), point);
    }
    for (auto& [id, point] : bundle.points_w) {
      if (bundle.fixed_points.contains(id) && problem.HasParameterBlock(point.data())) {
        problem.SetParameterBlockConstant(point.data());
      }
    }
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options(ceres::SPARSE_SCHUR, pass == 0 ? 5 : 10, threads), &problem,
                 &summary);
    for (std::size_t i = 0; i < bundle.observations.size(); ++i) {
      const BundleObservation& o = bundle.observations[i];
      const Eigen::Isometry3d c_T_w = poses.at(o.keyframe).w_T_c().inverse();
      result.outlier[i] = rgbd_chi2(o.observation, scale, c_T_w, bundle.points_w.at(o.point)) >
                          chi2_threshold(o.observation);
    }
  }
  // Fixed poses are left as given: the round trip through the parameters would round them.
  for (auto& [id, w_T_c] : bundle.w_T_c) {
    if (!bundle.fixed_keyframes.contains(id)) w_T_c = poses.at(id).w_T_c();
  }
  return result;
}

namespace {

// Residual of a relative pose: the translation and twice the vector part of the rotation
// error, in `from`'s frame, as Ceres' pose_graph_3d example states it.
struct RelativePoseCost {
  Eigen::Vector3d t_measured;
  Eigen::Quaterniond q_measured;
  double sqrt_weight;

  template <typename T>
  bool operator()(const T* q_a, const T* t_a, const T* q_b, const T* t_b, T* residual) const {
    // Parameters are w_T_c (rotation q, position t) here, unlike the bundle's c_T_w.
    const Eigen::Map<const Eigen::Quaternion<T>> qa(q_a), qb(q_b);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> ta(t_a), tb(t_b);
    const Eigen::Quaternion<T> qa_inv = qa.conjugate();
    const Eigen::Quaternion<T> q_ab = qa_inv * qb;
    const Eigen::Matrix<T, 3, 1> t_ab = qa_inv * (tb - ta);
    const Eigen::Quaternion<T> dq = q_measured.template cast<T>() * q_ab.conjugate();
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(residual);
    r.template head<3>() = (t_ab - t_measured.template cast<T>()) * T(sqrt_weight);
    r.template tail<3>() = T(2.0) * dq.vec() * T(sqrt_weight);
    return true;
  }
};

}  // namespace

void optimize_pose_graph(std::map<KeyframeId, Eigen::Isometry3d>& w_T_c,
                         const std::set<KeyframeId>& fixed, const std::vector<PoseGraphEdge>& edges,
                         int threads) {
  struct WorldPose {
    std::array<double, 4> q{};
    std::array<double, 3> t{};
  };
  std::map<KeyframeId, WorldPose> poses;
  for (const auto& [id, pose] : w_T_c) {
    WorldPose p;
    Eigen::Map<Eigen::Quaterniond>(p.q.data()) = Eigen::Quaterniond(pose.rotation()).normalized();
    Eigen::Map<Eigen::Vector3d>(p.t.data()) = pose.translation();
    poses.emplace(id, p);
  }
  ceres::Problem::Options problem_options;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::EigenQuaternionManifold quaternion;
  ceres::Problem problem(problem_options);
  for (auto& [id, p] : poses) {
    problem.AddParameterBlock(p.q.data(), 4, &quaternion);
    problem.AddParameterBlock(p.t.data(), 3);
    if (fixed.contains(id)) {
      problem.SetParameterBlockConstant(p.q.data());
      problem.SetParameterBlockConstant(p.t.data());
    }
  }
  for (const PoseGraphEdge& e : edges) {
    auto a = poses.find(e.from);
    auto b = poses.find(e.to);
    if (a == poses.end() || b == poses.end()) continue;
    auto* cost = new ceres::AutoDiffCostFunction<RelativePoseCost, 6, 4, 3, 4, 3>(
        new RelativePoseCost{e.from_T_to.translation(), Eigen::Quaterniond(e.from_T_to.rotation()),
                             std::sqrt(e.weight)});
    problem.AddResidualBlock(cost, nullptr, a->second.q.data(), a->second.t.data(),
                             b->second.q.data(), b->second.t.data());
  }
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(ceres::SPARSE_NORMAL_CHOLESKY, 20, threads), &problem, &summary);
  for (auto& [id, pose] : w_T_c) {
    if (fixed.contains(id)) continue;
    const WorldPose& p = poses.at(id);
    pose = Eigen::Isometry3d::Identity();
    pose.linear() = Eigen::Map<const Eigen::Quaterniond>(p.q.data()).normalized().toRotationMatrix();
    pose.translation() = Eigen::Map<const Eigen::Vector3d>(p.t.data());
  }
}

}  // namespace vkloco::slam
