// render/view_chunks: the triangles regrouped into compact chunks, none lost or turned,
// and the sphere test that decides which chunks the depth renderer clips.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "support/shapes.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/camera/camera_model.hpp"
#include "vkloco/render/view_chunks.hpp"

namespace vkloco::render {
namespace {

std::vector<std::array<std::uint32_t, 3>> sorted_triangles(std::span<const std::uint32_t> indices) {
  std::vector<std::array<std::uint32_t, 3>> triangles;
  for (std::size_t t = 0; t < indices.size(); t += 3) {
    // Rotated so the smallest index leads: the same triangle with the same winding.
    std::array<std::uint32_t, 3> tri{indices[t], indices[t + 1], indices[t + 2]};
    std::rotate(tri.begin(), std::min_element(tri.begin(), tri.end()), tri.end());
    triangles.push_back(tri);
  }
  std::sort(triangles.begin(), triangles.end());
  return triangles;
}

TEST(ViewChunks, KeepEveryTriangleWithItsWindingInCompactChunks) {
  const test::Shape plane = test::make_plane(4.0f, 40);  // 3200 triangles over 4 x 4 m
  const ChunkedTriangles chunked = chunk_triangles(plane.positions, plane.indices, 64);
  EXPECT_EQ(sorted_triangles(chunked.indices), sorted_triangles(plane.indices));
  ASSERT_EQ(chunked.chunks.size(), 64u);  // halved six times
  std::uint32_t next = 0;
  for (const ViewChunk& chunk : chunked.chunks) {
    EXPECT_EQ(chunk.first_index, next);
    EXPECT_EQ(chunk.index_count, 3u * 50u);
    next += chunk.index_count;
    for (std::uint32_t i = chunk.first_index; i < chunk.first_index + chunk.index_count; ++i) {
      EXPECT_LE((plane.positions[chunked.indices[i]].cast<double>() - chunk.centre_o).norm(), chunk.radius_m);
    }
    // 25 cells of 0.1 m: blocks of 0.5 x 0.5 m (radius 0.35 m), not strips of 2.5 m.
    EXPECT_LT(chunk.radius_m, 0.4);
  }
}

const camera::Intrinsics& wfov() {
  static const camera::Intrinsics depth =
      camera::read_calibration(VKLOCO_ASSETS_DIR "/calibrations/azure_kinect_wfov_2x2binned.json").depth;
  return depth;
}

TEST(ViewChunks, SpheresAheadAreInsideBehindOutsideAndAcrossTheRimStraddle) {
  const camera::Intrinsics& camera = wfov();
  const double near_m = 0.05;
  EXPECT_EQ(sphere_view(camera, {0.0, 0.0, 2.0}, 0.5, near_m), SphereView::inside);
  EXPECT_EQ(sphere_view(camera, {0.0, 0.0, -2.0}, 0.5, near_m), SphereView::outside);
  EXPECT_EQ(sphere_view(camera, {0.0, 0.0, 0.3}, 0.5, near_m), SphereView::straddles);  // around the camera
  EXPECT_EQ(sphere_view(camera, {0.0, 0.0, 0.3}, 0.26, near_m), SphereView::straddles);  // reaches the near plane
  // Beside the camera, 90 deg off the axis: beyond the metric radius (about 60 deg).
  EXPECT_EQ(sphere_view(camera, {2.0, 0.0, 0.0}, 0.5, near_m), SphereView::outside);
  // On the rim of the field of view.
  const double rim_rad = std::atan(camera::effective_metric_radius(camera));
  EXPECT_EQ(sphere_view(camera, {2.0 * std::sin(rim_rad), 0.0, 2.0 * std::cos(rim_rad)}, 0.1, near_m),
            SphereView::straddles);
  camera::Intrinsics pinhole = camera;
  pinhole.model = camera::LensModel::pinhole;
  EXPECT_EQ(sphere_view(pinhole, {2.0, 0.0, 1.0}, 0.5, near_m), SphereView::inside);  // projects, off the image
  EXPECT_EQ(sphere_view(pinhole, {2.0, 0.0, 0.3}, 0.5, near_m), SphereView::straddles);
}

// Both certain answers hold for every point: points sampled in spheres called inside all
// project through the exact model; none of a sphere called outside does at z >= near.
TEST(ViewChunks, SpheresCalledInsideProjectAndSpheresCalledOutsideDoNot) {
  const camera::Intrinsics& camera = wfov();
  const camera::CameraModel<double> model(camera);
  const double near_m = 0.05;
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int inside = 0, outside = 0;
  for (int s = 0; s < 4000; ++s) {
    const Eigen::Vector3d centre(3.0 * unit(random), 3.0 * unit(random), 3.0 * unit(random));
    const double radius_m = 0.05 + 0.5 * (1.0 + unit(random));
    const SphereView view = sphere_view(camera, centre, radius_m, near_m);
    if (view == SphereView::straddles) continue;
    ++(view == SphereView::inside ? inside : outside);
    for (int p = 0; p < 50; ++p) {
      const Eigen::Vector3d point =
          centre + radius_m * std::abs(unit(random)) * Eigen::Vector3d(unit(random), unit(random), unit(random)).normalized();
      const bool seen = point.z() >= near_m && model.project(point).has_value();
      ASSERT_EQ(seen, view == SphereView::inside) << "sphere at " << centre.transpose() << " r " << radius_m;
    }
  }
  EXPECT_GT(inside, 50);
  EXPECT_GT(outside, 500);
}

}  // namespace
}  // namespace vkloco::render
