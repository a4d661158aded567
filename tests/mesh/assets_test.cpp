#include <gtest/gtest.h>

#include <filesystem>

#include "vkloco/mesh/load_model.hpp"

// The committed CAD models (assets/models, made by vkloco-make-assets) against the
// dimensions that assets/models/README.md documents.
namespace vkloco::mesh {
namespace {

constexpr float kMillimetre = 1e-3f;

std::filesystem::path asset(const std::string& name) {
  return std::filesystem::path(VKLOCO_ASSETS_DIR) / "models" / name;
}

const Mesh& mesh_named(const Model& model, const std::string& name) {
  for (const Mesh& mesh : model.meshes) {
    if (mesh.name == name) return mesh;
  }
  throw std::runtime_error("no mesh " + name);
}

void expect_box(const Eigen::AlignedBox3f& box, const Eigen::Vector3f& min, const Eigen::Vector3f& max, float tolerance) {
  EXPECT_LE((box.min() - min).cwiseAbs().maxCoeff(), tolerance)
      << "min " << box.min().transpose() << ", expected " << min.transpose();
  EXPECT_LE((box.max() - max).cwiseAbs().maxCoeff(), tolerance)
      << "max " << box.max().transpose() << ", expected " << max.transpose();
}

TEST(Assets, BobbinIs133cmAcrossAnd40cmBetweenTheRimsOuterFaces) {
  const Model bobbin = load_model(asset("bobbin.glb"));
  // Paper, Sec. V: 133 cm diameter, 40 cm thick; the axle sticks out 3 cm on each side.
  expect_box(bounding_box(mesh_named(bobbin, "rims")), {-0.665f, -0.20f, -0.665f}, {0.665f, 0.20f, 0.665f}, kMillimetre);
  expect_box(bounding_box(bobbin), {-0.665f, -0.23f, -0.665f}, {0.665f, 0.23f, 0.665f}, kMillimetre);
  EXPECT_EQ(triangle_count(mesh_named(bobbin, "spokes")) % 16, 0u) << "8 spokes on each of two rims";
}

TEST(Assets, DracoBobbinMatchesThePlainOneWithinATenthOfAMillimetre) {
  const Model plain = load_model(asset("bobbin.glb"));
  const Model draco = load_model(asset("bobbin_draco.glb"));
  ASSERT_EQ(draco.meshes.size(), plain.meshes.size());
  EXPECT_EQ(triangle_count(draco), triangle_count(plain));
  expect_box(bounding_box(draco), bounding_box(plain).min(), bounding_box(plain).max(), 1e-4f);
  EXPECT_LT(std::filesystem::file_size(asset("bobbin_draco.glb")) * 4, std::filesystem::file_size(asset("bobbin.glb")));
}

TEST(Assets, WheelbarrowIs170By68By66cm) {
  // Paper, Sec. V: 170 x 68 x 66 cm, standing on the floor.
  expect_box(bounding_box(load_model(asset("wheelbarrow.glb"))), {-0.85f, -0.34f, 0.0f}, {0.85f, 0.34f, 0.66f}, 2 * kMillimetre);
}

TEST(Assets, UnwinderSlotLeaves50cmBetweenItsSideFrames) {
  const Model unwinder = load_model(asset("unwinder.glb"));
  const Mesh& frame = mesh_named(unwinder, "frame");
  int in_slot_length = 0;
  for (const Eigen::Vector3f& p : frame.positions) {
    if (p.x() > -0.899f && p.x() <= 0.5f) {
      ++in_slot_length;
      EXPECT_GE(std::abs(p.y()), 0.25f - kMillimetre) << p.transpose();
    }
  }
  EXPECT_GT(in_slot_length, 0);
}

TEST(Assets, FuselageIsAnOpenEndedShellTallEnoughToWalkInto) {
  const Model fuselage = load_model(asset("fuselage.glb"));
  expect_box(bounding_box(fuselage), {0.0f, -2.05f, -0.04f}, {8.05f, 2.05f, 2.05f}, kMillimetre);
  // Nothing but the entrance frame stands in the open end's doorway.
  for (const Mesh& mesh : fuselage.meshes) {
    for (const Eigen::Vector3f& p : mesh.positions) {
      if (p.x() < 0.05f && p.z() > 0.0f) {
        EXPECT_GT(std::hypot(p.y(), p.z()), 1.8f - kMillimetre) << mesh.name;
      }
    }
  }
}

TEST(Assets, BlocksAreFiveBoxesOnA30By24cmPlate) {
  const Model blocks = load_model(asset("blocks.glb"));
  expect_box(bounding_box(mesh_named(blocks, "plate")), {-0.15f, -0.12f, 0.0f}, {0.15f, 0.12f, 0.02f}, 1e-6f);
  expect_box(bounding_box(blocks), {-0.15f, -0.12f, 0.0f}, {0.15f, 0.12f, 0.16f}, 1e-6f);
  EXPECT_EQ(triangle_count(mesh_named(blocks, "blocks")), 5u * 12u) << "five boxes of two triangles per face";
  // Piecewise planar and axis-aligned: every face normal is a coordinate axis.
  for (const Mesh& mesh : blocks.meshes) {
    for (const Eigen::Vector3f& n : mesh.normals) EXPECT_NEAR(n.cwiseAbs().maxCoeff(), 1.0f, 1e-6f) << mesh.name;
  }
}

TEST(Assets, LabSceneIsTexturedThroughout) {
  const Model lab = load_model(asset("lab.glb"));
  expect_box(bounding_box(mesh_named(lab, "floor")), {-6, -5, -0.05f}, {6, 5, 0}, kMillimetre);
  int textured = 0;
  for (const Mesh& mesh : lab.meshes) {
    if (!mesh.material.texture) continue;
    ++textured;
    EXPECT_EQ(mesh.uvs.size(), mesh.positions.size()) << mesh.name;
    EXPECT_GE(mesh.material.texture->width, 256) << mesh.name;
  }
  EXPECT_GE(textured, 11) << "floor, walls, pillars and 8 posters";
}

TEST(Assets, EveryModelIsASmallGlb) {
  for (const char* name :
       {"bobbin.glb", "bobbin_draco.glb", "unwinder.glb", "wheelbarrow.glb", "fuselage.glb", "lab.glb", "blocks.glb"}) {
    EXPECT_LT(std::filesystem::file_size(asset(name)), 2u << 20) << name;
    EXPECT_GT(triangle_count(load_model(asset(name))), 60u) << name;
  }
}

}  // namespace
}  // namespace vkloco::mesh
