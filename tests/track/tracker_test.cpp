// The tracker on distorted WFOV renders of the CAD models: accuracy on motion, the lost
// state on a bad start, several objects at once.
#include <gtest/gtest.h>

#include <algorithm>

#include "support/bobbin_pose.hpp"
#include "support/gpu_fixture.hpp"
#include "support/pose_error.hpp"
#include "support/shapes.hpp"
#include "support/track_scenes.hpp"
#include "vkloco/error.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/track/tracker.hpp"

namespace vkloco::track {
namespace {

using TrackerTest = test::GpuTest;

mesh::Mesh load(const char* name) {
  return mesh::merge_meshes(mesh::load_model(std::string(VKLOCO_ASSETS_DIR "/models/") + name));
}

using test::bobbin_in_camera;

std::vector<std::uint16_t> to_millimetres(const std::vector<float>& depth_m) {
  std::vector<std::uint16_t> out(depth_m.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = std::uint16_t(std::lround(depth_m[i] * 1000.0f));
  return out;
}

using test::error_between;
using test::PoseError;

class Scene {
 public:
  explicit Scene(const gpu::Context& context) : scene_(test::TrackScene::create(context)) {}
  const test::TrackScene& scene() const { return scene_; }

  std::vector<std::uint16_t> capture(const std::vector<std::pair<const mesh::Mesh*, Eigen::Isometry3d>>& objects) const {
    // Within the WFOV 2x2 binned mode's range, as the camera would measure.
    render::DepthRenderer renderer = render::DepthRenderer::create(scene_.context, scene_.intrinsics,
                                                                   scene_.cameras.rays(0), {.near_m = 0.25, .far_m = 2.88});
    std::vector<render::MeshInstance> instances;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      renderer.add_mesh(objects[i].first->positions, objects[i].first->indices);
      instances.push_back({.mesh = std::uint32_t(i), .c_T_o = objects[i].second, .object_id = std::uint32_t(i + 1)});
    }
    return to_millimetres(renderer.render(instances).depth_m);
  }

 private:
  test::TrackScene scene_;
};

TEST_F(TrackerTest, FollowsARollingTurningBobbinToAMillimetre) {
  const Scene scene(context());
  const mesh::Mesh bobbin = load("bobbin.glb");
  Tracker tracker = Tracker::create(context(), scene.scene().intrinsics);
  const ObjectId id = tracker.add_object(bobbin, "bobbin");
  tracker.initialize(id, bobbin_in_camera(0.0, 0.15, 1.6, 40, 0));
  for (int frame = 1; frame <= 8; ++frame) {
    // 1.5 cm and 1.5 deg of roll per frame plus a turn of the axle: about 2 cm / 2 deg.
    const Eigen::Isometry3d truth = bobbin_in_camera(0.015 * frame, 0.15, 1.6 - 0.01 * frame, 40 + 0.8 * frame, 1.5 * frame);
    tracker.track(scene.capture({{&bobbin, truth}}), 0.001);
    const ObjectEstimate& e = tracker.estimate(id);
    const PoseError err = error_between(e.c_T_o, truth);
    SCOPED_TRACE(frame);
    EXPECT_EQ(e.state, TrackingState::tracking) << "inlier ratio " << e.inlier_ratio << ", rms " << e.rms_m;
    EXPECT_LT(err.translation_m, 0.002);
    EXPECT_LT(err.rotation_deg, 0.2);
    EXPECT_GT(e.inlier_ratio, 0.8);
  }
}

TEST_F(TrackerTest, AnInitialPoseIsNotTrackingUntilAFrameConfirmsIt) {
  const Scene scene(context());
  const mesh::Mesh bobbin = load("bobbin.glb");
  Tracker tracker = Tracker::create(context(), scene.scene().intrinsics);
  const ObjectId id = tracker.add_object(bobbin, "bobbin");
  EXPECT_EQ(tracker.estimate(id).state, TrackingState::uninitialized);
  const Eigen::Isometry3d truth = bobbin_in_camera(0.0, 0.15, 1.6, 40, 0);
  tracker.initialize(id, truth);
  EXPECT_EQ(tracker.estimate(id).state, TrackingState::initialized);
  tracker.track(scene.capture({{&bobbin, truth}}), 0.001);
  EXPECT_EQ(tracker.estimate(id).state, TrackingState::tracking);
  // A pose that the data contradict is never reported as tracking, not even at the start.
  tracker.initialize(id, bobbin_in_camera(0.0, 0.15, 1.6, 40, 0));
  std::vector<std::uint16_t> empty(std::size_t(scene.scene().intrinsics.width * scene.scene().intrinsics.height), 0);
  tracker.track(empty, 0.001);
  EXPECT_EQ(tracker.estimate(id).state, TrackingState::lost);
}

TEST_F(TrackerTest, PredictsASteadyMotionForHundredsOfFramesWithoutDrift) {
  // The predicted pose feeds the next prediction: any rounding that grows from frame to
  // frame (a rotation drifting off orthonormal doubled every frame and broke the pose
  // after 35-45 frames) shows long before 120.
  const Scene scene(context());
  const mesh::Mesh bobbin = load("bobbin.glb");
  Tracker tracker = Tracker::create(context(), scene.scene().intrinsics);
  const ObjectId id = tracker.add_object(bobbin, "bobbin");
  const auto truth_at = [](int frame) {
    return bobbin_in_camera(-0.3 + 0.005 * frame, 0.15, 1.6, 40, 1.0 * frame);
  };
  tracker.initialize(id, truth_at(0));
  int most_steps = 0;
  for (int frame = 1; frame <= 120; ++frame) {
    tracker.track(scene.capture({{&bobbin, truth_at(frame)}}), 0.001);
    const ObjectEstimate& e = tracker.estimate(id);
    if (frame > 5) most_steps = std::max(most_steps, e.iterations);
    ASSERT_EQ(e.state, TrackingState::tracking) << "frame " << frame;
    ASSERT_LT(error_between(e.c_T_o, truth_at(frame)).translation_m, 0.002) << "frame " << frame;
    const Eigen::Matrix3d R = e.c_T_o.linear();
    ASSERT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-9) << "frame " << frame;
  }
  // A steady motion, once predicted, leaves ICP little to do.
  EXPECT_LE(most_steps, 12);
}

TEST_F(TrackerTest, TracksThroughAPinholeCameraWithTumDepthUnits) {
  // A TUM-like camera: pinhole, 640 x 480, depth in 1/5000 m.
  const camera::Intrinsics pinhole{.model = camera::LensModel::pinhole, .width = 640, .height = 480,
                                   .fx = 525.0, .fy = 525.0, .cx = 319.5, .cy = 239.5};
  const camera::RayTable rays(pinhole);
  render::DepthRenderer renderer = render::DepthRenderer::create(context(), pinhole, rays, {.near_m = 0.25, .far_m = 8.0});
  const mesh::Mesh bobbin = load("bobbin.glb");
  renderer.add_mesh(bobbin.positions, bobbin.indices);
  constexpr double kDepthScale = 1.0 / 5000.0;
  const auto capture = [&](const Eigen::Isometry3d& c_T_o) {
    const std::vector<render::MeshInstance> instances{{.mesh = 0, .c_T_o = c_T_o}};
    const std::vector<float> depth_m = renderer.render(instances).depth_m;
    std::vector<std::uint16_t> units(depth_m.size());
    for (std::size_t i = 0; i < units.size(); ++i) units[i] = std::uint16_t(std::lround(depth_m[i] / kDepthScale));
    return units;
  };
  Tracker tracker = Tracker::create(context(), pinhole, {.sensor_min_m = 0.25, .sensor_max_m = 8.0});
  const ObjectId id = tracker.add_object(bobbin, "bobbin");
  const auto truth_at = [](int frame) { return bobbin_in_camera(-0.1 + 0.01 * frame, 0.1, 2.4, 40, 1.5 * frame); };
  tracker.initialize(id, truth_at(0));
  for (int frame = 1; frame <= 6; ++frame) {
    tracker.track(capture(truth_at(frame)), kDepthScale);
    const ObjectEstimate& e = tracker.estimate(id);
    SCOPED_TRACE(frame);
    EXPECT_EQ(e.state, TrackingState::tracking);
    EXPECT_LT(error_between(e.c_T_o, truth_at(frame)).translation_m, 0.002);
    EXPECT_LT(error_between(e.c_T_o, truth_at(frame)).rotation_deg, 0.2);
  }
}

TEST_F(TrackerTest, ReportsLostWhenStartIs25cmAnd20degOff) {
  const Scene scene(context());
  const mesh::Mesh bobbin = load("bobbin.glb");
  Tracker tracker = Tracker::create(context(), scene.scene().intrinsics);
  const ObjectId id = tracker.add_object(bobbin, "bobbin");
  const Eigen::Isometry3d truth = bobbin_in_camera(0.0, 0.15, 1.6, 40, 0);
  const Eigen::Isometry3d wrong = bobbin_in_camera(0.25, 0.15, 1.6, 60, 0);
  tracker.initialize(id, wrong);
  const std::vector<std::uint16_t> frame = scene.capture({{&bobbin, truth}});
  for (int i = 0; i < 3; ++i) {
    tracker.track(frame, 0.001);
    const ObjectEstimate& e = tracker.estimate(id);
    const PoseError err = error_between(e.c_T_o, truth);
    // Either it is reported lost, or it really found the bobbin: never confident and wrong.
    if (e.state != TrackingState::lost) {
      EXPECT_LT(err.translation_m, 0.01) << "confident wrong pose, state " << to_string(e.state);
    }
    EXPECT_EQ(e.state, TrackingState::lost) << "inlier ratio " << e.inlier_ratio;
  }
  tracker.initialize(id, truth);
  tracker.track(frame, 0.001);
  EXPECT_EQ(tracker.estimate(id).state, TrackingState::tracking) << "re-initialized from an external pose";
}

TEST_F(TrackerTest, TracksTheBobbinAndTheUnwinderTogether) {
  const Scene scene(context());
  const mesh::Mesh bobbin = load("bobbin.glb");
  const mesh::Mesh unwinder = load("unwinder.glb");
  Tracker tracker = Tracker::create(context(), scene.scene().intrinsics);
  const ObjectId b = tracker.add_object(bobbin, "bobbin");
  const ObjectId u = tracker.add_object(unwinder, "unwinder");
  // The unwinder 2 m ahead on the floor, its slot facing the camera; the bobbin nearer.
  Eigen::Isometry3d unwinder_truth = Eigen::Isometry3d::Identity();
  unwinder_truth.linear() << 0, 1, 0, 0, 0, -1, -1, 0, 0;  // x_u towards camera, z_u up
  unwinder_truth.translation() = Eigen::Vector3d(0.2, 0.9, 1.9);
  const Eigen::Isometry3d bobbin_start = bobbin_in_camera(-0.5, 0.25, 1.3, 30, 0);
  tracker.initialize(b, bobbin_start);
  Eigen::Isometry3d unwinder_guess = unwinder_truth;
  unwinder_guess.translation() += Eigen::Vector3d(0.015, -0.01, 0.01);
  tracker.initialize(u, unwinder_guess);
  for (int frame = 1; frame <= 4; ++frame) {
    const Eigen::Isometry3d bobbin_truth = bobbin_in_camera(-0.5 + 0.015 * frame, 0.25, 1.3, 30, 1.5 * frame);
    tracker.track(scene.capture({{&bobbin, bobbin_truth}, {&unwinder, unwinder_truth}}), 0.001);
    SCOPED_TRACE(frame);
    EXPECT_LT(error_between(tracker.estimate(b).c_T_o, bobbin_truth).translation_m, 0.002);
    EXPECT_LT(error_between(tracker.estimate(u).c_T_o, unwinder_truth).translation_m, 0.003);
    EXPECT_NE(tracker.estimate(b).state, TrackingState::lost);
    EXPECT_NE(tracker.estimate(u).state, TrackingState::lost);
  }
}

TEST_F(TrackerTest, AnObjectHiddenBehindAnotherIsMatchedWithItsVisiblePixelsOnly) {
  // A box 4 cm in front of a larger one hides part of it: within the association gate, so
  // the hidden part, matched, would pull the far box onto the near one. Both are pitched
  // by 20 deg so that their top faces show: seen square-on, nothing pins a box's height
  // (only the outline's depth jump did, through normals taken across it).
  const Scene scene(context());
  const test::Shape near_box = test::make_box({0.2f, 0.2f, 0.1f}, 10), far_box = test::make_box({0.5f, 0.4f, 0.3f}, 16);
  mesh::Mesh near_mesh, far_mesh;
  near_mesh.positions = near_box.positions, near_mesh.indices = near_box.indices;
  far_mesh.positions = far_box.positions, far_mesh.indices = far_box.indices;
  const Eigen::Isometry3d far_truth = test::pose(0.05, 0.0, 1.2, -20, 15, 0);
  const Eigen::Isometry3d near_truth = far_truth * test::pose(-0.1, 0.05, -0.15 - 0.05 - 0.04, 0, 0, 0);
  Tracker tracker = Tracker::create(context(), scene.scene().intrinsics);
  const ObjectId far_id = tracker.add_object(far_mesh, "far");
  const ObjectId near_id = tracker.add_object(near_mesh, "near");
  tracker.initialize(far_id, far_truth);
  tracker.initialize(near_id, near_truth);
  tracker.track(scene.capture({{&far_mesh, far_truth}, {&near_mesh, near_truth}}), 0.001);
  // What the far box shows: its render together with the near one, against its own.
  render::DepthRenderer renderer = render::DepthRenderer::create(context(), scene.scene().intrinsics,
                                                                 scene.scene().cameras.rays(0), {.near_m = 0.25, .far_m = 2.88});
  renderer.add_mesh(far_mesh.positions, far_mesh.indices);
  renderer.add_mesh(near_mesh.positions, near_mesh.indices);
  const std::vector<render::MeshInstance> both{{.mesh = 0, .c_T_o = far_truth, .object_id = 1},
                                               {.mesh = 1, .c_T_o = near_truth, .object_id = 2}};
  const std::vector<render::MeshInstance> alone{{.mesh = 0, .c_T_o = far_truth, .object_id = 1}};
  const auto pixels_of_far = [&](std::span<const render::MeshInstance> instances) {
    const std::vector<std::uint32_t> ids = renderer.render(instances).object_id;
    return double(std::count(ids.begin(), ids.end(), 1u));
  };
  const double visible = pixels_of_far(both), silhouette = pixels_of_far(alone);
  ASSERT_LT(visible, 0.9 * silhouette) << "the near box must hide a good part of the far one";
  const ObjectEstimate& far = tracker.estimate(far_id);
  // Pixels with a normal: a few fewer than those shown, along the outlines (93 %).
  EXPECT_LE(far.model_pixels, visible);
  EXPECT_GT(far.model_pixels, 0.9 * visible);
  EXPECT_LT(error_between(far.c_T_o, far_truth).translation_m, 0.5e-3);
  EXPECT_LT(error_between(tracker.estimate(near_id).c_T_o, near_truth).translation_m, 0.5e-3);
}

TEST_F(TrackerTest, KeepsTheBobbinsAxleHorizontalGivenGravity) {
  const Scene scene(context());
  const mesh::Mesh bobbin = load("bobbin.glb");
  Tracker tracker = Tracker::create(context(), scene.scene().intrinsics);
  const ObjectId id = tracker.add_object(bobbin, "bobbin", {.rolling_axis_o = Eigen::Vector3d::UnitY()});
  const Eigen::Vector3d gravity_c(0.0, 1.0, 0.0);  // image down: the bobbin stands upright in view
  tracker.set_gravity(gravity_c);
  tracker.initialize(id, bobbin_in_camera(0.0, 0.15, 1.6, 40, 0));
  for (int frame = 1; frame <= 4; ++frame) {
    const Eigen::Isometry3d truth = bobbin_in_camera(0.015 * frame, 0.15, 1.6, 40 + 0.8 * frame, 1.5 * frame);
    tracker.track(scene.capture({{&bobbin, truth}}), 0.001);
    const ObjectEstimate& e = tracker.estimate(id);
    EXPECT_NEAR((e.c_T_o.linear() * Eigen::Vector3d::UnitY()).dot(gravity_c), 0.0, 1e-12);
    EXPECT_LT(error_between(e.c_T_o, truth).translation_m, 0.002);
    EXPECT_LT(error_between(e.c_T_o, truth).rotation_deg, 0.2);
  }
}

TEST(HorizontalAxis, IsTheSmallestRotationThatLevelsTheAxis) {
  const Eigen::Isometry3d level = bobbin_in_camera(0.1, 0.2, 1.5, 30, 10);
  Eigen::Isometry3d tilted = level;
  // Tilt the axle by 3 deg about the horizontal line across it: undone exactly.
  const Eigen::Vector3d across = (level.linear() * Eigen::Vector3d::UnitY()).cross(Eigen::Vector3d(0, 1, 0)).normalized();
  tilted.linear() = Eigen::AngleAxisd(3.0 * M_PI / 180.0, across).toRotationMatrix() * level.linear();
  const Eigen::Isometry3d fixed = with_horizontal_axis(tilted, Eigen::Vector3d::UnitY(), {0, 1, 0});
  EXPECT_NEAR(error_between(fixed, level).rotation_deg, 0.0, 1e-9);
  EXPECT_NEAR((fixed.translation() - level.translation()).norm(), 0.0, 1e-12);
}

TEST_F(TrackerTest, ReportsEachObjectsGpuStageTimesOnlyWhenAsked) {
  const Scene scene(context());
  const mesh::Mesh bobbin = load("bobbin.glb");
  const mesh::Mesh unwinder = load("unwinder.glb");
  const Eigen::Isometry3d bobbin_pose = bobbin_in_camera(-0.4, 0.2, 1.4, 30, 0);
  Eigen::Isometry3d unwinder_pose = Eigen::Isometry3d::Identity();
  unwinder_pose.linear() << 0, 1, 0, 0, 0, -1, -1, 0, 0;
  unwinder_pose.translation() = Eigen::Vector3d(0.5, 0.9, 2.4);
  const std::vector<std::uint16_t> depth = scene.capture({{&bobbin, bobbin_pose}, {&unwinder, unwinder_pose}});
  for (const bool stage_times : {false, true}) {
    SCOPED_TRACE(stage_times);
    Tracker tracker = Tracker::create(context(), scene.scene().intrinsics, {.gpu_stage_times = stage_times});
    const ObjectId b = tracker.add_object(bobbin, "bobbin");
    const ObjectId u = tracker.add_object(unwinder, "unwinder");
    tracker.initialize(b, bobbin_pose);
    tracker.initialize(u, unwinder_pose);
    const FrameTimings& timings = tracker.track(depth, 0.001);
    for (const ObjectId id : {b, u}) {
      const ObjectEstimate::GpuTimes& t = tracker.estimate(id).gpu_times;
      if (stage_times) {
        EXPECT_GT(t.model_pyramid_ms, 0.0);
        EXPECT_GT(t.icp_ms, 0.0);
      } else {
        EXPECT_EQ(t.model_pyramid_ms + t.icp_ms, 0.0);
      }
    }
    std::vector<std::string> names;
    for (const auto& [name, ms] : timings.gpu_regions_ms) names.push_back(name);
    const std::vector<std::string> expected{"upload", "captured pyramid", "render", "model pyramid bobbin",
                                            "model pyramid unwinder"};
    EXPECT_EQ(names, stage_times ? expected : std::vector<std::string>{});
  }
}

TEST_F(TrackerTest, GivesItsRenderOfTheFrameAtTheRenderedPosesAndNothingOfOlderFrames) {
  const Scene scene(context());
  const mesh::Mesh bobbin = load("bobbin.glb");
  Tracker tracker = Tracker::create(context(), scene.scene().intrinsics);
  const ObjectId id = tracker.add_object(bobbin, "bobbin");
  const ObjectId idle = tracker.add_object(bobbin, "never initialized");
  EXPECT_FALSE(tracker.rendered_pose(id));
  const std::vector<std::uint32_t> none = tracker.rendered_ids();
  ASSERT_EQ(none.size(), std::size_t(scene.scene().intrinsics.width * scene.scene().intrinsics.height));
  EXPECT_TRUE(std::all_of(none.begin(), none.end(), [](std::uint32_t i) { return i == 0; }));
  render::DepthRenderer renderer = render::DepthRenderer::create(context(), scene.scene().intrinsics,
                                                                 scene.scene().cameras.rays(0), {.near_m = 0.25, .far_m = 2.88});
  renderer.add_mesh(bobbin.positions, bobbin.indices);
  // Two frames far apart in the image: the second frame's render does not reach the
  // first one's pixels, which the renderer's image still holds.
  const Eigen::Isometry3d left = bobbin_in_camera(-0.9, 0.0, 2.0, 60, 0), right = bobbin_in_camera(0.9, 0.0, 2.0, 60, 0);
  for (const Eigen::Isometry3d& c_T_o : {left, right}) {
    tracker.initialize(id, c_T_o);
    tracker.track(scene.capture({{&bobbin, c_T_o}}), 0.001);
    ASSERT_TRUE(tracker.rendered_pose(id));
    EXPECT_TRUE(tracker.rendered_pose(id)->isApprox(c_T_o));
    EXPECT_FALSE(tracker.rendered_pose(idle));
    // Drawn with id ObjectId + 1, bit for bit as a render of the object alone.
    const std::vector<render::MeshInstance> instances{{.mesh = 0, .c_T_o = c_T_o, .object_id = id + 1}};
    EXPECT_EQ(tracker.rendered_ids(), renderer.render(instances).object_id);
  }
}

TEST_F(TrackerTest, BadInputIsAnError) {
  const Scene scene(context());
  Tracker tracker = Tracker::create(context(), scene.scene().intrinsics);
  EXPECT_THROW(tracker.track(std::vector<std::uint16_t>(100), 0.001), Error);
  EXPECT_THROW(tracker.track(std::vector<std::uint16_t>(512 * 512), 0.0), Error);
  EXPECT_THROW(tracker.add_object(mesh::Mesh{}, "empty"), Error);
  EXPECT_THROW(tracker.initialize(7, Eigen::Isometry3d::Identity()), Error);
  EXPECT_THROW(tracker.set_gravity(Eigen::Vector3d::Zero()), Error);
  EXPECT_THROW(tracker.add_object(load("bobbin.glb"), "bobbin", {.rolling_axis_o = Eigen::Vector3d::Zero()}), Error);
  EXPECT_THROW(Tracker::create(context(), scene.scene().intrinsics, {.iterations_coarse_to_fine = {}}), Error);
}

}  // namespace
}  // namespace vkloco::track
