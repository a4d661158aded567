// The frame in one submission (FrameSubmission::one) against today's path, whose steps
// are solved on the host: on the synthetic Kinect's noisy frames of the scenarios, every
// pose within 1e-5 m and 1e-5 rad of the host's and every state the same, with the GPU's
// solve in double (lavapipe has shaderFloat64) and in float (the path of devices without
// it).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "support/gpu_fixture.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/sensor/scenario.hpp"
#include "vkloco/sensor/synthetic_kinect.hpp"
#include "vkloco/track/tracker.hpp"

namespace vkloco::track {
namespace {

using OneSubmission = test::GpuTest;

struct CapturedRun {
  sensor::Scenario scenario;
  std::vector<sensor::SensorFrame> frames;
  camera::Calibration calibration;
};

// `frames` frames of the scenario from its start, noisy, rendered on the GPU: both paths
// see the same bytes, so where they come from does not matter here, only that they are
// as noisy as the camera's (the data-driven robust scale and the early stop act on it).
CapturedRun capture(const gpu::Context& context, const std::string& name, int frames) {
  CapturedRun run{.scenario = sensor::make_scenario(name, VKLOCO_ASSETS_DIR "/models"),
          .frames = {},
          .calibration = camera::read_calibration(VKLOCO_ASSETS_DIR "/calibrations/azure_kinect_wfov_2x2binned.json")};
  sensor::SyntheticKinect kinect =
      sensor::SyntheticKinect::create(context, run.calibration, {.seed = 7, .color = false});
  std::vector<std::uint32_t> ids;
  for (const sensor::ScenarioModel& m : run.scenario.models) ids.push_back(kinect.add_model(m.model, m.original));
  for (int f = 0; f < frames; ++f) {
    const sensor::ScenarioPoses poses = run.scenario.poses_at(f / 30.0);
    std::vector<sensor::Placement> scene;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      const sensor::ScenarioModel& m = run.scenario.models[i];
      scene.push_back({.model = ids[i], .w_T_o = poses.w_T_o[i], .name = m.ground_truth ? m.name : ""});
    }
    run.frames.push_back(kinect.capture(std::uint64_t(f), poses.w_T_c, scene));
  }
  return run;
}

Tracker tracker_for(const gpu::Context& context, const CapturedRun& run, const TrackerOptions& options) {
  Tracker tracker = Tracker::create(context, run.calibration.depth, options);
  for (const sensor::ScenarioModel& m : run.scenario.models) {
    if (!m.ground_truth) continue;
    const ObjectId id = tracker.add_object(tracked_mesh(m.original, run.calibration.depth), m.name);
    for (const sensor::ObjectTruth& truth : run.frames.front().objects) {
      if (truth.name == m.name) tracker.initialize(id, truth.c_T_o);
    }
  }
  return tracker;
}

double rotation_between_rad(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

void expect_same_poses(const gpu::Context& context, const std::string& scenario, int frames) {
  const CapturedRun run = capture(context, scenario, frames);
  Tracker host = tracker_for(context, run, {});
  Tracker gpu_double = tracker_for(context, run, {.submission = FrameSubmission::one});
  Tracker gpu_float = tracker_for(context, run, {.submission = FrameSubmission::one, .gpu_solve_in_float = true});
  ASSERT_GT(host.object_count(), 0u);
  // Per solve: double, float.
  std::array<double, 2> worst_m{}, worst_rad{};
  for (const sensor::SensorFrame& frame : run.frames) {
    const double scale = run.calibration.depth_scale;
    const FrameTimings per_step = host.track(frame.depth.pixels, scale);
    EXPECT_GT(per_step.submissions, 1);
    for (Tracker* t : {&gpu_double, &gpu_float}) EXPECT_EQ(t->track(frame.depth.pixels, scale).submissions, 1);
    for (ObjectId id = 0; id < host.object_count(); ++id) {
      SCOPED_TRACE(scenario + " frame " + std::to_string(frame.index) + " " + host.name(id));
      const ObjectEstimate& expected = host.estimate(id);
      for (std::size_t v = 0; v < 2; ++v) {
        const ObjectEstimate& e = (v == 0 ? gpu_double : gpu_float).estimate(id);
        SCOPED_TRACE(v == 0 ? "double" : "float");
        EXPECT_EQ(e.state, expected.state);
        const double m = (e.c_T_o.translation() - expected.c_T_o.translation()).norm();
        const double rad = rotation_between_rad(e.c_T_o, expected.c_T_o);
        EXPECT_LT(m, 1e-5);
        EXPECT_LT(rad, 1e-5);
        EXPECT_NEAR(e.inlier_ratio, expected.inlier_ratio, 1e-3);
        worst_m[v] = std::max(worst_m[v], m);
        worst_rad[v] = std::max(worst_rad[v], rad);
      }
      EXPECT_EQ(gpu_double.estimate(id).iterations, expected.iterations);
    }
  }
  std::printf("%s, %d frames: worst difference to the host's solve %.3g m, %.3g rad (double), %.3g m, %.3g rad (float)\n",
              scenario.c_str(), frames, worst_m[0], worst_rad[0], worst_m[1], worst_rad[1]);
}

TEST_F(OneSubmission, GivesTheHostSolvesPosesOnTheBobbinAndUnwinderAtInsertion) {
  expect_same_poses(context(), "bobbin-insertion", 6);
}

TEST_F(OneSubmission, GivesTheHostSolvesPosesOnTheBlocksApproached) { expect_same_poses(context(), "blocks-approach", 6); }

TEST_F(OneSubmission, StopsAnObjectWithoutDataAndReportsItLost) {
  const CapturedRun run = capture(context(), "blocks-approach", 1);
  Tracker tracker = tracker_for(context(), run, {.submission = FrameSubmission::one});
  const std::vector<std::uint16_t> empty(run.frames.front().depth.pixels.size(), 0);
  tracker.track(empty, run.calibration.depth_scale);
  EXPECT_EQ(tracker.estimate(0).state, TrackingState::lost);
  // The solve of an empty system fails: the steps after it do nothing.
  EXPECT_EQ(tracker.estimate(0).iterations, 1);
  tracker.track(run.frames.front().depth.pixels, run.calibration.depth_scale);
  EXPECT_EQ(tracker.estimate(0).state, TrackingState::tracking);
}

}  // namespace
}  // namespace vkloco::track
