#include "vkloco/mission/scene_camera.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "support/gpu_fixture.hpp"
#include "vkloco/camera/camera_model.hpp"
#include "vkloco/sensor/scenario.hpp"

namespace vkloco::mission {
namespace {

using SceneCameraTest = test::GpuTest;

camera::Calibration calibration() {
  return camera::read_calibration(VKLOCO_ASSETS_DIR "/calibrations/azure_kinect_wfov_2x2binned.json");
}

SceneModels models() {
  return {.lab = VKLOCO_ASSETS_DIR "/models/lab.glb",
          .machine = VKLOCO_ASSETS_DIR "/models/unwinder.glb",
          .machine_name = "unwinder",
          .object = VKLOCO_ASSETS_DIR "/models/bobbin.glb",
          .object_name = "bobbin"};
}

// A camera at `eye` looking at `target`, OpenCV axes, the image's y down.
Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = z.cross(x);
  pose.linear().col(2) = z;
  pose.translation() = eye;
  return pose;
}

// The measured depth where a world point projects, metres (nullopt outside the image).
std::optional<double> depth_at(const sensor::SensorFrame& frame, const camera::Calibration& c,
                               const Eigen::Vector3d& point_w) {
  const Eigen::Vector3d point_c = frame.w_T_c.inverse() * point_w;
  const camera::CameraModel<double> model(c.depth);
  const std::optional<Eigen::Vector2d> pixel = model.project(point_c);
  if (!pixel) return std::nullopt;
  const int u = int(std::lround(pixel->x())), v = int(std::lround(pixel->y()));
  return frame.depth.pixels[std::size_t(v) * frame.depth.width + u] * c.depth_scale;
}

TEST_F(SceneCameraTest, ShowsTheObjectWhereTheWorldPutsItWithTheArmsInFront) {
  const camera::Calibration kinect_calibration = calibration();
  SceneCamera camera = SceneCamera::create(context(), kinect_calibration, models(), {.seed = 1, .color = false});
  SceneState state;
  state.lab_T_machine = sensor::lab_T_unwinder();
  state.lab_T_object = Eigen::Translation3d(1.0, 0.0, 0.665) * Eigen::Isometry3d::Identity();
  state.lab_T_camera = look_at({0.0, 0.0, 1.6}, {1.0, 0.0, 0.7});
  const Eigen::Vector3d hand_w(0.55, -0.25, 0.9);
  state.arms = {{.shoulder_w = {0.1, -0.22, 1.35}, .hand_w = hand_w, .elbow_towards_w = {0.0, -1.0, -1.0}}};
  const sensor::SensorFrame frame = camera.capture(state);

  ASSERT_EQ(frame.objects.size(), 2u);
  EXPECT_EQ(frame.objects[1].name, "bobbin");
  EXPECT_TRUE((frame.objects[1].c_T_o.translation() - (state.lab_T_camera.inverse() * state.lab_T_object).translation())
                  .isZero(1e-9));
  // The bobbin's axle between the rims, seen from above.
  const Eigen::Vector3d axle_top_w(1.0, 0.0, 0.665 + 0.03);
  const std::optional<double> axle_depth = depth_at(frame, kinect_calibration, axle_top_w);
  ASSERT_TRUE(axle_depth);
  EXPECT_NEAR(*axle_depth, (frame.w_T_c.inverse() * axle_top_w).z(), 0.03);
  // The arm (its hand or the forearm before it) hides what is behind the hand, and goes
  // with the arm.
  const std::optional<double> with_arm = depth_at(frame, kinect_calibration, hand_w);
  state.arms.clear();
  const std::optional<double> without_arm = depth_at(camera.capture(state), kinect_calibration, hand_w);
  ASSERT_TRUE(with_arm && without_arm);
  const double hand_z = (frame.w_T_c.inverse() * hand_w).z();
  EXPECT_LT(*with_arm, hand_z);
  EXPECT_GT(*with_arm, hand_z - 0.4);
  EXPECT_GT(*without_arm, hand_z + 0.1);
}

}  // namespace
}  // namespace vkloco::mission
