#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <set>

#include "mesh/mesh_test_support.hpp"
#include "vkloco/error.hpp"
#include "vkloco/mesh/subdivide.hpp"

namespace vkloco::mesh {
namespace {

using testing::closed_box;
using testing::surface_area;

double longest_edge(const Mesh& mesh) {
  double longest = 0.0;
  for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3f a = mesh.positions[mesh.indices[t + c]];
      const Eigen::Vector3f b = mesh.positions[mesh.indices[t + (c + 1) % 3]];
      longest = std::max(longest, static_cast<double>((a - b).norm()));
    }
  }
  return longest;
}

// Undirected edges by the positions of their ends, each with the number of triangles that
// use it: welding by position is what makes cracks visible across UV/normal seams.
std::map<std::pair<std::array<float, 3>, std::array<float, 3>>, int> edge_uses(const Mesh& mesh) {
  std::map<std::pair<std::array<float, 3>, std::array<float, 3>>, int> uses;
  const auto key = [](const Eigen::Vector3f& p) { return std::array<float, 3>{p.x(), p.y(), p.z()}; };
  for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
    for (int c = 0; c < 3; ++c) {
      auto a = key(mesh.positions[mesh.indices[t + c]]);
      auto b = key(mesh.positions[mesh.indices[t + (c + 1) % 3]]);
      if (b < a) std::swap(a, b);
      ++uses[{a, b}];
    }
  }
  return uses;
}

// A box as CAD exporters write it: 24 vertices, each face with its own flat normal, so
// that every edge is a seam between two faces that do not share vertices.
Mesh box_with_seams(const Eigen::Vector3f& size) {
  const Mesh shared = closed_box(Eigen::Vector3f::Zero(), size);
  Mesh box;
  box.name = "seamed box";
  for (std::size_t t = 0; t < shared.indices.size(); t += 3) {
    const Eigen::Vector3f a = shared.positions[shared.indices[t]];
    const Eigen::Vector3f b = shared.positions[shared.indices[t + 1]];
    const Eigen::Vector3f c = shared.positions[shared.indices[t + 2]];
    const Eigen::Vector3f n = (b - a).cross(c - a).normalized();
    for (const Eigen::Vector3f& p : {a, b, c}) {
      box.indices.push_back(static_cast<std::uint32_t>(box.positions.size()));
      box.positions.push_back(p);
      box.normals.push_back(n);
      box.uvs.emplace_back(p.x(), p.y());
    }
  }
  return box;
}

TEST(Subdivision, MaxEdgeForCameraIsTheChordThatSpansTheAllowedPixels) {
  // Azure Kinect WFOV 2x2 binned: fx = 252.32 px (assets/calibrations), so about 1/252.32
  // rad/pixel at the centre; at 0.5 m, 4 pixels.
  const double edge_m = max_edge_length_for_camera(1.0 / 252.32, 0.5, 4.0);
  EXPECT_NEAR(edge_m, 0.5 * 4.0 / 252.32, 1e-6);
  EXPECT_NEAR(2.0 * std::atan(edge_m / (2.0 * 0.5)), 4.0 / 252.32, 1e-12);
  EXPECT_THROW(max_edge_length_for_camera(0.0, 0.5, 4.0), Error);
  EXPECT_THROW(max_edge_length_for_camera(0.004, -1.0, 4.0), Error);
}

TEST(Subdivision, EveryEdgeIsAtMostTheBound) {
  const Mesh box = subdivide_long_edges(closed_box({0, 0, 0}, {1.33f, 0.4f, 0.7f}), {.max_edge_m = 0.05});
  EXPECT_LE(longest_edge(box), 0.05);
  EXPECT_GT(longest_edge(box), 0.025);  // nothing split that did not need it
}

TEST(Subdivision, PreservesAreaBoundingBoxAndPlanes) {
  const Mesh input = closed_box({-0.5f, 0, 0.1f}, {0.83f, 0.4f, 0.8f});
  const Mesh output = subdivide_long_edges(input, {.max_edge_m = 0.03});
  EXPECT_NEAR(surface_area(output), surface_area(input), 1e-6 * surface_area(input));
  EXPECT_TRUE(bounding_box(output).isApprox(bounding_box(input)));
  // New vertices lie on the box's faces: one coordinate sits on a face plane.
  for (const Eigen::Vector3f& p : output.positions) {
    const bool on_face = p.x() == -0.5f || p.x() == 0.83f || p.y() == 0.0f || p.y() == 0.4f ||
                         p.z() == 0.1f || p.z() == 0.8f;
    EXPECT_TRUE(on_face) << p.transpose();
  }
}

TEST(Subdivision, KeepsAClosedManifoldClosedWithoutCracks) {
  const Mesh input = closed_box({0, 0, 0}, {1, 0.5f, 0.3f});
  const Mesh output = subdivide_long_edges(input, {.max_edge_m = 0.07});
  const auto uses = edge_uses(output);
  for (const auto& [edge, count] : uses) ASSERT_EQ(count, 2) << "an open or non-manifold edge";
  // Euler characteristic of a sphere: V - E + F = 2.
  const long vertices = static_cast<long>(output.positions.size());
  const long edges = static_cast<long>(uses.size());
  const long faces = static_cast<long>(triangle_count(output));
  EXPECT_EQ(vertices - edges + faces, 2);
}

TEST(Subdivision, SplitsSeamEdgesTheSameWayOnBothSides) {
  const Mesh output = subdivide_long_edges(box_with_seams({1, 0.5f, 0.3f}), {.max_edge_m = 0.07});
  for (const auto& [edge, count] : edge_uses(output)) ASSERT_EQ(count, 2) << "a crack along a seam";
  EXPECT_LE(longest_edge(output), 0.07);
}

TEST(Subdivision, InterpolatesUvsAndKeepsFlatNormalsAndWinding) {
  const Mesh input = box_with_seams({1, 0.5f, 0.3f});
  const Mesh output = subdivide_long_edges(input, {.max_edge_m = 0.1});
  ASSERT_EQ(output.uvs.size(), output.positions.size());
  for (std::size_t v = 0; v < output.positions.size(); ++v) {
    // box_with_seams sets uv = (x, y), a linear function that interpolation must keep.
    EXPECT_NEAR(output.uvs[v].x(), output.positions[v].x(), 1e-6f);
    EXPECT_NEAR(output.uvs[v].y(), output.positions[v].y(), 1e-6f);
  }
  for (std::size_t t = 0; t < output.indices.size(); t += 3) {
    const Eigen::Vector3f a = output.positions[output.indices[t]];
    const Eigen::Vector3f n = (output.positions[output.indices[t + 1]] - a).cross(output.positions[output.indices[t + 2]] - a);
    EXPECT_GT(n.normalized().dot(output.normals[output.indices[t]]), 0.999f);
  }
}

TEST(Subdivision, TriangleCountStaysNearTheAreaBound) {
  const Mesh input = closed_box({0, 0, 0}, {1.33f, 0.4f, 1.33f});
  const double max_edge_m = 0.04;
  const Mesh output = subdivide_long_edges(input, {.max_edge_m = max_edge_m});
  // No triangle with edges <= L has more area than the equilateral one, so at least
  // area / (sqrt(3)/4 L^2) triangles are needed; bisection makes right isosceles
  // triangles with hypotenuse L (area L^2 / 4), a factor sqrt(3) more, allowing twice that
  // where edge lengths do not divide evenly.
  const double minimum = surface_area(input) / (std::sqrt(3.0) / 4.0 * max_edge_m * max_edge_m);
  EXPECT_GE(static_cast<double>(triangle_count(output)), minimum);
  EXPECT_LE(static_cast<double>(triangle_count(output)), 2.0 * std::sqrt(3.0) * minimum);
}

TEST(Subdivision, LeavesShortEdgesAlone) {
  const Mesh input = closed_box({0, 0, 0}, {0.1f, 0.1f, 0.1f});
  const Mesh output = subdivide_long_edges(input, {.max_edge_m = 0.2});
  EXPECT_EQ(output.indices, input.indices);
  EXPECT_EQ(output.positions, input.positions);
}

TEST(Subdivision, RefusesABoundThatWouldExhaustMemory) {
  EXPECT_THAT([] { subdivide_long_edges(closed_box({0, 0, 0}, {1, 1, 1}), {.max_edge_m = 1e-4, .max_triangles = 100000}); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr("would exceed 100000 triangles")));
  EXPECT_THROW(subdivide_long_edges(closed_box({0, 0, 0}, {1, 1, 1}), {.max_edge_m = 0.0}), Error);
}

// A radial barrel lens, u = f x (1 + k r^2) + c with r^2 = x^2 + y^2 of the normalized
// point, seeing up to r = 1 (45 deg off axis): strong enough to bend lines by pixels.
PixelProjection barrel_lens(double k) {
  return [k](const Eigen::Vector3d& p) -> std::optional<Eigen::Vector2d> {
    if (p.z() <= 0.0) return std::nullopt;
    const Eigen::Vector2d xy = p.head<2>() / p.z();
    const double r2 = xy.squaredNorm();
    if (r2 > 1.0) return std::nullopt;
    return Eigen::Vector2d(256.0, 256.0) + 250.0 * (1.0 + k * r2) * xy;
  };
}

// An edge with other than two triangles, or whose two triangles' normals differ by more
// than 1 deg, welded by position as the renderer sees the surface.
std::vector<double> crease_edge_lengths(const Mesh& mesh) {
  std::map<std::pair<std::array<float, 3>, std::array<float, 3>>, std::vector<Eigen::Vector3d>> normals;
  const auto key = [](const Eigen::Vector3f& p) { return std::array<float, 3>{p.x(), p.y(), p.z()}; };
  for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
    const Eigen::Vector3d a = mesh.positions[mesh.indices[t]].cast<double>();
    const Eigen::Vector3d n = (mesh.positions[mesh.indices[t + 1]].cast<double>() - a)
                                  .cross(mesh.positions[mesh.indices[t + 2]].cast<double>() - a)
                                  .normalized();
    for (int c = 0; c < 3; ++c) {
      auto p = key(mesh.positions[mesh.indices[t + c]]);
      auto q = key(mesh.positions[mesh.indices[t + (c + 1) % 3]]);
      if (q < p) std::swap(p, q);
      normals[{p, q}].push_back(n);
    }
  }
  std::vector<double> lengths;
  for (const auto& [edge, sides] : normals) {
    if (sides.size() == 2 && sides[0].dot(sides[1]) >= std::cos(std::numbers::pi / 180.0)) continue;
    lengths.push_back((Eigen::Vector3f(edge.first.data()) - Eigen::Vector3f(edge.second.data())).cast<double>().norm());
  }
  return lengths;
}

double longest(const std::vector<double>& lengths) { return *std::max_element(lengths.begin(), lengths.end()); }

// The side wall of a cylinder (radius 0.5 m, 1 m long) with `sides` flat facets, open at
// both ends.
Mesh faceted_tube(int sides) {
  Mesh tube;
  tube.name = "tube";
  for (int i = 0; i < sides; ++i) {
    const double angle = 2.0 * std::numbers::pi * i / sides;
    const float x = float(0.5 * std::cos(angle)), y = float(0.5 * std::sin(angle));
    tube.positions.emplace_back(x, y, 0.0f);
    tube.positions.emplace_back(x, y, 1.0f);
  }
  for (int i = 0; i < sides; ++i) {
    const auto a = std::uint32_t(2 * i), b = std::uint32_t(2 * ((i + 1) % sides));
    tube.indices.insert(tube.indices.end(), {a, b, b + 1, a, b + 1, a + 1});
  }
  compute_normals(tube);
  return tube;
}

TEST(CreaseSubdivision, SagittaThroughABarrelLensIsFocalTimesKTimesHeightTimesHalfLengthSquared) {
  // The line y = y0, x in [-a, a] at z = 1 images to v = f y0 (1 + k (x^2 + y0^2)): its
  // chord lies at the ends' v, its middle f k y0 a^2 pixels away.
  const double k = 0.2, y0 = 0.3, a = 0.25;
  const std::optional<double> sagitta = projected_sagitta_px(barrel_lens(k), {-a, y0, 1.0}, {a, y0, 1.0});
  ASSERT_TRUE(sagitta.has_value());
  EXPECT_NEAR(*sagitta, 250.0 * k * y0 * a * a, 1e-9);
  EXPECT_NEAR(*projected_sagitta_px(barrel_lens(k), {-a, 0.0, 1.0}, {a, 0.0, 1.0}), 0.0, 1e-12)
      << "a line through the centre of a radial lens stays straight";
  EXPECT_FALSE(projected_sagitta_px(barrel_lens(k), {0.0, 0.0, 1.0}, {2.0, 0.0, 1.0}).has_value())
      << "the segment leaves the view";
}

TEST(CreaseSubdivision, APinholeKeepsLinesStraightSoOnlyTheNearestDistanceBoundsTheLength) {
  EXPECT_EQ(max_crease_edge_for_sagitta(barrel_lens(0.0), 0.5, 0.5), 0.5);
}

TEST(CreaseSubdivision, AllowedLengthGrowsInProportionToTheNearestDistance) {
  const double near_m = max_crease_edge_for_sagitta(barrel_lens(0.2), 0.5, 0.5);
  const double far_m = max_crease_edge_for_sagitta(barrel_lens(0.2), 1.0, 0.5);
  EXPECT_LT(near_m, 0.1);
  EXPECT_NEAR(far_m / near_m, 2.0, 0.04);  // both searches stop within 1 %
}

TEST(CreaseSubdivision, SegmentsOfTheDerivedLengthBendAtMostTheBoundAnywhereInTheVolume) {
  const PixelProjection lens = barrel_lens(0.2);
  const double nearest_m = 0.5, bound_px = 0.5;
  const double length_m = max_crease_edge_for_sagitta(lens, nearest_m, bound_px);
  std::mt19937 random(7);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> range(nearest_m, 3.0 * nearest_m);
  double worst_px = 0.0, worst_longer_px = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const Eigen::Vector3d middle = range(random) * Eigen::Vector3d(normal(random), normal(random), 2.0).normalized();
    const Eigen::Vector3d along = Eigen::Vector3d(normal(random), normal(random), normal(random)).normalized();
    const auto sagitta = projected_sagitta_px(lens, middle - 0.5 * length_m * along, middle + 0.5 * length_m * along);
    const auto longer = projected_sagitta_px(lens, middle - 0.75 * length_m * along, middle + 0.75 * length_m * along);
    if (sagitta) worst_px = std::max(worst_px, *sagitta);
    if (longer) worst_longer_px = std::max(worst_longer_px, *longer);
  }
  EXPECT_LE(worst_px, bound_px);
  EXPECT_GT(worst_longer_px, bound_px) << "the bound is tight: half as long again bends more";
}

// A flat 1 m square of 10 x 10 cells, two triangles each, all vertices shared.
Mesh flat_grid() {
  Mesh grid;
  grid.name = "grid";
  for (int j = 0; j <= 10; ++j) {
    for (int i = 0; i <= 10; ++i) grid.positions.emplace_back(0.1f * float(i), 0.1f * float(j), 0.0f);
  }
  for (int j = 0; j < 10; ++j) {
    for (int i = 0; i < 10; ++i) {
      const auto a = std::uint32_t(j * 11 + i);
      grid.indices.insert(grid.indices.end(), {a, a + 1, a + 12, a, a + 12, a + 11});
    }
  }
  compute_normals(grid);
  return grid;
}

// The corner positions of each triangle, rotated to start at the smallest.
std::set<std::array<std::array<float, 3>, 3>> triangle_corners(const Mesh& mesh) {
  std::set<std::array<std::array<float, 3>, 3>> corners;
  for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
    std::array<std::array<float, 3>, 3> c;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f& p = mesh.positions[mesh.indices[t + std::size_t(k)]];
      c[std::size_t(k)] = {p.x(), p.y(), p.z()};
    }
    std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
    corners.insert(c);
  }
  return corners;
}

TEST(CreaseSubdivision, SplitsTheOutlineOfAPlaneAndLeavesItsInteriorAlone) {
  const Mesh input = flat_grid();
  const Mesh output = subdivide_creases(input, {.max_crease_edge_m = 0.05});
  EXPECT_LE(longest(crease_edge_lengths(output)), 0.05);
  EXPECT_NEAR(surface_area(output), 1.0, 1e-6);
  // The 8 x 8 inner cells do not touch the outline: their 128 triangles are kept whole.
  const auto kept = triangle_corners(output);
  std::size_t inner_kept = 0;
  for (const auto& triangle : triangle_corners(input)) {
    const bool inner = std::all_of(triangle.begin(), triangle.end(), [](const std::array<float, 3>& p) {
      return p[0] > 0.05f && p[0] < 0.95f && p[1] > 0.05f && p[1] < 0.95f;
    });
    inner_kept += inner && kept.contains(triangle);
  }
  EXPECT_EQ(inner_kept, 128u);
}

TEST(CreaseSubdivision, SplitsTheInteriorOfAThinStripWithItsCreasesSoThatNoSliverCanFold) {
  // A 1 m x 1 cm strip of two triangles: splitting only its long sides would leave fans
  // with 1 m interior edges, which a lens bends across the strip; their neighbours'
  // longest-edge propagation keeps every edge near the crease length instead.
  Mesh strip;
  strip.name = "strip";
  strip.positions = {{0, 0, 0}, {1, 0, 0}, {1, 0.01f, 0}, {0, 0.01f, 0}};
  strip.indices = {0, 1, 2, 0, 2, 3};
  compute_normals(strip);
  const Mesh output = subdivide_creases(strip, {.max_crease_edge_m = 0.1});
  EXPECT_LE(longest(crease_edge_lengths(output)), 0.1);
  EXPECT_LE(longest_edge(output), 0.13);
}

TEST(CreaseSubdivision, BoundsCreasesOfAClosedBoxWithFarFewerTrianglesThanEveryEdge) {
  const Mesh input = closed_box({0, 0, 0}, {1.33f, 0.4f, 0.7f});
  const Mesh creases = subdivide_creases(input, {.max_crease_edge_m = 0.05});
  const Mesh every_edge = subdivide_long_edges(input, {.max_edge_m = 0.05});
  EXPECT_LE(longest(crease_edge_lengths(creases)), 0.05);
  EXPECT_GT(longest(crease_edge_lengths(creases)), 0.025);  // nothing split that did not need it
  EXPECT_GT(longest_edge(creases), 0.1) << "edges inside the faces grow towards the faces' middles";
  EXPECT_LT(3 * triangle_count(creases), triangle_count(every_edge));  // measured: 1952 and 7616
}

TEST(CreaseSubdivision, PreservesAreaBoundingBoxAndPlanes) {
  const Mesh input = closed_box({-0.5f, 0, 0.1f}, {0.83f, 0.4f, 0.8f});
  const Mesh output = subdivide_creases(input, {.max_crease_edge_m = 0.03});
  EXPECT_NEAR(surface_area(output), surface_area(input), 1e-6 * surface_area(input));
  EXPECT_TRUE(bounding_box(output).isApprox(bounding_box(input)));
  for (const Eigen::Vector3f& p : output.positions) {
    const bool on_face = p.x() == -0.5f || p.x() == 0.83f || p.y() == 0.0f || p.y() == 0.4f ||
                         p.z() == 0.1f || p.z() == 0.8f;
    EXPECT_TRUE(on_face) << p.transpose();
  }
}

TEST(CreaseSubdivision, KeepsAClosedManifoldClosedWithoutCracks) {
  const Mesh output = subdivide_creases(closed_box({0, 0, 0}, {1, 0.5f, 0.3f}), {.max_crease_edge_m = 0.07});
  const auto uses = edge_uses(output);
  for (const auto& [edge, count] : uses) ASSERT_EQ(count, 2) << "an open or non-manifold edge";
  const long vertices = static_cast<long>(output.positions.size());
  const long edges = static_cast<long>(uses.size());
  const long faces = static_cast<long>(triangle_count(output));
  EXPECT_EQ(vertices - edges + faces, 2);
}

TEST(CreaseSubdivision, SplitsSeamEdgesTheSameWayOnBothSidesAndInterpolatesUvs) {
  const Mesh output = subdivide_creases(box_with_seams({1, 0.5f, 0.3f}), {.max_crease_edge_m = 0.07});
  for (const auto& [edge, count] : edge_uses(output)) ASSERT_EQ(count, 2) << "a crack along a seam";
  EXPECT_LE(longest(crease_edge_lengths(output)), 0.07);
  ASSERT_EQ(output.uvs.size(), output.positions.size());
  for (std::size_t v = 0; v < output.positions.size(); ++v) {
    EXPECT_NEAR(output.uvs[v].x(), output.positions[v].x(), 1e-6f);
    EXPECT_NEAR(output.uvs[v].y(), output.positions[v].y(), 1e-6f);
  }
}

TEST(CreaseSubdivision, TheDihedralAngleDecidesWhatIsACrease) {
  // Facets of a 400-sided tube meet at 0.9 deg, of a 200-sided one at 1.8 deg; the rims'
  // boundary edges (8 and 16 mm) are short already.
  const Mesh smooth = faceted_tube(400);
  EXPECT_EQ(subdivide_creases(smooth, {.max_crease_edge_m = 0.1}).indices, smooth.indices);
  const Mesh faceted = faceted_tube(200);
  const Mesh split = subdivide_creases(faceted, {.max_crease_edge_m = 0.1});
  EXPECT_GT(triangle_count(split), 10 * triangle_count(faceted));
  EXPECT_LE(longest(crease_edge_lengths(split)), 0.1);
  const CreaseSubdivisionOptions finer{.max_crease_edge_m = 0.1, .crease_angle_rad = 0.5 * std::numbers::pi / 180.0};
  EXPECT_GT(triangle_count(subdivide_creases(smooth, finer)), 10 * triangle_count(smooth));
}

TEST(CreaseSubdivision, RejectsBadOptionsAndCamerasThatSeeNothing) {
  const Mesh box = closed_box({0, 0, 0}, {1, 1, 1});
  EXPECT_THROW(subdivide_creases(box, {.max_crease_edge_m = 0.0}), Error);
  EXPECT_THROW(subdivide_creases(box, {.max_crease_edge_m = 0.1, .crease_angle_rad = -0.1}), Error);
  EXPECT_THAT([&] { subdivide_creases(box, {.max_crease_edge_m = 1e-5, .max_triangles = 1000}); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr("would exceed 1000 triangles")));
  EXPECT_THROW(max_crease_edge_for_sagitta(barrel_lens(0.2), 0.0, 0.5), Error);
  EXPECT_THROW(max_crease_edge_for_sagitta(barrel_lens(0.2), 0.5, -1.0), Error);
  const PixelProjection blind = [](const Eigen::Vector3d&) -> std::optional<Eigen::Vector2d> { return std::nullopt; };
  EXPECT_THAT([&] { max_crease_edge_for_sagitta(blind, 0.5, 0.5); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr("projects into its view")));
}

}  // namespace
}  // namespace vkloco::mesh
