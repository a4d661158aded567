#include <gtest/gtest.h>

#include "mesh/mesh_test_support.hpp"
#include "vkloco/mesh/load_model.hpp"

namespace vkloco::mesh {
namespace {

using testing::mesh_data;

// tests/data/meshes/make_test_meshes.py, hierarchy(): a unit square in a mesh with two
// primitives, once under translate(10, 0, 0) * rotate_z(90 deg) * scale(2) and once under
// a matrix that translates by (0, 0, 5).
TEST(GltfLoader, AppliesNodeTransformsDownTheHierarchy) {
  const Model model = load_model(mesh_data("hierarchy.gltf"));
  ASSERT_EQ(model.meshes.size(), 4u);
  const Mesh& rotated = model.meshes[0];
  ASSERT_EQ(rotated.positions.size(), 4u);
  // (1, 0, 0) -> scale 2 -> rotate to (0, 2, 0) -> translate to (10, 2, 0)
  EXPECT_TRUE(rotated.positions[1].isApprox(Eigen::Vector3f(10, 2, 0), 1e-6f)) << rotated.positions[1].transpose();
  EXPECT_TRUE(rotated.positions[2].isApprox(Eigen::Vector3f(8, 2, 0), 1e-6f)) << rotated.positions[2].transpose();
  const Mesh& lifted = model.meshes[2];
  EXPECT_TRUE(lifted.positions[2].isApprox(Eigen::Vector3f(1, 1, 5)));
  EXPECT_EQ(bounding_box(model).max(), Eigen::Vector3f(10, 2, 5));
}

TEST(GltfLoader, ReadsIndexedAndNonIndexedPrimitivesWithTheirMaterials) {
  const Model model = load_model(mesh_data("hierarchy.gltf"));
  ASSERT_EQ(model.meshes.size(), 4u);
  EXPECT_EQ(model.meshes[0].name, "square");
  EXPECT_EQ(triangle_count(model.meshes[0]), 2u);
  EXPECT_EQ(triangle_count(model.meshes[1]), 1u);
  EXPECT_EQ(model.meshes[0].material.base_color, Eigen::Vector4f(1, 0, 0, 1));
  EXPECT_EQ(model.meshes[1].material.base_color, Eigen::Vector4f(0, 1, 0, 0.5f));
}

TEST(GltfLoader, ComputesNormalsWhenTheFileHasNone) {
  const Model model = load_model(mesh_data("hierarchy.gltf"));
  for (const Mesh& mesh : model.meshes) {
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
    for (const Eigen::Vector3f& n : mesh.normals) EXPECT_TRUE(n.isApprox(Eigen::Vector3f::UnitZ(), 1e-6f));
  }
}

TEST(GltfLoader, ReadsGlbWithNormalsUvsByteIndicesAndAnEmbeddedPngTexture) {
  const Model model = load_model(mesh_data("textured_square.glb"));
  ASSERT_EQ(model.meshes.size(), 1u);
  const Mesh& mesh = model.meshes[0];
  EXPECT_EQ(triangle_count(mesh), 2u);
  ASSERT_EQ(mesh.uvs.size(), 4u);
  EXPECT_EQ(mesh.uvs[1], Eigen::Vector2f(1, 1));
  ASSERT_NE(mesh.material.texture, nullptr);
  const Texture& texture = *mesh.material.texture;
  ASSERT_EQ(texture.width, 2);
  ASSERT_EQ(texture.height, 2);
  // make_test_meshes.py, png_2x2(): red, green / blue, white, opaque.
  const std::vector<std::uint8_t> expected = {255, 0, 0, 255, 0, 255, 0, 255,
                                              0, 0, 255, 255, 255, 255, 255, 255};
  EXPECT_EQ(texture.rgba, expected);
}

TEST(GltfLoader, ConvertsTriangleStripsAndFansKeepingTheWinding) {
  const Model model = load_model(mesh_data("strip_and_fan.gltf"));
  ASSERT_EQ(model.meshes.size(), 2u);
  for (const Mesh& mesh : model.meshes) {
    ASSERT_EQ(triangle_count(mesh), 2u);
    for (std::size_t t = 0; t < 6; t += 3) {
      const Eigen::Vector3f a = mesh.positions[mesh.indices[t]];
      const Eigen::Vector3f n = (mesh.positions[mesh.indices[t + 1]] - a).cross(mesh.positions[mesh.indices[t + 2]] - a);
      EXPECT_GT(n.z(), 0.0f) << "triangle " << t / 3 << " of " << mesh.name << " faces away";
    }
  }
}

TEST(GltfLoader, ExtensionIsCaseInsensitive) {
  testing::ScratchFolder folder;
  std::filesystem::copy_file(mesh_data("textured_square.glb"), folder.path() / "SQUARE.GLB");
  EXPECT_EQ(triangle_count(load_model(folder.path() / "SQUARE.GLB")), 2u);
}

}  // namespace
}  // namespace vkloco::mesh
