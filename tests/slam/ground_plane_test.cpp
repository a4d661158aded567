// The floor and the map's floor frame on analytic clouds (a room: a floor, a larger wall,
// a table top above the floor), and gravity from specific forces.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "vkloco/error.hpp"
#include "vkloco/slam/ground_plane.hpp"

namespace vkloco::slam {
namespace {

using ::testing::HasSubstr;

// Points on a w x h patch of the plane through `origin` spanned by `a` and `b`, spaced
// `step_m`, with Gaussian noise along the normal.
void add_patch(DenseCloud& cloud, const Eigen::Vector3d& origin, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
               double w_m, double h_m, double step_m, double noise_m, std::mt19937& random) {
  std::normal_distribution<double> noise(0.0, noise_m);
  const Eigen::Vector3d n = a.cross(b).normalized();
  for (double s = 0.0; s < w_m; s += step_m) {
    for (double t = 0.0; t < h_m; t += step_m) {
      cloud.points_w.push_back((origin + s * a + t * b + noise(random) * n).cast<float>());
      cloud.normals_w.push_back(n.cast<float>());
    }
  }
}

// A room in a frame tilted 12 deg about x and shifted: floor 4 x 3 m at z = 0, a wall of
// 5 x 3 m (more points than the floor) at x = 2, a table top at z = 0.75 large enough to
// be a floor candidate.
struct Room {
  Eigen::Isometry3d w_T_room = Eigen::Isometry3d::Identity();
  DenseCloud cloud{.voxel_m = 0.03};
};

Room make_room() {
  Room room;
  room.w_T_room.linear() = Eigen::AngleAxisd(0.21, Eigen::Vector3d::UnitX()).toRotationMatrix();
  room.w_T_room.translation() = Eigen::Vector3d(0.3, -0.2, 1.4);
  std::mt19937 random(7);
  DenseCloud local{.voxel_m = 0.03};
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  add_patch(local, {-2, -1.5, 0}, x, y, 4.0, 3.0, 0.03, 0.003, random);
  add_patch(local, {2, -2.5, 0}, y, z, 5.0, 3.0, 0.025, 0.003, random);
  add_patch(local, {-1, -0.5, 0.75}, x, y, 1.6, 1.4, 0.02, 0.003, random);  // 5600 points
  for (std::size_t i = 0; i < local.points_w.size(); ++i) {
    room.cloud.points_w.push_back((room.w_T_room * local.points_w[i].cast<double>()).cast<float>());
    room.cloud.normals_w.push_back((room.w_T_room.linear() * local.normals_w[i].cast<double>()).cast<float>());
  }
  return room;
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

TEST(GroundPlane, FindsTheFloorBelowTheTableAndBesideTheLargerWall) {
  const Room room = make_room();
  const Eigen::Vector3d true_up = room.w_T_room.linear().col(2);
  // An up hint 8 deg off, as the cameras' mean -y of a hand-held walk might be.
  const Eigen::Vector3d hint = Eigen::AngleAxisd(0.14, Eigen::Vector3d::UnitY()) * true_up;
  const GroundPlane g = fit_ground_plane(room.cloud, hint);
  EXPECT_LT(angle_deg(g.normal_w, true_up), 0.1);
  // The room's origin lies on the floor.
  EXPECT_NEAR(g.normal_w.dot(room.w_T_room.translation()) + g.offset_m, 0.0, 0.002);
  EXPECT_NEAR(g.rms_m, 0.003, 0.001);
  EXPECT_GT(g.inliers, 12000);
  EXPECT_FALSE(g.gravity_angle_rad.has_value());
}

TEST(GroundPlane, NoPlaneNearUpIsAClearError) {
  const Room room = make_room();
  const Eigen::Vector3d sideways = room.w_T_room.linear().col(1);
  EXPECT_THAT([&] { fit_ground_plane(room.cloud, sideways, {.max_tilt_rad = 0.2}); },
              ::testing::ThrowsMessage<Error>(HasSubstr("did not see enough floor")));
  EXPECT_THAT([&] { fit_ground_plane(DenseCloud{}, Eigen::Vector3d::UnitZ()); },
              ::testing::ThrowsMessage<Error>(HasSubstr("did not see enough floor")));
  EXPECT_THROW(fit_ground_plane(room.cloud, Eigen::Vector3d::Zero()), Error);
}

TEST(GroundPlane, TheFloorFrameStandsTheFirstCameraOnTheFloorLookingAlongX) {
  const Room room = make_room();
  const GroundPlane g = fit_ground_plane(room.cloud, room.w_T_room.linear().col(2));
  // A camera 1.5 m above the floor looking along the room's y, 20 deg down.
  Eigen::Isometry3d room_T_camera = Eigen::Isometry3d::Identity();
  room_T_camera.linear().col(2) = Eigen::Vector3d(0, std::cos(0.35), -std::sin(0.35));
  room_T_camera.linear().col(0) = room_T_camera.linear().col(2).cross(Eigen::Vector3d::UnitZ()).normalized();
  room_T_camera.linear().col(1) = room_T_camera.linear().col(2).cross(room_T_camera.linear().col(0));
  room_T_camera.translation() = Eigen::Vector3d(0.4, 0.2, 1.5);
  const Eigen::Isometry3d w_T_camera = room.w_T_room * room_T_camera;
  const Eigen::Isometry3d floor_T_w = floor_frame(g, w_T_camera);
  const Eigen::Isometry3d floor_T_camera = floor_T_w * w_T_camera;
  EXPECT_NEAR(floor_T_camera.translation().x(), 0.0, 1e-9);
  EXPECT_NEAR(floor_T_camera.translation().y(), 0.0, 1e-9);
  EXPECT_NEAR(floor_T_camera.translation().z(), 1.5, 0.003);
  const Eigen::Vector3d view = floor_T_camera.linear().col(2);
  EXPECT_NEAR(view.y(), 0.0, 1e-9);
  EXPECT_GT(view.x(), 0.9);
  EXPECT_NEAR(std::atan2(-view.z(), view.x()), 0.35, 0.002);

  // The whole map moved into that frame: its floor is z = 0, z up.
  Map map;
  map.keyframes.push_back({.id = 0, .w_T_c = w_T_camera});
  map.points.push_back({.id = 0, .position_w = room.w_T_room * Eigen::Vector3d(1.0, 1.0, 0.0)});
  map.enrichment.cloud = room.cloud;
  map.enrichment.ground = g;
  transform_map(map, floor_T_w);
  EXPECT_LT(angle_deg(map.enrichment.ground->normal_w, Eigen::Vector3d::UnitZ()), 1e-6);
  EXPECT_NEAR(map.enrichment.ground->offset_m, 0.0, 1e-9);
  EXPECT_NEAR(map.points[0].position_w.z(), 0.0, 0.003);
  EXPECT_TRUE(map.keyframes[0].w_T_c.isApprox(floor_T_camera, 1e-12));
  EXPECT_NEAR(map.enrichment.cloud.points_w[0].z(), 0.0, 0.015);
  EXPECT_NEAR(map.enrichment.cloud.normals_w[0].z(), 1.0, 1e-5);
}

TEST(GroundPlane, NotARigidMotionIsAnError) {
  Map map;
  Eigen::Isometry3d scaled = Eigen::Isometry3d::Identity();
  scaled.linear() *= 2.0;
  EXPECT_THROW(transform_map(map, scaled), Error);
}

TEST(Gravity, TheMeanSpecificForceOfAWalkIsUp) {
  // A walk that speeds up and slows down (zero mean acceleration) with a swaying centripetal
  // term, in a map whose up is tilted 30 deg.
  const Eigen::Vector3d up = Eigen::AngleAxisd(0.52, Eigen::Vector3d::UnitX()) * Eigen::Vector3d::UnitZ();
  std::vector<SpecificForce> samples;
  std::mt19937 random(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (int k = 0; k < 4000; ++k) {
    const double t = k / 200.0;
    const Eigen::Vector3d motion(0.8 * std::sin(2.0 * M_PI * t / 5.0), 0.5 * std::cos(2.0 * M_PI * t / 4.0), 0.0);
    samples.push_back({.force_w = 9.81 * up + motion + Eigen::Vector3d(noise(random), noise(random), noise(random))});
  }
  const GravityEstimate g = estimate_gravity(samples);
  EXPECT_LT(angle_deg(g.up_w, up), 0.2);
  EXPECT_NEAR(g.consistency, 1.0, 0.01);
  EXPECT_EQ(g.samples, 4000u);
  EXPECT_THAT([] { estimate_gravity({}); }, ::testing::ThrowsMessage<Error>(HasSubstr("no accelerometer sample")));
  const std::vector<SpecificForce> tiny(10, SpecificForce{.force_w = Eigen::Vector3d(0, 0, 0.5)});
  EXPECT_THAT([&] { estimate_gravity(tiny); }, ::testing::ThrowsMessage<Error>(HasSubstr("not about 9.81")));
}

TEST(Gravity, UpFromCamerasIsTheMeanOfTheirMinusY) {
  Map map;
  Eigen::Isometry3d upright = Eigen::Isometry3d::Identity();
  upright.linear() << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // z forward = world y, y down = world -z
  map.keyframes.push_back({.id = 0, .w_T_c = upright});
  EXPECT_LT(angle_deg(up_from_cameras(map), Eigen::Vector3d::UnitZ()), 1e-9);
  EXPECT_THROW(up_from_cameras(Map{}), Error);
}

}  // namespace
}  // namespace vkloco::slam
