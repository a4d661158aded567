// The mission loop's perception on the paper's scene (Sec. VI-B): the lab mapped from the
// route walked beforehand (robot-route), then a humanoid rolls the bobbin along it
// (bobbin-robot) while the pipeline tracks the bobbin, masks it and localizes the camera in
// that map. The bobbin is placed once, from its true pose in the map, as a mission places
// it from the enriched map.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "support/gpu_fixture.hpp"
#include "vkloco/error.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/perception/pipeline.hpp"
#include "vkloco/sensor/robot_arms.hpp"
#include "vkloco/sensor/scenario.hpp"
#include "vkloco/sensor/synthetic_kinect.hpp"
#include "vkloco/slam_input/slam_input.hpp"

namespace vkloco::perception {
namespace {

using PerceptionPipeline = test::GpuTest;

constexpr double kFrameRateHz = 30.0;

camera::Calibration calibration() {
  return camera::read_calibration(VKLOCO_ASSETS_DIR "/calibrations/azure_kinect_wfov_2x2binned.json");
}

// Frames of a scenario from the synthetic Kinect, with their truth.
class ScenarioCamera {
 public:
  ScenarioCamera(const gpu::Context& context, const std::string& name)
      : scenario_(sensor::make_scenario(name, VKLOCO_ASSETS_DIR "/models")),
        kinect_(sensor::SyntheticKinect::create(context, calibration(), {.seed = 5})) {
    for (const sensor::ScenarioModel& m : scenario_.models) handles_.push_back(kinect_.add_model(m.model));
  }

  sensor::SensorFrame capture(int index) {
    const sensor::ScenarioPoses poses = scenario_.poses_at(index / kFrameRateHz);
    std::vector<sensor::Placement> scene;
    for (std::size_t i = 0; i < scenario_.models.size(); ++i) {
      scene.push_back({.model = handles_[i], .w_T_o = poses.w_T_o[i],
                       .name = scenario_.models[i].ground_truth ? scenario_.models[i].name : ""});
    }
    lab_T_object_ = poses.w_T_o;
    return kinect_.capture(std::uint64_t(index), poses.w_T_c, scene);
  }
  // Where each model was in the last capture.
  const std::vector<Eigen::Isometry3d>& lab_T_object() const { return lab_T_object_; }
  std::size_t model_index(const std::string& name) const {
    for (std::size_t i = 0; i < scenario_.models.size(); ++i) {
      if (scenario_.models[i].name == name) return i;
    }
    ADD_FAILURE() << "no model " << name;
    return 0;
  }

 private:
  sensor::Scenario scenario_;
  sensor::SyntheticKinect kinect_;
  std::vector<std::uint32_t> handles_;
  std::vector<Eigen::Isometry3d> lab_T_object_;
};

Eigen::Vector3d gravity_in(const Eigen::Isometry3d& lab_T_c) { return lab_T_c.linear().transpose() * -Eigen::Vector3d::UnitZ(); }

double angle_deg(const Eigen::Isometry3d& a_T_b) {
  return Eigen::AngleAxisd(a_T_b.linear()).angle() * 180.0 / std::numbers::pi;
}

TEST_F(PerceptionPipeline, TracksMasksAndLocalizesWhileTheBobbinIsRolled) {
  constexpr int kMapFrames = 90;
  constexpr int kFrames = 40;
  const camera::Calibration kinect_calibration = calibration();
  const slam_input::SlamInput input = slam_input::SlamInput::create(kinect_calibration);

  // The prior map: the route, mapped; its frame is the first camera's.
  ScenarioCamera route(context(), "robot-route");
  slam::Slam mapper = slam::Slam::create(input.camera(), {.mode = slam::Mode::mapping, .deterministic = true});
  Eigen::Isometry3d map_T_lab = Eigen::Isometry3d::Identity();
  for (int f = 0; f < kMapFrames; ++f) {
    const sensor::SensorFrame frame = route.capture(f);
    const slam::TrackResult tracked = mapper.track(input.make_frame(f / kFrameRateHz, frame.depth, f / kFrameRateHz, *frame.rgb));
    ASSERT_TRUE(tracked.w_T_c) << "route frame " << f;
    if (f == 0) map_T_lab = *tracked.w_T_c * input.c_T_depth() * frame.w_T_c.inverse();
  }
  mapper.optimize();

  const std::vector<TrackedObjectSpec> objects{
      {.name = "bobbin", .model = mesh::load_model(VKLOCO_ASSETS_DIR "/models/bobbin.glb"),
       .rolling_axis_o = Eigen::Vector3d::UnitY(), .round_about_axis = true}};
  PipelineOptions options;
  options.slam = {.mode = slam::Mode::map_localize, .deterministic = true};
  Pipeline pipeline = Pipeline::create(context(), kinect_calibration, objects, mapper.map(), options);

  ScenarioCamera robot(context(), "bobbin-robot");
  const std::size_t bobbin = robot.model_index("bobbin");
  int tracked_frames = 0, reused = 0, first_localized = -1;
  double worst_object_m = 0.0, worst_object_deg = 0.0, worst_camera_m = 0.0;
  // The robot's odometry: exact here, in a frame of its own.
  const Eigen::Isometry3d odom_T_lab = Eigen::Translation3d(2.0, -1.0, 0.0) * Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ());
  for (int f = 0; f < kFrames; ++f) {
    const sensor::SensorFrame frame = robot.capture(f);
    const FrameResult result = pipeline.process({.depth_time_s = f / kFrameRateHz, .depth = frame.depth,
                                                 .color_time_s = f / kFrameRateHz, .color = *frame.rgb,
                                                 .gravity_depth = gravity_in(frame.w_T_c),
                                                 .odom_T_depth = odom_T_lab * frame.w_T_c});
    ASSERT_EQ(result.objects.size(), 1u);
    if (first_localized < 0) {
      // Until the SLAM has found the camera in the map, the bobbin has no place in the
      // camera: it is placed then, as a mission places it from the enriched map.
      EXPECT_EQ(result.objects[0].estimate.state, track::TrackingState::uninitialized);
      EXPECT_EQ(result.mask.objects, 0u);
      if (result.map_T_depth) {
        first_localized = f;
        pipeline.place_object(0, map_T_lab * robot.lab_T_object()[bobbin]);
      }
      continue;
    }
    ASSERT_TRUE(result.map_T_depth) << "frame " << f << ": the SLAM lost the camera";
    EXPECT_EQ(result.localization, Localization::slam) << "frame " << f;
    EXPECT_FALSE(result.refused_slam_pose) << "frame " << f;
    worst_camera_m = std::max(worst_camera_m, (result.map_T_depth->translation() -
                                               (map_T_lab * frame.w_T_c).translation()).norm());
    ASSERT_TRUE(result.objects[0].map_T_o) << "frame " << f;
    EXPECT_EQ(result.mask.objects, 1u);
    EXPECT_GT(result.mask.zeroed_pixels, 1000u) << "frame " << f << ": the bobbin was not masked";
    tracked_frames += result.objects[0].estimate.state == track::TrackingState::tracking ? 1 : 0;
    reused += result.mask.reused_render ? 1 : 0;
    const Eigen::Isometry3d error = (map_T_lab * robot.lab_T_object()[bobbin]).inverse() * *result.objects[0].map_T_o;
    worst_object_m = std::max(worst_object_m, error.translation().norm());
    worst_object_deg = std::max(worst_object_deg, angle_deg(error));
  }
  ASSERT_GE(first_localized, 0) << "the SLAM never found the camera in the map";
  EXPECT_LE(first_localized, 5);
  const int frames = kFrames - 1 - first_localized;
  EXPECT_EQ(tracked_frames, frames);
  // The tracker's render stands in for a second one nearly always (mask_reuse_benchmark).
  EXPECT_GE(reused, frames * 3 / 4);
  // The object in the map carries both errors, the SLAM's and the tracker's.
  EXPECT_LT(worst_camera_m, 0.03);
  EXPECT_LT(worst_object_m, 0.04);
  EXPECT_LT(worst_object_deg, 2.0);
  std::printf("perception: localized from frame %d, %d/%d frames tracked, %d masks from the tracker's render, "
              "worst camera %.1f mm, bobbin in the map %.1f mm / %.2f deg\n",
              first_localized, tracked_frames, frames, reused, worst_camera_m * 1e3, worst_object_m * 1e3, worst_object_deg);
}

// A wall 2 m away and a grey image, as the camera gives them, with the robot's parts at
// `parts`.
Frame wall_frame(const camera::Calibration& kinect, int index, std::vector<RobotPartPose> parts) {
  const auto wall_units = static_cast<std::uint16_t>(std::lround(2.0 / kinect.depth_scale));
  return {.depth_time_s = index / kFrameRateHz,
          .depth = {.width = kinect.depth.width,
                    .height = kinect.depth.height,
                    .pixels = std::vector<std::uint16_t>(std::size_t(kinect.depth.width * kinect.depth.height), wall_units)},
          .color_time_s = index / kFrameRateHz,
          .color = {.width = kinect.color->width,
                    .height = kinect.color->height,
                    .channels = 3,
                    .pixels = std::vector<std::uint8_t>(std::size_t(kinect.color->width * kinect.color->height * 3), 128)},
          .robot_parts = std::move(parts)};
}

// The forearm across the view half a metre ahead: its 0.30 x 0.09 m cover about
// 0.30 x 0.09 / 0.5^2 of a 250 px focal length squared, some 6700 pixels, and the margin.
const RobotPartPose kForearmAhead{.part = 0, .depth_T_part = Eigen::Isometry3d(Eigen::Translation3d(-0.15, 0.0, 0.5))};

// The bobbin, never placed, and the robot's forearm, mapping: nothing but the forearm
// can be masked.
Pipeline forearm_pipeline(const gpu::Context& device, const camera::Calibration& kinect) {
  const std::vector<TrackedObjectSpec> bobbin{
      {.name = "bobbin", .model = mesh::load_model(VKLOCO_ASSETS_DIR "/models/bobbin.glb"), .rolling_axis_o = {}}};
  const sensor::ArmGeometry arms;
  PipelineOptions mapping;
  mapping.slam.mode = slam::Mode::mapping;
  return Pipeline::create(device, kinect, bobbin, slam::Map{}, mapping,
                          {{.name = "forearm", .model = sensor::arm_segment_model(arms.forearm_m, arms)}});
}

TEST_F(PerceptionPipeline, TheRobotsPartsAreMaskedOutOfTheSlamsFrameWhereItsKinematicsPutThem) {
  const camera::Calibration kinect = calibration();
  Pipeline pipeline = forearm_pipeline(context(), kinect);
  const FrameResult without = pipeline.process(wall_frame(kinect, 0, {}));
  EXPECT_EQ(without.mask.robot_parts, 0u);
  EXPECT_EQ(without.mask.zeroed_pixels, 0u);
  const FrameResult with = pipeline.process(wall_frame(kinect, 1, {kForearmAhead}));
  EXPECT_EQ(with.mask.robot_parts, 1u);
  EXPECT_GT(with.mask.zeroed_pixels, 4000u);
  EXPECT_LT(with.mask.zeroed_pixels, 20000u);
  EXPECT_THROW(pipeline.process(wall_frame(kinect, 2, {{.part = 1, .depth_T_part = Eigen::Isometry3d::Identity()}})),
               Error);
}

TEST_F(PerceptionPipeline, AFrameTheGpuFailsReachesNeitherTheSlamNorTheControllerAndTheNextGoesOnOnANewDevice) {
  const camera::Calibration kinect = calibration();
  for (const gpu::InjectedFault fault : {gpu::InjectedFault::device_lost, gpu::InjectedFault::submission_fails}) {
    SCOPED_TRACE(fault == gpu::InjectedFault::device_lost ? "lost device" : "failed submission");
    const gpu::Context device = gpu::Context::create({.validation = true});
    Pipeline pipeline = forearm_pipeline(device, kinect);
    const FrameResult before = pipeline.process(wall_frame(kinect, 0, {kForearmAhead}));
    EXPECT_FALSE(before.gpu_fault);
    EXPECT_GT(before.mask.zeroed_pixels, 4000u);
    device.inject_fault(fault);
    const FrameResult failed = pipeline.process(wall_frame(kinect, 1, {kForearmAhead}));
    ASSERT_TRUE(failed.gpu_fault);
    EXPECT_NE(failed.gpu_fault->find(device.device().name), std::string::npos) << *failed.gpu_fault;
    ASSERT_EQ(failed.objects.size(), 1u);
    // Never placed, the bobbin has no pose to lose; nothing reports one as tracked.
    EXPECT_EQ(failed.objects[0].estimate.state, track::TrackingState::uninitialized);
    EXPECT_FALSE(failed.objects[0].map_T_o);
    EXPECT_FALSE(failed.slam.w_T_c) << "a frame that could not be masked went to the SLAM";
    const FrameResult after = pipeline.process(wall_frame(kinect, 2, {kForearmAhead}));
    EXPECT_FALSE(after.gpu_fault);
    EXPECT_GT(after.mask.zeroed_pixels, 4000u) << "the mask did not come back";
    EXPECT_EQ(device.device_lost(), fault == gpu::InjectedFault::device_lost);
    for (const gpu::ValidationMessage& m : device.validation_messages()) ADD_FAILURE() << m.text;
  }
}

TEST_F(PerceptionPipeline, RefusesNoObjectAndANegativeMargin) {
  const camera::Calibration kinect_calibration = calibration();
  const auto message = [&](const std::vector<TrackedObjectSpec>& objects, const PipelineOptions& options) {
    try {
      Pipeline::create(context(), kinect_calibration, objects, slam::Map{}, options);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message({}, {}), "perception: no object to track");
  const std::vector<TrackedObjectSpec> bobbin{
      {.name = "bobbin", .model = mesh::load_model(VKLOCO_ASSETS_DIR "/models/bobbin.glb"), .rolling_axis_o = {}}};
  PipelineOptions negative;
  negative.mask_margin_px = -1;
  EXPECT_EQ(message(bobbin, negative), "perception: the mask margin must be >= 0 pixels, got -1");
}

}  // namespace
}  // namespace vkloco::perception
