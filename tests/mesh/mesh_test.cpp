#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mesh/mesh_test_support.hpp"
#include "vkloco/error.hpp"
#include "vkloco/mesh/mesh.hpp"

namespace vkloco::mesh {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using testing::closed_box;

TEST(Mesh, CountsTrianglesAndBoundsAllMeshesOfAModel) {
  Model model;
  model.meshes.push_back(closed_box({0, 0, 0}, {1, 1, 1}));
  model.meshes.push_back(closed_box({-2, 0.5f, 0}, {-1, 3, 0.5f}));
  EXPECT_EQ(triangle_count(model), 24u);
  const Eigen::AlignedBox3f box = bounding_box(model);
  EXPECT_EQ(box.min(), Eigen::Vector3f(-2, 0, 0));
  EXPECT_EQ(box.max(), Eigen::Vector3f(1, 3, 1));
}

TEST(Mesh, MergeKeepsEveryTriangleWithOffsetIndices) {
  Model model;
  model.meshes.push_back(closed_box({0, 0, 0}, {1, 1, 1}));
  model.meshes.push_back(closed_box({2, 0, 0}, {3, 1, 1}));
  model.meshes[1].uvs.assign(8, Eigen::Vector2f::Zero());
  const Mesh merged = merge_meshes(model);
  EXPECT_EQ(triangle_count(merged), 24u);
  EXPECT_EQ(merged.positions.size(), 16u);
  EXPECT_TRUE(merged.uvs.empty());
  EXPECT_EQ(merged.positions[merged.indices[12 * 3]], model.meshes[1].positions[model.meshes[1].indices[0]]);
  EXPECT_NO_THROW(check_mesh(merged, "merged"));
}

TEST(Mesh, ComputedNormalsAreAreaWeighted) {
  // Vertex 0 is shared by a large triangle facing +z and a small one facing +x.
  Mesh mesh;
  mesh.positions = {{0, 0, 0}, {4, 0, 0}, {0, 4, 0}, {0, 0, -1}, {0, 1, 0}};
  mesh.indices = {0, 1, 2, 0, 3, 4};
  compute_normals(mesh);
  const Eigen::Vector3f expected = Eigen::Vector3f(0.5f, 0, 8).normalized();
  EXPECT_TRUE(mesh.normals[0].isApprox(expected, 1e-6f)) << mesh.normals[0].transpose();
  EXPECT_TRUE(mesh.normals[1].isApprox(Eigen::Vector3f::UnitZ()));
}

TEST(Mesh, MirroringTransformKeepsTrianglesFacingOutwards) {
  Mesh box = closed_box({0, 0, 0}, {1, 1, 1});
  Eigen::Affine3d mirror = Eigen::Affine3d::Identity();
  mirror.linear().diagonal() << -1.0, 1.0, 1.0;
  apply_transform(box, mirror);
  Mesh recomputed = box;
  compute_normals(recomputed);
  for (std::size_t v = 0; v < box.positions.size(); ++v) {
    EXPECT_GT(box.normals[v].dot(recomputed.normals[v]), 0.99f) << "vertex " << v;
  }
}

TEST(Mesh, CheckNamesTheSourceAndTheProblem) {
  Mesh mesh = closed_box({0, 0, 0}, {1, 1, 1});
  mesh.indices[5] = 8;
  EXPECT_THAT([&] { check_mesh(mesh, "box.ply"); },
              ::testing::ThrowsMessage<Error>(AllOf(HasSubstr("box.ply"), HasSubstr("index 8"),
                                                    HasSubstr("out of range"))));
  mesh = closed_box({0, 0, 0}, {1, 1, 1});
  mesh.positions[3].y() = std::numeric_limits<float>::infinity();
  EXPECT_THAT([&] { check_mesh(mesh, "box.ply"); },
              ::testing::ThrowsMessage<Error>(AllOf(HasSubstr("box.ply"), HasSubstr("NaN or inf position"),
                                                    HasSubstr("vertex 3"))));
  mesh = closed_box({0, 0, 0}, {1, 1, 1});
  mesh.uvs.resize(3);
  EXPECT_THAT([&] { check_mesh(mesh, "box.ply"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("3 UVs for 8 positions")));
}

}  // namespace
}  // namespace vkloco::mesh
