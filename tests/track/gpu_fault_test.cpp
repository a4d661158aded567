// The tracker through GPU faults (gpu::Context::inject_fault): a lost device mid-frame
// leaves every estimate as the last good frame left it; the tracker recreated on a new
// device goes on from there and gives the poses of a run that never failed. A failed
// submission loses one frame, and the next goes on on the same device.
#include <gtest/gtest.h>

#include "support/bobbin_pose.hpp"
#include "support/gpu_fixture.hpp"
#include "support/pose_error.hpp"
#include "support/track_scenes.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/render/depth_renderer.hpp"
#include "vkloco/track/tracker.hpp"

namespace vkloco::track {
namespace {

using TrackerGpuFault = test::GpuTest;
using test::bobbin_in_camera;

struct RollingBobbin {
  mesh::Mesh bobbin;
  camera::Intrinsics intrinsics;
  std::vector<Eigen::Isometry3d> truth;
  std::vector<std::vector<std::uint16_t>> frames;  // millimetres
};

// The bobbin rolling 1.5 cm and 1.5 deg a frame, rendered on the shared device.
RollingBobbin rolling_bobbin(const gpu::Context& context, int frames) {
  const test::TrackScene scene = test::TrackScene::create(context);
  RollingBobbin out{.bobbin = mesh::merge_meshes(mesh::load_model(VKLOCO_ASSETS_DIR "/models/bobbin.glb")),
                    .intrinsics = scene.intrinsics, .truth = {}, .frames = {}};
  render::DepthRenderer renderer =
      render::DepthRenderer::create(context, scene.intrinsics, scene.cameras.rays(0), {.near_m = 0.25, .far_m = 2.88});
  renderer.add_mesh(out.bobbin.positions, out.bobbin.indices);
  for (int f = 0; f <= frames; ++f) {
    out.truth.push_back(bobbin_in_camera(0.015 * f, 0.15, 1.6 - 0.01 * f, 40 + 0.8 * f, 1.5 * f));
    const std::vector<render::MeshInstance> instances{{.mesh = 0, .c_T_o = out.truth.back(), .object_id = 1}};
    const render::DepthFrame frame = renderer.render(instances);
    std::vector<std::uint16_t> mm(frame.depth_m.size());
    for (std::size_t i = 0; i < mm.size(); ++i) mm[i] = std::uint16_t(std::lround(frame.depth_m[i] * 1000.0f));
    out.frames.push_back(std::move(mm));
  }
  return out;
}

Tracker bobbin_tracker(const gpu::Context& context, const RollingBobbin& scene, FrameSubmission submission) {
  Tracker tracker = Tracker::create(context, scene.intrinsics, {.submission = submission});
  tracker.initialize(tracker.add_object(scene.bobbin, "bobbin"), scene.truth.front());
  return tracker;
}

void expect_same_pose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  EXPECT_LT((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), 1e-12);
}

class LostDevice : public TrackerGpuFault, public ::testing::WithParamInterface<FrameSubmission> {};

TEST_P(LostDevice, TheTrackerRecreatedOnANewDeviceGoesOnFromTheLastGoodPoses) {
  const RollingBobbin scene = rolling_bobbin(context(), 5);
  const gpu::Context reference_device = gpu::Context::create({.validation = true});
  Tracker reference = bobbin_tracker(reference_device, scene, GetParam());
  std::vector<Eigen::Isometry3d> expected;
  for (std::size_t f = 1; f < scene.frames.size(); ++f) {
    reference.track(scene.frames[f], 0.001);
    expected.push_back(reference.estimate(0).c_T_o);
  }

  const gpu::Context device = gpu::Context::create({.validation = true});
  Tracker tracker = bobbin_tracker(device, scene, GetParam());
  tracker.track(scene.frames[1], 0.001);
  tracker.track(scene.frames[2], 0.001);
  const ObjectEstimate before = tracker.estimate(0);
  // Lost at the frame's only submission, or after its first: in the middle of the
  // per-step frame's ICP.
  device.inject_fault(gpu::InjectedFault::device_lost, GetParam() == FrameSubmission::one ? 0 : 1);
  EXPECT_THROW(tracker.track(scene.frames[3], 0.001), gpu::DeviceLost);
  expect_same_pose(tracker.estimate(0).c_T_o, before.c_T_o);
  EXPECT_EQ(tracker.estimate(0).state, before.state);
  // Nothing more reaches the lost device, and nothing hangs.
  EXPECT_THROW(tracker.track(scene.frames[3], 0.001), gpu::DeviceLost);

  const gpu::Context fresh = gpu::Context::create({.validation = true});
  tracker.recreate(fresh);
  for (std::size_t f = 3; f < scene.frames.size(); ++f) {
    SCOPED_TRACE(f);
    tracker.track(scene.frames[f], 0.001);
    EXPECT_EQ(tracker.estimate(0).state, TrackingState::tracking);
    expect_same_pose(tracker.estimate(0).c_T_o, expected[f - 1]);
  }
  for (const gpu::Context* c : {&reference_device, &device, &fresh}) {
    for (const gpu::ValidationMessage& m : c->validation_messages()) ADD_FAILURE() << m.text;
  }
}

INSTANTIATE_TEST_SUITE_P(Submissions, LostDevice, ::testing::Values(FrameSubmission::per_step, FrameSubmission::one),
                         [](const ::testing::TestParamInfo<FrameSubmission>& p) {
                           return p.param == FrameSubmission::one ? "One" : "PerStep";
                         });

TEST_F(TrackerGpuFault, AFailedSubmissionLosesOneFrameAndTheNextGoesOn) {
  const RollingBobbin scene = rolling_bobbin(context(), 4);
  const gpu::Context device = gpu::Context::create({.validation = true});
  Tracker tracker = bobbin_tracker(device, scene, FrameSubmission::per_step);
  tracker.track(scene.frames[1], 0.001);
  const Eigen::Isometry3d before = tracker.estimate(0).c_T_o;
  device.inject_fault(gpu::InjectedFault::submission_fails, 2);
  EXPECT_THROW(tracker.track(scene.frames[2], 0.001), gpu::SubmissionFailed);
  expect_same_pose(tracker.estimate(0).c_T_o, before);
  for (std::size_t f = 3; f < scene.frames.size(); ++f) {
    tracker.track(scene.frames[f], 0.001);
    EXPECT_EQ(tracker.estimate(0).state, TrackingState::tracking);
    EXPECT_LT(test::error_between(tracker.estimate(0).c_T_o, scene.truth[f]).translation_m, 0.002);
  }
  EXPECT_FALSE(device.device_lost());
}

}  // namespace
}  // namespace vkloco::track
