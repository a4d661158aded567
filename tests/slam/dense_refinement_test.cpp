// The dense refinement on an analytic scene: a corner of a room (floor and two walls) and
// a box on the floor, seen by five keyframes; one keyframe's pose off by 3 cm and 1.5 deg
// is brought back by the others' depth.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "vkloco/error.hpp"
#include "vkloco/slam/dense_refinement.hpp"

namespace vkloco::slam {
namespace {

// Points of the scene in the world, 1 cm apart: the floor z = 0 and walls x = 3, y = 2
// (3 x 3 m patches), and the box [1.5, 2] x [0.5, 1.2] x [0, 0.8].
std::vector<Eigen::Vector3d> scene_points(bool floor_only = false) {
  std::vector<Eigen::Vector3d> points;
  for (double a = 0.0; a < 3.0; a += 0.02) {
    for (double b = 0.0; b < 3.0; b += 0.02) {
      points.emplace_back(a, b - 1.0, 0.0);
      if (floor_only) continue;
      points.emplace_back(3.0, b - 1.0, a);
      points.emplace_back(a, 2.0, b);
    }
  }
  if (floor_only) return points;
  for (double a = 0.0; a < 0.8; a += 0.01) {
    for (double b = 0.0; b < 0.7; b += 0.01) {
      points.emplace_back(1.5, 0.5 + b, a);
      points.emplace_back(2.0, 0.5 + b, a);
      points.emplace_back(1.5 + b * 0.5 / 0.7, 0.5, a);
      points.emplace_back(1.5 + b * 0.5 / 0.7, 1.2, a);
      points.emplace_back(1.5 + b * 0.5 / 0.7, 0.5 + a * 0.7 / 0.8, 0.8);
    }
  }
  return points;
}

Eigen::Isometry3d camera_at(double x, double y, double yaw_rad) {
  // Looking along yaw, 25 deg down, 1.5 m above the floor; x right, y down, z ahead.
  const Eigen::Vector3d ahead(std::cos(yaw_rad) * std::cos(0.44), std::sin(yaw_rad) * std::cos(0.44), -std::sin(0.44));
  Eigen::Isometry3d w_T_c = Eigen::Isometry3d::Identity();
  w_T_c.linear().col(2) = ahead;
  w_T_c.linear().col(0) = ahead.cross(Eigen::Vector3d::UnitZ()).normalized();
  w_T_c.linear().col(1) = ahead.cross(w_T_c.linear().col(0));
  w_T_c.translation() = Eigen::Vector3d(x, y, 1.5);
  return w_T_c;
}

// The scene's points in front of the camera within 3 m, with 2 mm of noise.
std::vector<Eigen::Vector3f> seen_from(const Eigen::Isometry3d& w_T_c, std::mt19937& random, bool floor_only = false) {
  std::normal_distribution<double> noise(0.0, 0.002);
  std::vector<Eigen::Vector3f> out;
  for (const Eigen::Vector3d& p_w : scene_points(floor_only)) {
    const Eigen::Vector3d p = w_T_c.inverse() * p_w;
    if (p.z() < 0.3 || p.norm() > 3.0 || std::abs(p.x()) > p.z() || std::abs(p.y()) > p.z()) continue;
    out.push_back((p + Eigen::Vector3d(noise(random), noise(random), noise(random))).cast<float>());
  }
  return out;
}

TEST(DenseRefinement, BringsAKeyframeThatIsOffBackOntoTheOthersDepth) {
  std::mt19937 random(5);
  Map map;
  std::vector<std::vector<Eigen::Vector3f>> clouds;
  std::vector<Eigen::Isometry3d> truth;
  for (int k = 0; k < 5; ++k) {
    truth.push_back(camera_at(0.1 * k, -0.05 * k, 0.35 + 0.08 * k));
    map.keyframes.push_back({.id = k, .timestamp_s = double(k), .w_T_c = truth.back()});
    clouds.push_back(seen_from(truth.back(), random));
  }
  Eigen::Isometry3d off = Eigen::Isometry3d::Identity();
  off.translation() = Eigen::Vector3d(0.02, -0.02, 0.01);
  off.linear() = Eigen::AngleAxisd(0.026, Eigen::Vector3d(0.3, 0.4, 1.0).normalized()).toRotationMatrix();
  map.keyframes[2].w_T_c = off * truth[2];
  // A map point created by keyframe 2 moves with it.
  map.points.push_back({.id = 0, .position_w = off * Eigen::Vector3d(2.0, 0.8, 0.8), .reference_keyframe = 2});

  const DenseRefinementStats stats = refine_keyframes(map, clouds);
  EXPECT_GE(stats.constraints, 8u);
  EXPECT_GT(stats.max_correction_m, 0.02);
  for (int k = 0; k < 5; ++k) {
    const Eigen::Isometry3d error = truth[std::size_t(k)].inverse() * map.keyframes[std::size_t(k)].w_T_c;
    EXPECT_LT(error.translation().norm(), 0.003) << "keyframe " << k;
    EXPECT_LT(Eigen::AngleAxisd(error.linear()).angle(), 0.1 * M_PI / 180.0) << "keyframe " << k;
  }
  EXPECT_LT((map.points[0].position_w - Eigen::Vector3d(2.0, 0.8, 0.8)).norm(), 0.005);
}

// Depth of a bare floor holds a keyframe's height and tilt, not where it is along the
// floor or its heading: those must stay as the SLAM's features put them, not slide with
// an ICP that has nothing to hold them (a mapping walk over the lab's floor, looking
// down, drifted 27 cm that way).
TEST(DenseRefinement, LeavesWhatABareFloorCannotTellAsItWas) {
  std::mt19937 random(7);
  Map map;
  std::vector<std::vector<Eigen::Vector3f>> clouds;
  std::vector<Eigen::Isometry3d> truth;
  for (int k = 0; k < 8; ++k) {
    truth.push_back(camera_at(0.08 * k, 0.03 * k, 0.3 + 0.05 * k));
    map.keyframes.push_back({.id = k, .timestamp_s = double(k), .w_T_c = truth.back()});
    clouds.push_back(seen_from(truth.back(), random, true));
  }
  // Keyframe 3 is 2 cm too high: the floor says so.
  Eigen::Isometry3d high = Eigen::Isometry3d::Identity();
  high.translation() = Eigen::Vector3d(0.0, 0.0, 0.02);
  map.keyframes[3].w_T_c = high * truth[3];

  const DenseRefinementStats stats = refine_keyframes(map, clouds);
  EXPECT_GE(stats.constraints, 7u);
  for (int k = 0; k < 8; ++k) {
    const Eigen::Isometry3d error = truth[std::size_t(k)].inverse() * map.keyframes[std::size_t(k)].w_T_c;
    const Eigen::Vector3d error_w = truth[std::size_t(k)].linear() * error.translation();
    EXPECT_LT(error_w.head<2>().norm(), 0.003) << "keyframe " << k << " slid along the floor";
    EXPECT_LT(std::abs(error_w.z()), 0.004) << "keyframe " << k << " height";
    EXPECT_LT(Eigen::AngleAxisd(error.linear()).angle(), 0.15 * M_PI / 180.0) << "keyframe " << k;
  }
}

TEST(DenseRefinement, NeedsOneCloudPerKeyframe) {
  Map map;
  map.keyframes.push_back({.id = 0});
  EXPECT_THAT([&] { refine_keyframes(map, {}); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr("0 depth clouds for 1 keyframes")));
}

}  // namespace
}  // namespace vkloco::slam
