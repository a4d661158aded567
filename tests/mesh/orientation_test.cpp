#include <gtest/gtest.h>

#include "mesh/mesh_test_support.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/mesh/orientation.hpp"
#include "vkloco/mesh/subdivide.hpp"

namespace vkloco::mesh {
namespace {

using testing::closed_box;

Closure closure_of(const Mesh& mesh) { return closure(mesh.positions, mesh.indices); }

TEST(Closure, ABoxWoundCounterClockwiseFromOutsideIsClosedOutward) {
  EXPECT_EQ(closure_of(closed_box({0, 0, 0}, {1, 2, 3})), Closure::closed_outward);
}

TEST(Closure, ABoxWithItsTrianglesReversedIsClosedInward) {
  Mesh box = closed_box({0, 0, 0}, {1, 2, 3});
  for (std::size_t t = 0; t < box.indices.size(); t += 3) std::swap(box.indices[t + 1], box.indices[t + 2]);
  EXPECT_EQ(closure_of(box), Closure::closed_inward);
}

TEST(Closure, AHoleOrOneFlippedTriangleOpensIt) {
  Mesh holed = closed_box({0, 0, 0}, {1, 1, 1});
  holed.indices.resize(holed.indices.size() - 3);
  EXPECT_EQ(closure_of(holed), Closure::open);
  Mesh flipped = closed_box({0, 0, 0}, {1, 1, 1});
  std::swap(flipped.indices[1], flipped.indices[2]);
  EXPECT_EQ(closure_of(flipped), Closure::open);
}

TEST(Closure, SeamsWithRepeatedPositionsStayClosed) {
  // Every triangle with vertices of its own, as a loader writes flat-shaded faces.
  const Mesh box = closed_box({0, 0, 0}, {1, 1, 1});
  Mesh split;
  for (std::uint32_t i : box.indices) {
    split.indices.push_back(std::uint32_t(split.positions.size()));
    split.positions.push_back(box.positions[i]);
  }
  EXPECT_EQ(closure_of(split), Closure::closed_outward);
}

TEST(Closure, ASheetIsOpen) {
  const std::vector<Eigen::Vector3f> square{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const std::vector<std::uint32_t> indices{0, 1, 2, 0, 2, 3};
  EXPECT_EQ(closure(square, indices), Closure::open);
}

TEST(Closure, TheTrackedAssetsAreClosedOutward) {
  for (const char* name : {"bobbin", "unwinder", "wheelbarrow", "fuselage", "blocks"}) {
    SCOPED_TRACE(name);
    const Model model = load_model(std::string(VKLOCO_ASSETS_DIR) + "/models/" + name + ".glb");
    EXPECT_EQ(closure_of(merge_meshes(model)), Closure::closed_outward);
    EXPECT_EQ(closure_of(merge_meshes(subdivide_creases(model, {.max_crease_edge_m = 0.07}))), Closure::closed_outward);
  }
}

}  // namespace
}  // namespace vkloco::mesh
