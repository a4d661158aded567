// The bobbin subdivided only along its creases and boundaries, as far as the Azure
// Kinect's lens needs (mesh::subdivide_creases), rendered on the GPU against the CPU
// ray-caster of the ORIGINAL, unsubdivided model, which is exact: the same tolerance as
// depth_renderer_test.cpp (depth within 0.5 mm on >= 99 % of the pixels both call valid,
// silhouettes differ only on edge pixels), with fewer triangles than a uniform edge bound
// needs.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "support/gpu_fixture.hpp"
#include "support/render_agreement.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/camera/camera_model.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/mesh/subdivide.hpp"
#include "vkloco/render/depth_renderer.hpp"
#include "vkloco/render/ray_caster.hpp"

namespace vkloco::render {
namespace {

// The WFOV 2x2 binned mode's minimum range (shared/reference/azure_kinect.md): nothing
// nearer is measured, so no edge needs to be right nearer than this.
constexpr double kNearestDistanceM = 0.25;
constexpr double kMaxSagittaPx = 0.5;

// The distorted projection, limited to the image: edges outside it are never drawn.
mesh::PixelProjection image_projection(const camera::Intrinsics& intrinsics) {
  return [model = camera::CameraModel<double>(intrinsics), w = intrinsics.width,
          h = intrinsics.height](const Eigen::Vector3d& p_c) -> std::optional<Eigen::Vector2d> {
    const auto uv = model.project(p_c);
    if (!uv || uv->x() < -0.5 || uv->y() < -0.5 || uv->x() > w - 0.5 || uv->y() > h - 0.5) return std::nullopt;
    return uv;
  };
}

mesh::Model bobbin() { return mesh::load_model(VKLOCO_ASSETS_DIR "/models/bobbin.glb"); }

// The bobbin's centre at (x, y, z) in the camera, its axle (object y) turned `axle_deg`
// from the camera's z axis about the image's vertical, then rolled about the axle.
Eigen::Isometry3d bobbin_in_camera(double x, double y, double z, double axle_deg, double roll_deg) {
  const double d = M_PI / 180.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  T.linear() = (Eigen::AngleAxisd(axle_deg * d, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(roll_deg * d, Eigen::Vector3d::UnitY())).toRotationMatrix();
  return T;
}

class SubdividedBobbin : public test::GpuTest {
 protected:
  SubdividedBobbin()
      : intrinsics_(test::wfov_depth_camera()),
        rays_(intrinsics_),
        original_(mesh::merge_meshes(bobbin())),
        max_crease_edge_m_(mesh::max_crease_edge_for_sagitta(image_projection(intrinsics_), kNearestDistanceM,
                                                             kMaxSagittaPx)),
        subdivided_(mesh::merge_meshes(mesh::subdivide_creases(bobbin(), {.max_crease_edge_m = max_crease_edge_m_}))) {}

  // The GPU render of `drawn` against the ray-caster of the original bobbin at c_T_o.
  test::Agreement agreement(const mesh::Mesh& drawn, const Eigen::Isometry3d& c_T_o) const {
    DepthRenderer renderer = DepthRenderer::create(context(), intrinsics_, rays_);
    renderer.add_mesh(drawn.positions, drawn.indices);
    const std::vector<MeshInstance> instances{{.mesh = 0, .c_T_o = c_T_o}};
    const std::vector<TriangleMesh> reference{{original_.positions, original_.indices}};
    return test::compare(renderer.render(instances), ray_cast(rays_, reference, instances));
  }

  camera::Intrinsics intrinsics_;
  camera::RayTable rays_;
  mesh::Mesh original_;
  double max_crease_edge_m_;
  mesh::Mesh subdivided_;
};

// Facing the camera at 0.5 m (its axle end 0.27 m away), turned at 1.0 and 1.6 m (the
// tracker tests' pose), and at 2.5 m 44 deg off the axis, where the lens bends most.
const std::vector<Eigen::Isometry3d>& poses() {
  static const std::vector<Eigen::Isometry3d> all{
      bobbin_in_camera(0.0, 0.0, 0.5, 0, 10), bobbin_in_camera(0.3, 0.2, 1.0, 35, 20),
      bobbin_in_camera(0.0, 0.15, 1.6, 50, 0), bobbin_in_camera(-2.4, 0.3, 2.5, 70, 5)};
  return all;
}

TEST_F(SubdividedBobbin, RendersWithinTheToleranceOfTheOriginalsRayCastAt0_5To2_5m) {
  for (const Eigen::Isometry3d& c_T_o : poses()) {
    const test::Agreement a = agreement(subdivided_, c_T_o);
    EXPECT_GT(a.object_pixels, 2000u);
    EXPECT_TRUE(a.within_tolerance()) << "at " << c_T_o.translation().transpose() << ": " << a;
  }
}

TEST_F(SubdividedBobbin, TheUnsubdividedBobbinMissesTheTolerance) {
  // Without subdivision the lens's curves are drawn as long chords: the test above can
  // tell the difference.
  std::size_t missed = 0;
  for (const Eigen::Isometry3d& c_T_o : poses()) missed += !agreement(original_, c_T_o).within_tolerance();
  EXPECT_GE(missed, 2u);
}

TEST_F(SubdividedBobbin, NeedsFewerTrianglesThanAUniformBound) {
  // Measured: 1536 triangles in the file; 52888 with creases bounded (3.4 cm); 76032 with
  // every edge held to the same 3.4 cm; 2445312 with every edge spanning at most 4 pixels
  // at 0.25 m (max_edge_length_for_camera, too slow to build here). The bobbin is made
  // of thin parts (1.1 cm spoke facets, 4-5 cm rim faces), whose interiors the creases'
  // propagation refines almost as a uniform bound would: most of the saving comes from
  // deriving the length from the lens rather than from the angular resolution.
  const std::size_t uniform = mesh::triangle_count(mesh::subdivide_long_edges(bobbin(), {.max_edge_m = max_crease_edge_m_}));
  EXPECT_NEAR(max_crease_edge_m_, 0.034, 0.001);
  EXPECT_LT(4 * mesh::triangle_count(subdivided_), 3 * uniform);
  EXPECT_LT(mesh::triangle_count(subdivided_), 60000u);
}

TEST_F(SubdividedBobbin, TheCreaseLengthBendsAtMostTheBoundThroughTheRealLens) {
  // Random placements from the nearest distance outwards: the derivation's sampling grid
  // and refinement must not miss the lens's worst place, at the rim of its view.
  const mesh::PixelProjection project = image_projection(intrinsics_);
  std::mt19937 random(11);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> range(kNearestDistanceM, 4.0 * kNearestDistanceM);
  double worst_px = 0.0;
  for (int i = 0; i < 300000; ++i) {
    const Eigen::Vector3d middle = range(random) * Eigen::Vector3d(normal(random), normal(random), 1.0).normalized();
    const Eigen::Vector3d half =
        0.5 * max_crease_edge_m_ * Eigen::Vector3d(normal(random), normal(random), normal(random)).normalized();
    if (const auto sagitta = mesh::projected_sagitta_px(project, middle - half, middle + half)) {
      worst_px = std::max(worst_px, *sagitta);
    }
  }
  EXPECT_LE(worst_px, kMaxSagittaPx);
  EXPECT_GT(worst_px, 0.9 * kMaxSagittaPx) << "the bound is tight";
}

}  // namespace
}  // namespace vkloco::render
