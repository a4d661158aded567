// The mask S at the objects' final poses from the tracker's own id render (Tracker::
// rendered_ids, mask::RenderReuse) instead of a second render: the reused mask covers,
// with the full margin, the silhouette that an independent CPU ray cast of the model as
// in its file gives at the final pose; the bound is as small as pixel centres allow; and
// a pose that moved more than the dilation allows asks for a second render.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "support/bobbin_pose.hpp"
#include "support/gpu_fixture.hpp"
#include "support/shapes.hpp"
#include "support/track_scenes.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/camera/ray_table.hpp"
#include "vkloco/mask/object_mask.hpp"
#include "vkloco/mask/render_reuse.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/render/depth_renderer.hpp"
#include "vkloco/render/ray_caster.hpp"
#include "vkloco/track/tracker.hpp"

namespace vkloco::track {
namespace {

using MaskReuse = test::GpuTest;

constexpr int kMarginPx = 8;  // ObjectMaskerOptions::margin_px
// The tracker's default range (TrackerOptions::sensor_min_m, sensor_max_m), which its
// render, the second render and the ray cast all draw in.
const render::DepthRenderOptions kRange{.near_m = 0.25, .far_m = 2.88};

camera::Intrinsics wfov_camera() {
  return camera::read_calibration(VKLOCO_ASSETS_DIR "/calibrations/azure_kinect_wfov_2x2binned.json").depth;
}

using test::bobbin_in_camera;

Eigen::Isometry3d moved(const Eigen::Isometry3d& c_T_o, const Eigen::Vector3d& t_m, const Eigen::Vector3d& axis,
                        double angle_deg) {
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  delta.translation() = t_m;
  // About the object's centre, as ICP's corrections are.
  const Eigen::Vector3d centre = c_T_o.translation();
  delta.linear() = Eigen::AngleAxisd(angle_deg * M_PI / 180.0, axis.normalized()).toRotationMatrix();
  delta.translation() += centre - delta.linear() * centre;
  return delta * c_T_o;
}

// Pixels of `wanted` (1) that `mask` leaves out.
int uncovered(const mask::Mask& wanted, const mask::Mask& mask) {
  int n = 0;
  for (std::size_t i = 0; i < wanted.pixels.size(); ++i) n += (wanted.pixels[i] != 0 && mask.pixels[i] == 0) ? 1 : 0;
  return n;
}

int count(const mask::Mask& mask) { return int(std::count(mask.pixels.begin(), mask.pixels.end(), std::uint8_t(1))); }

// The bobbin as its file gives it (what the ray cast hits) and as the tracker draws it.
struct Bobbin {
  mesh::Model original = mesh::load_model(VKLOCO_ASSETS_DIR "/models/bobbin.glb");
  mesh::Mesh exact = mesh::merge_meshes(original);
  mesh::Mesh tracked = tracked_mesh(original, wfov_camera());
};

class Scene {
 public:
  explicit Scene(const gpu::Context& context)
      : camera_(wfov_camera()),
        rays_(camera_),
        renderer_(render::DepthRenderer::create(context, camera_, rays_, kRange)),
        reuse_(mask::RenderReuse::create(camera_, {.margin_px = kMarginPx})) {
    renderer_.add_mesh(bobbin_.tracked.positions, bobbin_.tracked.indices);
    model_ = reuse_.add_model(bobbin_.tracked.positions, bobbin_.tracked.indices);
  }

  const camera::Intrinsics& camera() const { return camera_; }
  const Bobbin& bobbin() const { return bobbin_; }
  const mask::RenderReuse& reuse() const { return reuse_; }
  std::uint32_t model() const { return model_; }

  // The GPU render of the tracked mesh (what the tracker and a second render draw).
  std::vector<std::uint32_t> render_ids(const Eigen::Isometry3d& c_T_o) const {
    const std::vector<render::MeshInstance> instances{{.mesh = 0, .c_T_o = c_T_o, .object_id = 1}};
    return renderer_.render(instances).object_id;
  }
  // The CPU ray cast of the bobbin as in its file, unsubdivided: the true silhouette.
  std::vector<std::uint32_t> ray_cast_ids(const Eigen::Isometry3d& c_T_o) const {
    const std::vector<render::TriangleMesh> meshes{{bobbin_.exact.positions, bobbin_.exact.indices}};
    const std::vector<render::MeshInstance> instances{{.mesh = 0, .c_T_o = c_T_o, .object_id = 1}};
    return render::ray_cast(rays_, meshes, instances, kRange, 2).object_id;
  }
  mask::Mask dilated(const std::vector<std::uint32_t>& ids, int margin_px) const {
    return mask::object_mask(ids, camera_.width, camera_.height, margin_px);
  }

 private:
  camera::Intrinsics camera_;
  camera::RayTable rays_;
  Bobbin bobbin_;
  render::DepthRenderer renderer_;
  mask::RenderReuse reuse_;
  std::uint32_t model_ = 0;
};

TEST_F(MaskReuse, ReusedIdsCoverTheRayCastSilhouetteAtTheFinalPoseWithTheFullMargin) {
  const Scene scene(context());
  const Eigen::Isometry3d rendered = bobbin_in_camera(0.1, 0.1, 1.2, 50, 10);
  const std::vector<std::uint32_t> ids = scene.render_ids(rendered);
  struct Motion {
    Eigen::Vector3d t_m;
    Eigen::Vector3d axis;
    double angle_deg;
  };
  // ICP's corrections: from a fraction of a pixel to about the margin, along and across
  // the line of sight, turning about and across it (the rim at 0.66 m moves 1 px per
  // 0.4 deg, about 4 mm, across the line of sight).
  const std::vector<Motion> motions{
      {{0.0005, 0.0, 0.0}, {0, 0, 1}, 0.0},      {{0.0, 0.0, 0.0}, {0, 0, 1}, 0.3},
      {{0.004, -0.003, 0.0}, {0, 1, 0}, 0.5},    {{0.0, 0.0, -0.05}, {0, 0, 1}, 0.0},
      {{0.01, 0.005, 0.0}, {1, 0, 0}, 0.0},      {{0.0, 0.0, 0.0}, {1, 1, 0}, 1.5},
      {{-0.012, 0.0, 0.01}, {0.2, 1, 0.3}, 0.8}, {{0.0, 0.018, 0.0}, {0, 0, 1}, 0.0},
  };
  int reused = 0;
  for (const Motion& m : motions) {
    const Eigen::Isometry3d final_c_T_o = moved(rendered, m.t_m, m.axis, m.angle_deg);
    const std::vector<mask::ObjectMotion> objects{{.model = scene.model(), .rendered_c_T_o = rendered, .final_c_T_o = final_c_T_o}};
    const mask::ReuseDecision decision = scene.reuse().decide(objects);
    SCOPED_TRACE(testing::Message() << "motion " << m.t_m.transpose() << " m, " << m.angle_deg << " deg: corners "
                                    << decision.objects[0].max_corner_px << " px, extra " << decision.extra_px);
    ASSERT_TRUE(decision.objects[0].drawn);
    if (!decision.reuse) continue;
    ++reused;
    EXPECT_EQ(decision.dilation_px, kMarginPx + decision.extra_px);
    const mask::Mask reused_mask = scene.dilated(ids, decision.dilation_px);
    // The true silhouette at the final pose, and that silhouette with the full margin
    // (the mask a second render would give, but drawn independently of the renderer).
    const std::vector<std::uint32_t> truth = scene.ray_cast_ids(final_c_T_o);
    EXPECT_EQ(uncovered(scene.dilated(truth, 0), reused_mask), 0);
    EXPECT_EQ(uncovered(scene.dilated(truth, kMarginPx), reused_mask), 0);
    // How close the bound is: the smallest extra that covers the margin too.
    int needed = 0;
    while (needed < decision.extra_px &&
           uncovered(scene.dilated(truth, kMarginPx), scene.dilated(ids, kMarginPx + needed)) > 0) {
      ++needed;
    }
    std::printf("  corners moved %.2f px (+%.2f px inside cells): extra %d px, %d px needed\n",
                decision.objects[0].max_corner_px, decision.objects[0].interpolation_px, decision.extra_px, needed);
  }
  EXPECT_EQ(reused, int(motions.size()) - 1) << "all but the last (an 8 px shift) are within the dilation";
}

TEST_F(MaskReuse, TheBoundIsTightWhereTheSilhouetteMovesAsFarAsTheSurface) {
  // A box slid across the line of sight: its outline moves as far as any point of it, and
  // pixel centres then need the half diagonal that the bound adds to the corners' motion
  // (render_reuse.cpp, point 2). A bound any smaller, or a dilation by the corners' motion
  // alone, leaves part of the final silhouette's margin uncovered. (Found among 40 random
  // poses of this box: 2 needed that pixel, none more.)
  const camera::Intrinsics camera = wfov_camera();
  const camera::RayTable rays(camera);
  const test::Shape box = test::make_box({0.2f, 0.1f, 0.15f}, 4);
  render::DepthRenderer renderer = render::DepthRenderer::create(context(), camera, rays, kRange);
  renderer.add_mesh(box.positions, box.indices);
  // Cells of 1 cm keep the estimate for their insides below the 0.03 px that would round
  // the corners' 3.97 px up by themselves.
  mask::RenderReuse reuse = mask::RenderReuse::create(camera, {.margin_px = kMarginPx, .max_cell_m = 0.01});
  const std::uint32_t model = reuse.add_model(box.positions, box.indices);
  Eigen::Isometry3d rendered = Eigen::Isometry3d::Identity();
  rendered.translation() = Eigen::Vector3d(0.03 * std::sin(23.4), 0.02 * std::cos(12.6), 0.8);
  rendered.linear() = Eigen::AngleAxisd(0.3 * std::sin(16.2), Eigen::Vector3d(1, 9, 0.2).normalized()).toRotationMatrix();
  Eigen::Isometry3d final_c_T_o = rendered;
  final_c_T_o.translation() += 0.0113 * Eigen::Vector3d(std::cos(13.86), std::sin(13.86), 0.0);

  const std::vector<mask::ObjectMotion> objects{{.model = model, .rendered_c_T_o = rendered, .final_c_T_o = final_c_T_o}};
  const mask::ReuseDecision decision = reuse.decide(objects);
  ASSERT_TRUE(decision.reuse);
  const int corners_px = int(std::ceil(decision.objects[0].max_corner_px));
  EXPECT_EQ(corners_px, int(std::ceil(decision.objects[0].max_corner_px + decision.objects[0].interpolation_px)))
      << decision.objects[0].max_corner_px << " + " << decision.objects[0].interpolation_px << " px";
  EXPECT_EQ(decision.extra_px, corners_px + 1) << decision.objects[0].max_corner_px << " px at the corners";
  const std::vector<render::MeshInstance> rendered_box{{.mesh = 0, .c_T_o = rendered, .object_id = 1}};
  const std::vector<render::MeshInstance> final_box{{.mesh = 0, .c_T_o = final_c_T_o, .object_id = 1}};
  const std::vector<render::TriangleMesh> meshes{{box.positions, box.indices}};
  const std::vector<std::uint32_t> ids = renderer.render(rendered_box).object_id;
  const mask::Mask wanted =
      mask::object_mask(render::ray_cast(rays, meshes, final_box, kRange, 2).object_id, camera.width, camera.height, kMarginPx);
  EXPECT_EQ(uncovered(wanted, mask::object_mask(ids, camera.width, camera.height, decision.dilation_px)), 0);
  EXPECT_GT(uncovered(wanted, mask::object_mask(ids, camera.width, camera.height, kMarginPx + corners_px)), 0);
}

TEST_F(MaskReuse, AsksForASecondRenderWhenThePoseMovedMoreThanTheDilationAllows) {
  const Scene scene(context());
  const Eigen::Isometry3d rendered = bobbin_in_camera(0.1, 0.1, 1.2, 50, 10);
  const auto decide = [&](const std::optional<Eigen::Isometry3d>& from, const Eigen::Isometry3d& to) {
    const std::vector<mask::ObjectMotion> objects{{.model = scene.model(), .rendered_c_T_o = from, .final_c_T_o = to}};
    return scene.reuse().decide(objects);
  };
  // Unmoved: the render is the final silhouette itself.
  const mask::ReuseDecision still = decide(rendered, rendered);
  EXPECT_TRUE(still.reuse);
  EXPECT_EQ(still.extra_px, 0);
  EXPECT_EQ(still.dilation_px, kMarginPx);
  // 3 cm across the line of sight at 1.2 m: about 10 px, more than the margin.
  const mask::ReuseDecision far = decide(rendered, moved(rendered, {0.03, 0.0, 0.0}, {0, 0, 1}, 0.0));
  EXPECT_FALSE(far.reuse);
  EXPECT_TRUE(far.objects[0].drawn);
  EXPECT_GT(far.extra_px, kMarginPx);
  EXPECT_EQ(far.dilation_px, kMarginPx);
  // 3 deg about the axle turns the spokes by 12 px at the rim.
  EXPECT_FALSE(decide(rendered, moved(rendered, {0, 0, 0}, rendered.linear().col(1), 3.0)).reuse);
  // Partly outside the image at the rendered pose: what comes into view was never drawn,
  // however little it moved.
  const Eigen::Isometry3d at_the_edge = bobbin_in_camera(1.6, 0.0, 1.2, 50, 10);
  const mask::ReuseDecision entering = decide(at_the_edge, moved(at_the_edge, {-0.002, 0.0, 0.0}, {0, 0, 1}, 0.0));
  EXPECT_FALSE(entering.reuse);
  EXPECT_FALSE(entering.objects[0].drawn);
  // Beyond the render's far limit at the rendered pose, within it at the final one.
  const Eigen::Isometry3d beyond = bobbin_in_camera(0.0, 0.0, 3.3, 50, 10);
  EXPECT_FALSE(decide(beyond, moved(beyond, {0.0, 0.0, -0.3}, {0, 0, 1}, 0.0)).objects[0].drawn);
  // Not in the render at all: reusable only where the final pose shows nothing either.
  EXPECT_FALSE(decide(std::nullopt, rendered).reuse);
  const Eigen::Isometry3d behind = bobbin_in_camera(0.0, 0.0, -2.0, 50, 10);
  EXPECT_TRUE(decide(std::nullopt, behind).reuse);
}

TEST_F(MaskReuse, TrackerRenderCoversTheFinalSilhouetteOfARollingBobbinOnRayCastFrames) {
  const Scene scene(context());
  Tracker tracker = Tracker::create(context(), scene.camera());
  const ObjectId id = tracker.add_object(scene.bobbin().tracked, "bobbin");
  const camera::RayTable rays(scene.camera());
  const std::vector<render::TriangleMesh> meshes{{scene.bobbin().exact.positions, scene.bobbin().exact.indices}};
  // 1.5 cm and 1.5 deg of roll per frame and a turn of the axle (tracker_test.cpp's
  // bobbin), accelerating, so that the prediction is off and ICP moves the pose.
  const auto truth_at = [](int frame) {
    const double s = frame + 0.15 * frame * frame;
    return bobbin_in_camera(0.015 * s, 0.15, 1.6 - 0.01 * s, 40 + 0.8 * s, 1.5 * s);
  };
  tracker.initialize(id, truth_at(0));
  int reused = 0;
  for (int frame = 0; frame < 6; ++frame) {
    const std::vector<render::MeshInstance> instances{{.mesh = 0, .c_T_o = truth_at(frame), .object_id = 1}};
    const render::DepthFrame captured = render::ray_cast(rays, meshes, instances, kRange, 2);
    std::vector<std::uint16_t> depth(captured.depth_m.size());
    for (std::size_t i = 0; i < depth.size(); ++i) depth[i] = std::uint16_t(std::lround(captured.depth_m[i] * 1e4));
    tracker.track(depth, 1e-4);
    const ObjectEstimate& e = tracker.estimate(id);
    ASSERT_EQ(e.state, TrackingState::tracking) << "frame " << frame;
    const std::vector<mask::ObjectMotion> objects{
        {.model = scene.model(), .rendered_c_T_o = tracker.rendered_pose(id), .final_c_T_o = e.c_T_o}};
    const mask::ReuseDecision decision = scene.reuse().decide(objects);
    SCOPED_TRACE(testing::Message() << "frame " << frame << ": corners " << decision.objects[0].max_corner_px
                                    << " px, extra " << decision.extra_px);
    EXPECT_EQ(decision.reuse, frame != 1);
    std::printf("  frame %d: corners moved %.2f px, extra %d px%s\n", frame, decision.objects[0].max_corner_px,
                decision.extra_px, decision.reuse ? "" : ": second render");
    if (!decision.reuse) continue;
    ++reused;
    const mask::Mask reused_mask = scene.dilated(tracker.rendered_ids(), decision.dilation_px);
    const std::vector<std::uint32_t> truth = scene.ray_cast_ids(e.c_T_o);
    EXPECT_EQ(uncovered(scene.dilated(truth, kMarginPx), reused_mask), 0);
    // And no wider than the motion asks for: the second render's mask plus the extra ring.
    EXPECT_LE(count(reused_mask), count(scene.dilated(scene.render_ids(e.c_T_o), kMarginPx + 2 * decision.extra_px)));
  }
  // All but frame 1: the tracker had no motion to predict from yet, drew the bobbin where
  // it was in frame 0, and it had rolled 2 cm since (9 px, more than the margin).
  EXPECT_EQ(reused, 5);
}

}  // namespace
}  // namespace vkloco::track
