// The tracker on frames it did not render itself: depth ray-cast on the CPU
// (render::ray_cast) from the original, unsubdivided surfaces through the exact camera
// model, in scenes where surfaces the model lacks touch it (a floor under it, a wall
// behind it, a box against its side, a hand on the bobbin's rim). Started at the ground
// truth, the converged pose must stay there: a bias of the cost's minimum that the
// tracker's own renders would share, and so hide, shows here.
#include <gtest/gtest.h>

#include <cmath>

#include "support/gpu_fixture.hpp"
#include "support/pose_error.hpp"
#include "support/shapes.hpp"
#include "support/track_scenes.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/camera/ray_table.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/render/ray_caster.hpp"
#include "vkloco/sensor/depth_noise.hpp"
#include "vkloco/track/tracker.hpp"

namespace vkloco::track {
namespace {

using IndependentAccuracy = test::GpuTest;

// Depth units of the noise-free frames: 0.05 mm, so that quantization (+-0.025 mm) stays
// far below the accuracy asked for, up to 3.2 m.
constexpr double kDepthScale = 5e-5;

camera::Intrinsics wfov_camera() {
  return camera::read_calibration(VKLOCO_ASSETS_DIR "/calibrations/azure_kinect_wfov_2x2binned.json").depth;
}

// The external sequence's camera: 640 x 480 pinhole, fx = fy = 700.
camera::Intrinsics pinhole_camera() {
  return {.model = camera::LensModel::pinhole, .width = 640, .height = 480, .fx = 700, .fy = 700, .cx = 319.5,
          .cy = 239.5};
}

mesh::Mesh to_mesh(const test::Shape& shape, const Eigen::Isometry3f& m_T_s = Eigen::Isometry3f::Identity()) {
  mesh::Mesh m;
  for (const Eigen::Vector3f& p : shape.positions) m.positions.push_back(m_T_s * p);
  m.indices = shape.indices;
  mesh::compute_normals(m);
  return m;
}

Eigen::Isometry3f translated(float x, float y, float z) {
  return Eigen::Isometry3f(Eigen::Translation3f(x, y, z));
}

// The piecewise-planar object of the external sequence, about 30 cm: boxes on a base
// plate, each face two triangles (the ray-caster needs no more; the tracker subdivides
// its outlines for the lens). Object frame: z up, origin under the plate's centre.
mesh::Model blocks_model() {
  mesh::Model model;
  model.meshes.push_back(to_mesh(test::make_box({0.30f, 0.20f, 0.02f}, 1), translated(0, 0, 0.01f)));
  model.meshes.push_back(to_mesh(test::make_box({0.10f, 0.08f, 0.12f}, 1), translated(-0.08f, 0.03f, 0.08f)));
  model.meshes.push_back(to_mesh(test::make_box({0.08f, 0.12f, 0.06f}, 1), translated(0.07f, -0.02f, 0.05f)));
  return model;
}

// The camera at `distance_m` from `target_w`, from azimuth and elevation (degrees), x
// right, y down, z towards the target (OpenCV).
Eigen::Isometry3d looking_at(const Eigen::Vector3d& target_w, double distance_m, double azimuth_deg, double elevation_deg) {
  const double a = azimuth_deg * M_PI / 180.0, e = elevation_deg * M_PI / 180.0;
  const Eigen::Vector3d eye = target_w + distance_m * Eigen::Vector3d(std::cos(e) * std::sin(a), -std::cos(e) * std::cos(a), std::sin(e));
  const Eigen::Vector3d z = (target_w - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  Eigen::Isometry3d w_T_c = Eigen::Isometry3d::Identity();
  w_T_c.linear() << x, z.cross(x), z;
  w_T_c.translation() = eye;
  return w_T_c;
}

struct Surface {
  mesh::Mesh mesh;
  Eigen::Isometry3d w_T_o;
};

struct Scene {
  mesh::Model model;            // the tracked object, as given to the tracker
  Eigen::Isometry3d w_T_o;      // where it is
  std::vector<Surface> others;  // what the model lacks
};

Surface fixed_box(const Eigen::Vector3f& size_m, const Eigen::Vector3f& centre_w) {
  return {to_mesh(test::make_box(size_m, 1), translated(centre_w.x(), centre_w.y(), centre_w.z())),
          Eigen::Isometry3d::Identity()};
}

// The blocks on the floor, their back against a wall, unmodelled things touching them: a
// box at their side, one in front of their plate, one standing on it, and two 6 mm boards,
// one lying on the plate and one leaning on the tall block's front, whose surfaces lie
// within the association gates of the model surfaces they hide.
Scene blocks_against_a_wall() {
  Scene s{.model = blocks_model(), .w_T_o = Eigen::Isometry3d::Identity(), .others = {}};
  s.others.push_back(fixed_box({3.0f, 3.0f, 0.02f}, {0, 0, -0.01f}));    // floor
  s.others.push_back(fixed_box({3.0f, 0.02f, 1.0f}, {0, 0.11f, 0.5f}));  // wall
  s.others.push_back(fixed_box({0.10f, 0.14f, 0.09f}, {0.20f, -0.02f, 0.045f}));
  s.others.push_back(fixed_box({0.08f, 0.04f, 0.07f}, {-0.06f, -0.12f, 0.035f}));
  s.others.push_back(fixed_box({0.04f, 0.04f, 0.04f}, {0.0f, 0.06f, 0.04f}));
  s.others.push_back(fixed_box({0.05f, 0.08f, 0.006f}, {0.0f, -0.055f, 0.023f}));
  s.others.push_back(fixed_box({0.08f, 0.006f, 0.08f}, {-0.08f, -0.013f, 0.09f}));
  return s;
}

// The bobbin standing on the floor (its axle horizontal, along x), a hand-sized box on
// its rim.
Scene bobbin_on_the_floor() {
  Scene s{.model = mesh::load_model(VKLOCO_ASSETS_DIR "/models/bobbin.glb"), .w_T_o = Eigen::Isometry3d::Identity(), .others = {}};
  const Eigen::AlignedBox3f box = mesh::bounding_box(s.model);
  // The bobbin's frame (assets/models/README.md): axle along y, so turn it onto x and
  // stand it on its rims.
  s.w_T_o.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const double rim_radius_m = 0.5 * double(box.sizes().x());
  s.w_T_o.translation() = Eigen::Vector3d(0, 0, rim_radius_m);
  s.others.push_back(fixed_box({6.0f, 6.0f, 0.02f}, {0, 0, -0.01f}));  // floor
  // A hand on the front of the near rim, between it and the camera, and one on its top.
  const float rim_r = float(rim_radius_m), rim_x = 0.5f * box.sizes().y() - 0.02f;
  s.others.push_back(fixed_box({0.07f, 0.04f, 0.10f}, {rim_x, -rim_r - 0.02f, rim_r}));
  s.others.push_back(fixed_box({0.08f, 0.10f, 0.03f}, {rim_x, 0, 2 * rim_r + 0.015f}));
  return s;
}

// The frame's depth, ray-cast from the original surfaces, in kDepthScale units.
std::vector<std::uint16_t> ray_cast_frame(const camera::Intrinsics& camera, const Scene& scene,
                                          const Eigen::Isometry3d& w_T_c) {
  std::vector<mesh::Mesh> meshes{mesh::merge_meshes(scene.model)};
  std::vector<Eigen::Isometry3d> w_T_m{scene.w_T_o};
  for (const Surface& other : scene.others) meshes.push_back(other.mesh), w_T_m.push_back(other.w_T_o);
  std::vector<render::TriangleMesh> triangles;
  std::vector<render::MeshInstance> instances;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    triangles.push_back({meshes[i].positions, meshes[i].indices});
    instances.push_back({.mesh = std::uint32_t(i), .c_T_o = w_T_c.inverse() * w_T_m[i], .object_id = std::uint32_t(i + 1)});
  }
  const render::DepthFrame frame = render::ray_cast(camera::RayTable(camera), triangles, instances, {.near_m = 0.25, .far_m = 2.88});
  std::vector<std::uint16_t> depth(frame.depth_m.size());
  for (std::size_t i = 0; i < depth.size(); ++i) depth[i] = std::uint16_t(std::lround(frame.depth_m[i] / kDepthScale));
  return depth;
}

// The unwinder on the floor (assets/models/README.md: z up, origin on the floor).
Scene unwinder_on_the_floor() {
  Scene s{.model = mesh::load_model(VKLOCO_ASSETS_DIR "/models/unwinder.glb"), .w_T_o = Eigen::Isometry3d::Identity(),
          .others = {}};
  s.others.push_back(fixed_box({8.0f, 8.0f, 0.02f}, {0, 0, -0.01f}));
  return s;
}

// The frame's depth as the Azure Kinect measures it (noise, dropouts, mixed pixels; the
// default DepthNoiseOptions) in millimetres, from the same exact ray-cast depth.
std::vector<std::uint16_t> noisy_frame(const camera::Intrinsics& camera, const Scene& scene,
                                       const Eigen::Isometry3d& w_T_c, std::uint64_t frame) {
  const std::vector<std::uint16_t> exact = ray_cast_frame(camera, scene, w_T_c);
  std::vector<float> depth_m(exact.size());
  for (std::size_t i = 0; i < exact.size(); ++i) depth_m[i] = float(double(exact[i]) * kDepthScale);
  return sensor::measure_depth({.exact_depth_m = depth_m, .seed = 7, .frame = frame}, camera::RayTable(camera),
                               sensor::DepthNoiseOptions{}, 0.001);
}

using test::error_between;
using test::PoseError;

// Tracks the frame from the ground truth (twice: a converged pose must stay) and returns
// the error of the result.
PoseError converged_error_from_the_truth(const gpu::Context& context, const camera::Intrinsics& camera,
                                         const Scene& scene, const Eigen::Isometry3d& w_T_c,
                                         const TrackerOptions& options = {}) {
  const std::vector<std::uint16_t> depth = ray_cast_frame(camera, scene, w_T_c);
  Tracker tracker = Tracker::create(context, camera, options);
  const ObjectId id = tracker.add_object(tracked_mesh(scene.model, camera), "object");
  const Eigen::Isometry3d truth = w_T_c.inverse() * scene.w_T_o;
  tracker.initialize(id, truth);
  for (int i = 0; i < 2; ++i) tracker.track(depth, kDepthScale);
  EXPECT_EQ(tracker.estimate(id).state, TrackingState::tracking);
  return error_between(tracker.estimate(id).c_T_o, truth);
}

TEST_F(IndependentAccuracy, BlocksAgainstAWallStayAtTheTruthThroughTheWideAngleLens) {
  const Scene scene = blocks_against_a_wall();
  for (const auto& [distance_m, azimuth_deg] : {std::pair{0.6, 25.0}, std::pair{0.45, -30.0}}) {
    SCOPED_TRACE(distance_m);
    const PoseError e = converged_error_from_the_truth(context(), wfov_camera(), scene,
                                                       looking_at({0, 0, 0.05}, distance_m, azimuth_deg, 40));
    EXPECT_LT(e.translation_m, 0.05e-3);
    EXPECT_LT(e.rotation_deg, 0.01);
  }
}

TEST_F(IndependentAccuracy, BlocksAgainstAWallStayAtTheTruthThroughAPinhole) {
  const Scene scene = blocks_against_a_wall();
  const PoseError e = converged_error_from_the_truth(context(), pinhole_camera(), scene,
                                                     looking_at({0, 0, 0.05}, 0.5, 20, 35));
  EXPECT_LT(e.translation_m, 0.05e-3);
  EXPECT_LT(e.rotation_deg, 0.01);
}

TEST_F(IndependentAccuracy, ABobbinOnTheFloorWithAHandOnItsRimStaysAtTheTruth) {
  const Scene scene = bobbin_on_the_floor();
  const PoseError e = converged_error_from_the_truth(context(), wfov_camera(), scene,
                                                     looking_at({0, 0, 0.5}, 1.6, 30, 25));
  EXPECT_LT(e.translation_m, 0.05e-3);
  EXPECT_LT(e.rotation_deg, 0.01);
}

TEST_F(IndependentAccuracy, TheUnwinderSeenFromAfarComesBackToItsHeightThroughNoise) {
  // From 2.4 m its height is pinned only by the top rails' and plates' thin, grazing
  // faces, where the noise (9 mm here) is as large as the spacing of the pixels. Measured
  // along those pixels' captured normals, computed from the same noise, the residuals
  // brought a pose started 15 mm high down to 12.7 mm in one frame; along the model's
  // normals it comes back to 0.6 mm.
  const Scene scene = unwinder_on_the_floor();
  const camera::Intrinsics camera = wfov_camera();
  const Eigen::Isometry3d w_T_c = looking_at({0.2, 0, 0.5}, 2.4, 80, 22);
  Tracker tracker = Tracker::create(context(), camera);
  const ObjectId id = tracker.add_object(tracked_mesh(scene.model, camera), "unwinder");
  const Eigen::Isometry3d truth = w_T_c.inverse() * scene.w_T_o;
  tracker.initialize(id, truth * Eigen::Translation3d(0, 0, 0.015));
  tracker.track(noisy_frame(camera, scene, w_T_c, 0), 0.001);
  EXPECT_EQ(tracker.estimate(id).state, TrackingState::tracking);
  const PoseError e = error_between(tracker.estimate(id).c_T_o, truth);
  EXPECT_LT(e.translation_m, 2e-3);
  EXPECT_LT(e.rotation_deg, 0.1);
}

TEST_F(IndependentAccuracy, ThroughAFinePinholeTheNormalGateAllowsForTheCapturedNormalsNoise) {
  // 640x480 at f = 700 puts the pixels 3.7 mm apart at 2.6 m, where the noise is 10 mm:
  // the captured normals tilt by about 60 deg, and a fixed 45 deg gate matched 39 % of
  // the unwinder's pixels (degraded; lost in bobbin-insertion, where the bobbin hides
  // more of it). Widened to 3x that noise, the gate matches 77 %.
  const Scene scene = unwinder_on_the_floor();
  const camera::Intrinsics camera = pinhole_camera();
  const Eigen::Isometry3d w_T_c = looking_at({-0.3, 0.3, 0.6}, 2.6, 80, 18);
  Tracker tracker = Tracker::create(context(), camera);
  const ObjectId id = tracker.add_object(tracked_mesh(scene.model, camera), "unwinder");
  const Eigen::Isometry3d truth = w_T_c.inverse() * scene.w_T_o;
  tracker.initialize(id, truth);
  tracker.track(noisy_frame(camera, scene, w_T_c, 0), 0.001);
  const ObjectEstimate& e = tracker.estimate(id);
  EXPECT_EQ(e.state, TrackingState::tracking) << "inlier ratio " << e.inlier_ratio;
  EXPECT_LT(error_between(e.c_T_o, truth).translation_m, 1e-3);
  EXPECT_LT(error_between(e.c_T_o, truth).rotation_deg, 0.05);
}

TEST_F(IndependentAccuracy, OnNoiseFreeFramesTheSensorsNoiseKeepsTheFacesThatPinTheUnwindersHeight) {
  // Noise-free, the residuals of the faces that fit tend to zero and so does the
  // data-driven scale: the few thin faces that pin the height of a pose started 15 mm
  // high lie beyond it and drop out. The sensor's noise at their depth is the floor that
  // keeps them; without it (depth_sigma_at_1m_m = 0) the pose stays high. If the second
  // half fails, the scene no longer tests the floor.
  const Scene scene = unwinder_on_the_floor();
  const camera::Intrinsics camera = wfov_camera();
  const Eigen::Isometry3d w_T_c = looking_at({0.2, 0, 0.5}, 2.4, 80, 22);
  const std::vector<std::uint16_t> depth = ray_cast_frame(camera, scene, w_T_c);
  const Eigen::Isometry3d truth = w_T_c.inverse() * scene.w_T_o;
  const auto error_after_one_frame = [&](double sigma_at_1m_m) {
    TrackerOptions options;
    options.icp.depth_sigma_at_1m_m = sigma_at_1m_m;
    Tracker tracker = Tracker::create(context(), camera, options);
    const ObjectId id = tracker.add_object(tracked_mesh(scene.model, camera), "unwinder");
    tracker.initialize(id, truth * Eigen::Translation3d(0, 0, 0.015));
    tracker.track(depth, kDepthScale);
    return error_between(tracker.estimate(id).c_T_o, truth).translation_m;
  };
  EXPECT_LT(error_after_one_frame(IcpOptions{}.depth_sigma_at_1m_m), 0.5e-3);
  EXPECT_GT(error_after_one_frame(0.0), 5e-3);
}

TEST_F(IndependentAccuracy, UnweightedLeastSquaresIsBiasedByTheSurfacesTheModelLacks) {
  // What the robust default removes: the same frame without weights converges away from
  // the truth (measured: 2.1 mm, 1.3 deg; the default: under 0.001 mm). If this fails,
  // the scenes no longer test the bias.
  const Scene scene = blocks_against_a_wall();
  TrackerOptions unweighted;
  unweighted.icp.robust = RobustKernel::none;
  const PoseError e = converged_error_from_the_truth(context(), wfov_camera(), scene,
                                                     looking_at({0, 0, 0.05}, 0.6, 25, 40), unweighted);
  EXPECT_GT(e.translation_m, 0.2e-3);
}

}  // namespace
}  // namespace vkloco::track
