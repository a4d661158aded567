// Degenerate scenes (issue 12, item 7): data that cannot support a pose must give a clear
// state (lost or degraded), never a pose reported as tracking that is wrong, and tracking
// must come back when the data do. Frames are distorted WFOV renders of the bobbin, with
// the damage done to the depth image itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "support/bobbin_pose.hpp"
#include "support/gpu_fixture.hpp"
#include "support/pose_error.hpp"
#include "support/track_scenes.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/track/tracker.hpp"

namespace vkloco::track {
namespace {

using test::bobbin_in_camera;
using test::error_between;

using DegenerateScenes = test::GpuTest;

// A pose within this of the truth is not "wrong": what a frame that supports it gives.
constexpr double kRightWithin_m = 0.005;

class BobbinScene {
 public:
  explicit BobbinScene(const gpu::Context& context)
      : scene_(test::TrackScene::create(context)),
        bobbin_(mesh::merge_meshes(mesh::load_model(VKLOCO_ASSETS_DIR "/models/bobbin.glb"))),
        renderer_(render::DepthRenderer::create(context, scene_.intrinsics, scene_.cameras.rays(0),
                                                {.near_m = 0.25, .far_m = 2.88})) {
    renderer_.add_mesh(bobbin_.positions, bobbin_.indices);
  }

  const camera::Intrinsics& intrinsics() const { return scene_.intrinsics; }
  const mesh::Mesh& bobbin() const { return bobbin_; }

  // The depth image (millimetres) of the bobbin at `c_T_o`, as the camera would measure it.
  std::vector<std::uint16_t> capture(const Eigen::Isometry3d& c_T_o) {
    const std::vector<render::MeshInstance> instances{{.mesh = 0, .c_T_o = c_T_o, .object_id = 1}};
    const std::vector<float> depth_m = renderer_.render(instances).depth_m;
    std::vector<std::uint16_t> depth_mm(depth_m.size());
    for (std::size_t i = 0; i < depth_m.size(); ++i) depth_mm[i] = std::uint16_t(std::lround(depth_m[i] * 1000.0f));
    return depth_mm;
  }

 private:
  test::TrackScene scene_;
  mesh::Mesh bobbin_;
  render::DepthRenderer renderer_;
};

// Fails when the estimate is reported as tracking but is wrong.
void expect_not_confidently_wrong(const ObjectEstimate& e, const Eigen::Isometry3d& truth) {
  if (e.state != TrackingState::tracking) return;
  const test::PoseError error = error_between(e.c_T_o, truth);
  EXPECT_LT(error.translation_m, kRightWithin_m) << "a wrong pose reported as tracking, " << error.rotation_deg << " deg";
}

// Tracks `frames` good frames of the bobbin at `truth`: it must be tracking at the end.
void expect_tracking_on_good_frames(Tracker& tracker, ObjectId id, BobbinScene& scene, const Eigen::Isometry3d& truth,
                                    int frames) {
  for (int f = 0; f < frames; ++f) tracker.track(scene.capture(truth), 0.001);
  const ObjectEstimate& e = tracker.estimate(id);
  EXPECT_EQ(e.state, TrackingState::tracking) << "inlier ratio " << e.inlier_ratio;
  EXPECT_LT(error_between(e.c_T_o, truth).translation_m, 0.002);
}

TEST_F(DegenerateScenes, NinetyPercentDepthDropoutsAreNotTrackingAndTrackingComesBack) {
  BobbinScene scene(context());
  Tracker tracker = Tracker::create(context(), scene.intrinsics());
  const ObjectId id = tracker.add_object(scene.bobbin(), "bobbin");
  const Eigen::Isometry3d truth = bobbin_in_camera(0.0, 0.15, 1.6, 40, 0);
  tracker.initialize(id, truth);
  expect_tracking_on_good_frames(tracker, id, scene, truth, 2);
  std::mt19937 random(12);
  std::bernoulli_distribution dropped(0.9);
  for (int f = 0; f < 3; ++f) {
    std::vector<std::uint16_t> depth = scene.capture(truth);
    for (std::uint16_t& d : depth) d = dropped(random) ? 0 : d;
    tracker.track(depth, 0.001);
    const ObjectEstimate& e = tracker.estimate(id);
    SCOPED_TRACE(f);
    // A tenth of the silhouette's pixels at most can be inliers: below the degraded bound.
    EXPECT_EQ(e.state, TrackingState::lost) << "inlier ratio " << e.inlier_ratio;
    expect_not_confidently_wrong(e, truth);
  }
  expect_tracking_on_good_frames(tracker, id, scene, truth, 2);
}

TEST_F(DegenerateScenes, ABobbinHiddenByAHandIsLostAndFoundAgainWhenTheHandGoes) {
  BobbinScene scene(context());
  Tracker tracker = Tracker::create(context(), scene.intrinsics());
  const ObjectId id = tracker.add_object(scene.bobbin(), "bobbin");
  const Eigen::Isometry3d truth = bobbin_in_camera(0.0, 0.15, 1.6, 40, 0);
  tracker.initialize(id, truth);
  expect_tracking_on_good_frames(tracker, id, scene, truth, 2);
  for (int f = 0; f < 3; ++f) {
    // A hand 40 cm from the camera covers every pixel of the bobbin (and more).
    std::vector<std::uint16_t> depth = scene.capture(truth);
    for (std::uint16_t& d : depth) d = d > 0 ? 400 : 0;
    tracker.track(depth, 0.001);
    const ObjectEstimate& e = tracker.estimate(id);
    SCOPED_TRACE(f);
    EXPECT_EQ(e.state, TrackingState::lost) << "inlier ratio " << e.inlier_ratio;
    // Lost keeps the last good pose, from which the next frames try again.
    EXPECT_LT(error_between(e.c_T_o, truth).translation_m, 0.002);
  }
  expect_tracking_on_good_frames(tracker, id, scene, truth, 2);
}

TEST_F(DegenerateScenes, ABobbinLeavingTheFieldOfViewIsNeverTrackedWrongAndIsFoundWhenItComesBack) {
  BobbinScene scene(context());
  Tracker tracker = Tracker::create(context(), scene.intrinsics());
  const ObjectId id = tracker.add_object(scene.bobbin(), "bobbin");
  // Out along the image's x at 1.2 m, 20 cm a frame, until nothing of it is in view (at
  // 3.8 m: the WFOV lens still sees 23 of its pixels at 3.4 m), then back the same way.
  const auto truth_at = [](int step) { return bobbin_in_camera(1.0 + 0.2 * step, 0.15, 1.2, 40, 0); };
  constexpr int kOut = 14;
  const std::vector<std::uint16_t> out_of_view = scene.capture(truth_at(kOut));
  ASSERT_EQ(std::count(out_of_view.begin(), out_of_view.end(), 0), std::ptrdiff_t(out_of_view.size()));
  tracker.initialize(id, truth_at(0));
  bool lost_out_of_view = false;
  for (int step = 0; step <= 2 * kOut; ++step) {
    const int position = step <= kOut ? step : 2 * kOut - step;
    tracker.track(scene.capture(truth_at(position)), 0.001);
    const ObjectEstimate& e = tracker.estimate(id);
    SCOPED_TRACE(step);
    expect_not_confidently_wrong(e, truth_at(position));
    if (position == kOut) lost_out_of_view = e.state == TrackingState::lost;
  }
  EXPECT_TRUE(lost_out_of_view) << "out of view and not reported lost";
  const ObjectEstimate& back = tracker.estimate(id);
  EXPECT_EQ(back.state, TrackingState::tracking);
  EXPECT_LT(error_between(back.c_T_o, truth_at(0)).translation_m, 0.002);
}

TEST_F(DegenerateScenes, ABobbinBroughtToTheMinimumRangeIsNeverTrackedWrongAndTrackedAgainFartherOut) {
  BobbinScene scene(context());
  Tracker tracker = Tracker::create(context(), scene.intrinsics());
  const ObjectId id = tracker.add_object(scene.bobbin(), "bobbin");
  // From 0.45 m to 0.3 m at 2.5 cm a frame (0.75 m/s at 30 Hz), held there for two
  // frames, and back. The rims (0.665 m radius, the axle 40 deg from the image's x) reach
  // 0.51 m nearer than the centre: part of the bobbin is always inside the sensor's 0.25 m
  // minimum and measures nothing, at 0.3 m most of its near half (the tracker renders
  // 38 600 pixels of it there, 47 700 at 0.425 m).
  std::vector<double> z_m;
  for (int step = 0; step <= 6; ++step) z_m.push_back(0.45 - 0.025 * step);
  z_m.insert(z_m.end(), {0.3, 0.3});
  for (int step = 5; step >= 0; --step) z_m.push_back(0.45 - 0.025 * step);
  const auto truth_at = [](double z) { return bobbin_in_camera(0.0, 0.1, z, 40, 0); };
  tracker.initialize(id, truth_at(z_m.front()));
  for (std::size_t f = 0; f < z_m.size(); ++f) {
    tracker.track(scene.capture(truth_at(z_m[f])), 0.001);
    const ObjectEstimate& e = tracker.estimate(id);
    SCOPED_TRACE(f);
    expect_not_confidently_wrong(e, truth_at(z_m[f]));
  }
  const ObjectEstimate& back = tracker.estimate(id);
  EXPECT_EQ(back.state, TrackingState::tracking);
  EXPECT_LT(error_between(back.c_T_o, truth_at(z_m.back())).translation_m, 0.002);
}

}  // namespace
}  // namespace vkloco::track
