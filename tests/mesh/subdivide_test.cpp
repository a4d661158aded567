#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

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

}  // namespace
}  // namespace vkloco::mesh
