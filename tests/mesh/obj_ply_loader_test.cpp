#include <gtest/gtest.h>

#include "mesh/mesh_test_support.hpp"
#include "vkloco/mesh/load_model.hpp"

namespace vkloco::mesh {
namespace {

using testing::mesh_data;
using testing::surface_area;

TEST(ObjLoader, ReadsQuadsAsFansOneMeshPerMaterialWithKdColours) {
  const Model model = load_model(mesh_data("cube.obj"));
  ASSERT_EQ(model.meshes.size(), 2u);
  EXPECT_EQ(model.meshes[0].name, "red");
  EXPECT_EQ(model.meshes[0].material.base_color, Eigen::Vector4f(1, 0, 0, 1));
  EXPECT_EQ(model.meshes[1].material.base_color, Eigen::Vector4f(0, 0, 1, 1));
  EXPECT_EQ(triangle_count(model.meshes[0]), 4u);
  EXPECT_EQ(triangle_count(model.meshes[1]), 8u);
  EXPECT_NEAR(surface_area(merge_meshes(model)), 6.0, 1e-9);
  EXPECT_EQ(bounding_box(model).min(), Eigen::Vector3f(0, 0, 0));
  EXPECT_EQ(bounding_box(model).max(), Eigen::Vector3f(1, 1, 1));
}

TEST(ObjLoader, ResolvesNegativeIndicesAndKeepsFileNormalsAndFlippedUvs) {
  const Model model = load_model(mesh_data("cube.obj"));
  const Mesh& red = model.meshes[0];
  // The top face (z = 1) is written with negative indices and normal -5 = (0, 0, 1).
  int top_vertices = 0;
  for (std::size_t v = 0; v < red.positions.size(); ++v) {
    if (red.positions[v].z() == 1.0f) {
      ++top_vertices;
      EXPECT_EQ(red.normals[v], Eigen::Vector3f(0, 0, 1));
    } else {
      EXPECT_EQ(red.normals[v], Eigen::Vector3f(0, 0, -1));
    }
  }
  EXPECT_EQ(top_vertices, 4);
  ASSERT_EQ(red.uvs.size(), red.positions.size());
  // The first corner uses "vt 0 0": OBJ's bottom-left is v = 1 in glTF's convention.
  EXPECT_EQ(red.uvs[0], Eigen::Vector2f(0, 1));
}

TEST(ObjLoader, TriangulatesPolygonsAndComputesMissingNormals) {
  const Model model = load_model(mesh_data("pentagon_no_normals.obj"));
  ASSERT_EQ(model.meshes.size(), 1u);
  const Mesh& pentagon = model.meshes[0];
  EXPECT_EQ(triangle_count(pentagon), 3u);
  EXPECT_TRUE(pentagon.uvs.empty());
  // Shoelace area of (0,0) (2,0) (3,1) (1,2) (-1,1).
  EXPECT_NEAR(surface_area(pentagon), 5.0, 1e-6);
  for (const Eigen::Vector3f& n : pentagon.normals) EXPECT_TRUE(n.isApprox(Eigen::Vector3f::UnitZ()));
}

class PlyLoader : public ::testing::TestWithParam<const char*> {};

TEST_P(PlyLoader, ReadsTheTetrahedronWithTextureCoordinatesAndSkipsOtherProperties) {
  const Model model = load_model(mesh_data(GetParam()));
  ASSERT_EQ(model.meshes.size(), 1u);
  const Mesh& tetra = model.meshes[0];
  ASSERT_EQ(tetra.positions.size(), 4u);
  EXPECT_EQ(tetra.positions[3], Eigen::Vector3f(0, 0, 1));
  EXPECT_EQ(triangle_count(tetra), 4u);
  EXPECT_NEAR(surface_area(tetra), 1.5 + std::sqrt(3.0) / 2.0, 1e-6);
  ASSERT_EQ(tetra.uvs.size(), 4u);
  EXPECT_EQ(tetra.uvs[1], Eigen::Vector2f(1, 1));  // s = 1, t = 0 -> v = 1 (top row = 0)
  // Computed normals of the corner at (1, 0, 0) point out of the tetrahedron.
  EXPECT_GT(tetra.normals[1].x(), 0.0f);
}

INSTANTIATE_TEST_SUITE_P(AsciiLittleAndBigEndian, PlyLoader,
                         ::testing::Values("tetra_ascii.ply", "tetra_le.ply", "tetra_be.ply"));

TEST(PlyLoaderPolygons, ReadsNormalsAndFansAQuadWithUshortIndices) {
  const Model model = load_model(mesh_data("quad_normals_ascii.ply"));
  const Mesh& quad = model.meshes.at(0);
  EXPECT_EQ(triangle_count(quad), 2u);
  EXPECT_NEAR(surface_area(quad), 1.0, 1e-9);
  for (const Eigen::Vector3f& n : quad.normals) EXPECT_EQ(n, Eigen::Vector3f(0, 0, 1));
}

}  // namespace
}  // namespace vkloco::mesh
