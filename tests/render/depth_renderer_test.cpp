// The distorted depth renderer against the CPU ray-caster (issue: depth within 0.5 mm on
// >= 99 % of the pixels both call valid; silhouettes differ only on edge pixels).
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "support/gpu_fixture.hpp"
#include "support/render_agreement.hpp"
#include "support/shapes.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/error.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/mesh/orientation.hpp"
#include "vkloco/render/depth_renderer.hpp"
#include "vkloco/render/normal_code.hpp"
#include "vkloco/render/ray_caster.hpp"

namespace vkloco::render {
namespace {

Eigen::Isometry3d pose(double x, double y, double z, double rx_deg, double ry_deg, double rz_deg) {
  const double d = M_PI / 180.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  T.linear() = (Eigen::AngleAxisd(rz_deg * d, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(ry_deg * d, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rx_deg * d, Eigen::Vector3d::UnitX())).toRotationMatrix();
  return T;
}

class DepthRendering : public test::GpuTest {
 protected:
  void expect_agreement(const std::vector<test::Shape>& shapes, const std::vector<MeshInstance>& instances) {
    const camera::Intrinsics intrinsics = test::wfov_depth_camera();
    const camera::RayTable rays(intrinsics);
    DepthRenderer renderer = DepthRenderer::create(context(), intrinsics, rays);
    std::vector<TriangleMesh> meshes;
    for (const test::Shape& s : shapes) {
      renderer.add_mesh(s.positions, s.indices);
      meshes.push_back({s.positions, s.indices});
    }
    const DepthFrame gpu = renderer.render(instances);
    const DepthFrame cpu = ray_cast(rays, meshes, instances);
    const test::Agreement a = test::compare(gpu, cpu);
    ASSERT_GT(a.object_pixels, 2000u) << "the scene must fill part of the image";
    EXPECT_GE(double(a.within_half_mm), 0.99 * double(a.both_valid))
        << a.within_half_mm << " of " << a.both_valid << " pixels within 0.5 mm";
    EXPECT_EQ(a.silhouette_mismatch_off_edge, 0u);
    expect_same_normals(gpu, cpu);
  }

  // Each pixel's triangle normal, facing the camera: where both hit the same surface
  // within 0.5 mm, the same direction within 0.02 deg (the code's own error is 0.006 deg),
  // but on pixels along edges, where the two may hit neighbouring triangles.
  static void expect_same_normals(const DepthFrame& gpu, const DepthFrame& cpu) {
    std::size_t compared = 0, differing = 0;
    for (std::size_t i = 0; i < gpu.depth_m.size(); ++i) {
      if (!(gpu.depth_m[i] > 0.0f && cpu.depth_m[i] > 0.0f) || std::abs(gpu.depth_m[i] - cpu.depth_m[i]) > 0.5e-3f) continue;
      ASSERT_NE(gpu.normal_code[i], 0u);
      ASSERT_NE(cpu.normal_code[i], 0u);
      const Eigen::Vector3f g = decode_normal(gpu.normal_code[i]).head<3>(), c = decode_normal(cpu.normal_code[i]).head<3>();
      ++compared;
      // The sine of the angle: a cosine this close to 1 is below float's resolution.
      if (g.dot(c) <= 0.0f || g.cross(c).norm() > std::sin(0.02f * float(M_PI) / 180.0f)) ++differing;
    }
    EXPECT_GT(compared, 2000u);
    EXPECT_LE(double(differing), 0.01 * double(compared)) << differing << " of " << compared << " normals differ";
  }
};

TEST_F(DepthRendering, TiltedPlaneAt1mMatchesTheRayCaster) {
  expect_agreement({test::make_plane(1.2f, 60)}, {{.mesh = 0, .c_T_o = pose(0.1, 0.0, 1.0, 20, -30, 10)}});
}

TEST_F(DepthRendering, BoxAt0_5mMatchesTheRayCaster) {
  expect_agreement({test::make_box({0.3f, 0.2f, 0.25f}, 16)}, {{.mesh = 0, .c_T_o = pose(0.05, 0.02, 0.5, 30, 40, 0)}});
}

TEST_F(DepthRendering, CylinderAt2_5mOffAxisMatchesTheRayCaster) {
  expect_agreement({test::make_cylinder(0.4f, 0.6f, 96, 8)}, {{.mesh = 0, .c_T_o = pose(-1.2, 0.4, 2.5, 10, 0, 70)}});
}

TEST_F(DepthRendering, SeveralObjectsInOnePassOccludeEachOther) {
  expect_agreement({test::make_box({0.3f, 0.3f, 0.3f}, 12), test::make_cylinder(0.3f, 1.0f, 96, 8)},
                   {{.mesh = 0, .c_T_o = pose(0.0, 0.0, 1.0, 10, 20, 0), .object_id = 1},
                    {.mesh = 1, .c_T_o = pose(0.2, 0.0, 1.6, 0, 0, 90), .object_id = 2},
                    {.mesh = 0, .c_T_o = pose(-0.6, 0.3, 2.0, 0, 45, 0), .object_id = 3}});
}

TEST_F(DepthRendering, ClosedMeshesAreCulledFromTheRightSideWhicheverWayTheyAreWound) {
  // Closed meshes are drawn without the triangles facing away: the bobbin as the asset
  // winds it and turned inside out must both match the ray-caster, which ignores winding.
  const mesh::Mesh bobbin = mesh::merge_meshes(mesh::load_model(VKLOCO_ASSETS_DIR "/models/bobbin.glb"));
  test::Shape outward{bobbin.positions, bobbin.indices};
  test::Shape inward = outward;
  for (std::size_t t = 0; t < inward.indices.size(); t += 3) std::swap(inward.indices[t + 1], inward.indices[t + 2]);
  ASSERT_EQ(mesh::closure(outward.positions, outward.indices), mesh::Closure::closed_outward);
  ASSERT_EQ(mesh::closure(inward.positions, inward.indices), mesh::Closure::closed_inward);
  // Upright, axle 50 deg from the image's x axis, rim and spokes in front of each other.
  const Eigen::Isometry3d at = pose(0.0, 0.1, 1.8, 90, 0, 50);
  expect_agreement({outward}, {{.mesh = 0, .c_T_o = at}});
  expect_agreement({inward}, {{.mesh = 0, .c_T_o = at}});
}

TEST_F(DepthRendering, NothingIsDrawnBeyondTheMetricRadius) {
  // A wall at 0.5 m fills the whole view; only pixels with a ray may receive depth.
  const camera::Intrinsics intrinsics = test::wfov_depth_camera();
  const camera::RayTable rays(intrinsics);
  DepthRenderer renderer = DepthRenderer::create(context(), intrinsics, rays);
  const test::Shape wall = test::make_plane(12.0f, 200);
  renderer.add_mesh(wall.positions, wall.indices);
  const std::vector<MeshInstance> instances{{.mesh = 0, .c_T_o = pose(0, 0, 0.5, 0, 0, 0)}};
  const DepthFrame frame = renderer.render(instances);
  std::size_t drawn = 0, drawn_without_ray = 0;
  for (int v = 0; v < frame.height; ++v) {
    for (int u = 0; u < frame.width; ++u) {
      const bool has_depth = frame.depth_m[std::size_t(v) * std::size_t(frame.width) + std::size_t(u)] > 0;
      drawn += has_depth;
      drawn_without_ray += has_depth && !rays.is_valid(u, v);
    }
  }
  EXPECT_EQ(drawn_without_ray, 0u);
  EXPECT_GE(double(drawn), 0.99 * double(rays.valid_pixel_count()));
}

TEST_F(DepthRendering, BadMeshesAndHandlesAreErrors) {
  const camera::Intrinsics intrinsics = test::wfov_depth_camera();
  const camera::RayTable rays(intrinsics);
  DepthRenderer renderer = DepthRenderer::create(context(), intrinsics, rays);
  const std::vector<Eigen::Vector3f> positions{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<std::uint32_t> out_of_range{0, 1, 3};
  EXPECT_THROW(renderer.add_mesh(positions, out_of_range), Error);
  EXPECT_THROW(renderer.add_mesh({}, {}), Error);
  const std::vector<MeshInstance> instances{{.mesh = 4, .c_T_o = Eigen::Isometry3d::Identity()}};
  EXPECT_THROW(renderer.render(instances), Error);
  EXPECT_THROW(DepthRenderer::create(context(), intrinsics, rays, {.near_m = 2.0, .far_m = 1.0}), Error);
}

}  // namespace
}  // namespace vkloco::render
