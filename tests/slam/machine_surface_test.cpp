// The model surface that machine registration counts (slam/enrich/surface_samples.hpp,
// surface_visibility.hpp), on analytic boxes: samples spread evenly over the area and lie
// on it; the views that the model itself blocks hide what they should.
#include <gtest/gtest.h>

#include <cmath>

#include "enrich/surface_samples.hpp"
#include "enrich/surface_visibility.hpp"
#include "support/shapes.hpp"

namespace vkloco::slam {
namespace {

// An axis-aligned box of `size_m` standing on z = 0 at `centre_xy`, as one mesh.
mesh::Mesh box_on_floor(const Eigen::Vector3f& size_m, const Eigen::Vector2f& centre_xy) {
  const test::Shape box = test::make_box(size_m, 1);
  mesh::Mesh m;
  for (const Eigen::Vector3f& p : box.positions) {
    m.positions.push_back(p + Eigen::Vector3f(centre_xy.x(), centre_xy.y(), 0.5f * size_m.z()));
  }
  m.indices = box.indices;
  mesh::compute_normals(m);
  return m;
}

// Distance from p to the surface of the box [lo, hi], and the outward normal of its
// nearest face.
std::pair<double, Eigen::Vector3d> to_box_surface(const Eigen::Vector3d& p, const Eigen::Vector3d& lo,
                                                 const Eigen::Vector3d& hi) {
  double best = INFINITY;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    for (const int side : {-1, 1}) {
      const double d = std::abs(p[k] - (side < 0 ? lo[k] : hi[k]));
      if (d < best) {
        best = d;
        normal = Eigen::Vector3d::Zero();
        normal[k] = side;
      }
    }
  }
  return {best, normal};
}

TEST(SurfaceSamples, LieOnTheBoxWithItsFaceNormalsOnePerVoxel) {
  // 1.0 x 0.6 x 0.4 m: 2.48 m^2, which a 2 cm grid aligned with the faces cuts into
  // 6200 squares.
  const mesh::Model model{{box_on_floor({1.0f, 0.6f, 0.4f}, {0.5f, 0.3f})}};
  EXPECT_NEAR(surface_area_m2(model), 2.48, 1e-6);
  const SurfaceSamples raw = sample_surface(model, 0.01);
  const Eigen::Vector3d lo(0.0, 0.0, 0.0), hi(1.0, 0.6, 0.4);
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const auto [distance_m, normal] = to_box_surface(raw.points[i], lo, hi);
    ASSERT_LT(distance_m, 1e-6) << "sample " << i << " is off the surface";
    ASSERT_NEAR(raw.normals[i].dot(normal), 1.0, 1e-6) << "sample " << i << " has another face's normal";
  }
  // Each sample stands for about the same area: 1 cm steps give about one per cm^2.
  EXPECT_NEAR(double(raw.size()), 24800.0, 0.05 * 24800.0);
  const SurfaceSamples per_voxel = select_per_voxel(raw, 0.02);
  // The faces at x, y, z = 0 lie on voxel boundaries; the edges' voxels are shared, so a
  // few squares fewer than 6200.
  EXPECT_GE(per_voxel.size(), 5900u);
  EXPECT_LE(per_voxel.size(), 6200u);
  EXPECT_EQ(select_per_voxel(raw, 0.02).points, per_voxel.points);
}

TEST(SurfaceVisibility, TheRingSeesNeitherTheBottomNorAPartInside) {
  // A box on the floor with a smaller box inside it, as a machine's housing round a part.
  const mesh::Model model{
      {box_on_floor({1.0f, 0.6f, 0.8f}, {0.0f, 0.0f}), box_on_floor({0.4f, 0.2f, 0.3f}, {0.1f, 0.0f})}};
  const double voxel_m = 0.02;
  const SurfaceSamples raw = sample_surface(model, 0.5 * voxel_m);
  const SurfaceSamples samples = select_per_voxel(raw, voxel_m);
  OccupancyGrid occupancy(Eigen::AlignedBox3d(Eigen::Vector3d(-2, -2, 0), Eigen::Vector3d(2, 2, 1.6)), voxel_m);
  for (const Eigen::Vector3d& p : raw.points) occupancy.mark(p);
  const std::vector<Eigen::Vector3d> ring = viewpoint_ring({0.0, 0.0}, 1.8, 1.5, 36);
  const std::vector<std::uint64_t> masks =
      visibility_masks(samples, ring, occupancy, 70.0 * M_PI / 180.0, ViewCount::each);
  int inner = 0, bottoms = 0, tops = 0, sides = 0;
  int inner_seen = 0, bottom_seen = 0, top_hidden = 0, side_hidden = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Eigen::Vector3d& p = samples.points[i];
    const bool in_part = std::abs(p.x() - 0.1) <= 0.2 + 1e-6 && std::abs(p.y()) <= 0.1 + 1e-6 && p.z() <= 0.3 + 1e-6;
    const bool bottom = p.z() < 1e-6;
    const bool top = std::abs(p.z() - 0.8) < 1e-6;
    // The outer box's sides, away from its edges (where the grid's voxels straddle faces).
    const bool side = !in_part && !bottom && !top && p.z() > 0.1 && p.z() < 0.7 &&
                      (std::abs(std::abs(p.x()) - 0.5) < 1e-6 || std::abs(std::abs(p.y()) - 0.3) < 1e-6);
    inner += in_part;
    bottoms += bottom && !in_part;
    tops += top;
    sides += side;
    if (in_part && masks[i] != 0) ++inner_seen;
    if (bottom && !in_part && masks[i] != 0) ++bottom_seen;
    if (top && masks[i] == 0) ++top_hidden;
    if (side && masks[i] == 0) ++side_hidden;
  }
  // In 2 cm voxels: the part's 0.44 m^2 and the bottom's 0.08 m^2 under it (1300), the
  // rest of the bottom (1300), the top (1500) and the sides away from the edges (4800).
  EXPECT_GT(inner, 1200);
  EXPECT_GT(bottoms, 1200);
  EXPECT_GT(tops, 1450);
  EXPECT_GT(sides, 4600);
  EXPECT_EQ(inner_seen, 0);
  EXPECT_EQ(bottom_seen, 0);
  EXPECT_EQ(top_hidden, 0);
  EXPECT_EQ(side_hidden, 0);
  // A side is seen only from the ring's half in front of it: the +x side's centre.
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if ((samples.points[i] - Eigen::Vector3d(0.5, 0.01, 0.41)).norm() > 0.015) continue;
    for (std::size_t v = 0; v < ring.size(); ++v) {
      if (masks[i] >> v & 1u) {
        EXPECT_GT(ring[v].x(), 0.5) << "viewpoint " << v << " sees the +x side from behind";
      }
    }
    EXPECT_TRUE(masks[i] & 1u) << "the viewpoint straight in front does not see it";
  }
}

TEST(OccupancyGrid, BlocksExactlyTheSegmentsThroughAMarkedVoxel) {
  OccupancyGrid grid(Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1)), 0.1);
  grid.mark({0.55, 0.55, 0.55});  // the voxel [0.5, 0.6)^3
  EXPECT_TRUE(grid.blocked({0.05, 0.55, 0.55}, {0.95, 0.55, 0.55}));
  EXPECT_TRUE(grid.blocked({0.05, 0.05, 0.05}, {0.95, 0.95, 0.95}));  // the diagonal through it
  EXPECT_FALSE(grid.blocked({0.05, 0.65, 0.55}, {0.95, 0.65, 0.55}));  // the row above
  EXPECT_FALSE(grid.blocked({0.05, 0.55, 0.55}, {0.45, 0.55, 0.55}));  // ends short of it
  // Passing the voxel's corner (0.6, 0.6) 7 mm outside, and 7 mm inside.
  EXPECT_FALSE(grid.blocked({0.49, 0.72, 0.55}, {0.72, 0.49, 0.55}));
  EXPECT_TRUE(grid.blocked({0.48, 0.71, 0.55}, {0.71, 0.48, 0.55}));
  // Outside the box nothing is occupied.
  EXPECT_FALSE(grid.blocked({-3.0, 0.55, 0.55}, {-1.0, 0.55, 0.55}));
}

}  // namespace
}  // namespace vkloco::slam
