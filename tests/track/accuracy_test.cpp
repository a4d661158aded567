// The tracker on the synthetic Azure Kinect's noisy WFOV frames of the scripted scenarios
// (depth noise growing with distance, dropouts, mixed pixels at edges, hands or robot arms
// over the bobbin's rims): short runs here; `tools/bench/track_accuracy.sh` runs 300 frames.
#include <gtest/gtest.h>

#include "support/gpu_fixture.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/mesh/mesh.hpp"
#include "vkloco/sensor/scenario.hpp"
#include "vkloco/sensor/synthetic_kinect.hpp"
#include "vkloco/track/tracker.hpp"

namespace vkloco::track {
namespace {

using TrackerAccuracy = test::GpuTest;

struct RunResult {
  double rmse_t_m = 0.0;
  double rmse_r_deg = 0.0;
  double max_t_m = 0.0;
  int lost = 0;
  int frames = 0;
};

// Tracks the scenario's ground-truth object(s) from their first true pose for `frames`.
RunResult track_scenario(const gpu::Context& context, const std::string& name, int frames) {
  const camera::Calibration calibration =
      camera::read_calibration(VKLOCO_ASSETS_DIR "/calibrations/azure_kinect_wfov_2x2binned.json");
  const sensor::Scenario scenario = sensor::make_scenario(name, VKLOCO_ASSETS_DIR "/models");
  sensor::SyntheticKinect kinect = sensor::SyntheticKinect::create(context, calibration, {.seed = 3, .color = false});
  Tracker tracker = Tracker::create(context, calibration.depth);
  std::vector<std::uint32_t> handles;
  std::vector<std::pair<std::string, ObjectId>> tracked;
  for (const sensor::ScenarioModel& m : scenario.models) {
    handles.push_back(kinect.add_model(m.model));
    if (m.ground_truth) tracked.emplace_back(m.name, tracker.add_object(mesh::merge_meshes(m.model), m.name));
  }
  RunResult result;
  double sum_t2 = 0.0, sum_r2 = 0.0;
  int samples = 0;
  for (int f = 0; f < frames; ++f) {
    const sensor::ScenarioPoses poses = scenario.poses_at(f / 30.0);
    std::vector<sensor::Placement> scene;
    for (std::size_t i = 0; i < scenario.models.size(); ++i) {
      scene.push_back({.model = handles[i], .w_T_o = poses.w_T_o[i],
                       .name = scenario.models[i].ground_truth ? scenario.models[i].name : ""});
    }
    const sensor::SensorFrame frame = kinect.capture(std::uint64_t(f), poses.w_T_c, scene);
    if (f == 0) {
      for (const auto& [object_name, id] : tracked) {
        for (const sensor::ObjectTruth& truth : frame.objects) {
          if (truth.name == object_name) tracker.initialize(id, truth.c_T_o);
        }
      }
    }
    tracker.track(frame.depth.pixels, calibration.depth_scale);
    for (const auto& [object_name, id] : tracked) {
      const ObjectEstimate& e = tracker.estimate(id);
      result.lost += e.state == TrackingState::lost ? 1 : 0;
      for (const sensor::ObjectTruth& truth : frame.objects) {
        if (truth.name != object_name) continue;
        const Eigen::Isometry3d d = truth.c_T_o.inverse() * e.c_T_o;
        const double t = d.translation().norm(), r = Eigen::AngleAxisd(d.linear()).angle() * 180.0 / M_PI;
        sum_t2 += t * t, sum_r2 += r * r, ++samples;
        result.max_t_m = std::max(result.max_t_m, t);
      }
    }
  }
  result.frames = frames;
  result.rmse_t_m = std::sqrt(sum_t2 / std::max(samples, 1));
  result.rmse_r_deg = std::sqrt(sum_r2 / std::max(samples, 1));
  return result;
}

void expect_within_targets(const RunResult& r) {
  // The targets: RMSE <= 3 mm and <= 0.3 deg, no lost frame.
  EXPECT_EQ(r.lost, 0);
  EXPECT_LE(r.rmse_t_m, 0.003);
  EXPECT_LE(r.rmse_r_deg, 0.3);
}

TEST_F(TrackerAccuracy, BobbinRolledByHandWithHandsOverTheRims) {
  expect_within_targets(track_scenario(context(), "bobbin-handheld", 30));
}

TEST_F(TrackerAccuracy, BobbinPushedByARobotWithASwayingHead) {
  expect_within_targets(track_scenario(context(), "bobbin-robot", 30));
}

TEST_F(TrackerAccuracy, StaticUnwinderWithAMovingCamera) {
  expect_within_targets(track_scenario(context(), "unwinder-orbit", 30));
}

TEST_F(TrackerAccuracy, FuselageSeenFromInsideLocalizesTheCamera) {
  expect_within_targets(track_scenario(context(), "fuselage-walkin", 30));
}

}  // namespace
}  // namespace vkloco::track
