#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "mesh/mesh_test_support.hpp"
#include "vkloco/error.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/mesh/write_gltf.hpp"

namespace vkloco::mesh {
namespace {

using ::testing::HasSubstr;
using testing::closed_box;
using testing::ScratchFolder;

std::shared_ptr<const Texture> checker_texture() {
  auto texture = std::make_shared<Texture>();
  texture->width = 4;
  texture->height = 3;
  for (int i = 0; i < 12; ++i) {
    const std::uint8_t value = (i % 2 == 0) ? 255 : 0;
    texture->rgba.insert(texture->rgba.end(), {value, static_cast<std::uint8_t>(i * 20), 7, 255});
  }
  return texture;
}

// Two meshes: a box with a checker texture, and a larger box, coloured.
Model two_box_model() {
  Model model;
  model.meshes.push_back(closed_box({0, 0, 0}, {0.4f, 0.3f, 0.2f}));
  model.meshes[0].name = "textured";
  model.meshes[0].uvs = {{0, 0}, {1, 0}, {0, 1}, {1, 1}, {0, 0}, {1, 0}, {0, 1}, {1, 1}};
  model.meshes[0].material.texture = checker_texture();
  model.meshes.push_back(closed_box({-0.66f, -0.2f, -0.66f}, {0.66f, 0.2f, 0.66f}));
  model.meshes[1].name = "coloured";
  model.meshes[1].material.base_color = {0.1f, 0.2f, 0.3f, 1.0f};
  return model;
}

void expect_same_model(const Model& written, const Model& read) {
  ASSERT_EQ(read.meshes.size(), written.meshes.size());
  for (std::size_t m = 0; m < written.meshes.size(); ++m) {
    const Mesh& a = written.meshes[m];
    const Mesh& b = read.meshes[m];
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.positions, a.positions);
    EXPECT_EQ(b.normals, a.normals);
    EXPECT_EQ(b.uvs, a.uvs);
    EXPECT_EQ(b.indices, a.indices);
    EXPECT_EQ(b.material.base_color, a.material.base_color);
    ASSERT_EQ(b.material.texture == nullptr, a.material.texture == nullptr);
    if (a.material.texture) {
      EXPECT_EQ(b.material.texture->rgba, a.material.texture->rgba);
    }
  }
}

class GltfRoundTrip : public ::testing::TestWithParam<const char*> {};

TEST_P(GltfRoundTrip, ReadsBackExactlyWhatWasWritten) {
  ScratchFolder folder;
  const Model model = two_box_model();
  const std::filesystem::path path = folder.path() / GetParam();
  write_gltf(model, path);
  expect_same_model(model, load_model(path));
}

INSTANTIATE_TEST_SUITE_P(GltfAndGlb, GltfRoundTrip, ::testing::Values("model.gltf", "model.glb"));

// The distance from p to the nearest position of `mesh`.
float nearest_distance(const Mesh& mesh, const Eigen::Vector3f& p) {
  float best = std::numeric_limits<float>::infinity();
  for (const Eigen::Vector3f& q : mesh.positions) best = std::min(best, (q - p).norm());
  return best;
}

TEST(GltfWriter, DracoRoundTripKeepsPositionsWithinTheTolerance) {
  ScratchFolder folder;
  Model model = two_box_model();
  // Off-grid positions, so that quantization has something to round.
  for (Mesh& mesh : model.meshes) {
    for (Eigen::Vector3f& p : mesh.positions) p += Eigen::Vector3f(0.012345f, -0.0031f, 0.00071f);
  }
  const std::filesystem::path path = folder.path() / "model_draco.glb";
  write_gltf(model, path, {.draco = true, .draco_position_tolerance_m = 1e-4});
  const Model read = load_model(path);
  ASSERT_EQ(read.meshes.size(), model.meshes.size());
  for (std::size_t m = 0; m < model.meshes.size(); ++m) {
    const Mesh& original = model.meshes[m];
    const Mesh& decoded = read.meshes[m];
    EXPECT_EQ(triangle_count(decoded), triangle_count(original));
    for (const Eigen::Vector3f& p : original.positions) EXPECT_LE(nearest_distance(decoded, p), 1e-4f);
    for (const Eigen::Vector3f& p : decoded.positions) EXPECT_LE(nearest_distance(original, p), 1e-4f);
    EXPECT_EQ(decoded.uvs.empty(), original.uvs.empty());
    EXPECT_NEAR(testing::surface_area(decoded), testing::surface_area(original), 1e-3);
  }
  EXPECT_EQ(read.meshes[0].material.texture->rgba, model.meshes[0].material.texture->rgba);
}

TEST(GltfWriter, SameModelGivesTheSameBytes) {
  ScratchFolder folder;
  const auto bytes_of = [](const std::filesystem::path& path) {
    std::ifstream stream(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>());
  };
  write_gltf(two_box_model(), folder.path() / "a.glb", {.draco = true});
  write_gltf(two_box_model(), folder.path() / "b.glb", {.draco = true});
  EXPECT_EQ(bytes_of(folder.path() / "a.glb"), bytes_of(folder.path() / "b.glb"));
}

TEST(GltfWriter, ReplacesAnExistingFileAndLeavesNoTemporaryBehind) {
  ScratchFolder folder;
  const std::filesystem::path path = folder.path() / "model.glb";
  std::ofstream(path) << "old content";
  write_gltf(two_box_model(), path);
  EXPECT_EQ(triangle_count(load_model(path)), 24u);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(folder.path()), std::filesystem::directory_iterator()), 1);
}

TEST(GltfWriter, RefusesUnknownExtensionsMissingFoldersAndEmptyModels) {
  ScratchFolder folder;
  EXPECT_THAT([&] { write_gltf(two_box_model(), folder.path() / "model.obj"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("expected .gltf or .glb")));
  EXPECT_THAT([&] { write_gltf(two_box_model(), folder.path() / "missing" / "model.glb"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("missing/model.glb")));
  EXPECT_THAT([&] { write_gltf(Model{}, folder.path() / "model.glb"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("no triangles")));
}

}  // namespace
}  // namespace vkloco::mesh
