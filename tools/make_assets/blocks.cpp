#include "mesh_builder.hpp"
#include "models.hpp"

namespace vkloco::assets {

namespace {

// A 30 x 24 cm base plate, 2 cm thick; everything else stands on its top face.
constexpr float kPlateHalfX = 0.15f;
constexpr float kPlateHalfY = 0.12f;
constexpr float kPlateTop = 0.02f;

struct Block {
  Vector3f low, high;
};

// Boxes of different sizes, none placed symmetrically, so that the faces pin all six
// directions of the pose: a tall one at the back left, flush with the plate's -x and +y
// edges (the sides that touch a wall and a neighbour in blocks-approach), a step of two
// stacked boxes at the back right, a cube and a low bar at the front.
const Block kBlocks[] = {
    {{-0.15f, 0.04f, kPlateTop}, {-0.05f, 0.12f, 0.16f}},  // tall: 10 x 8 x 14 cm
    {{0.03f, 0.02f, kPlateTop}, {0.13f, 0.12f, 0.08f}},    // step, lower: 10 x 10 x 6 cm
    {{0.06f, 0.06f, 0.08f}, {0.12f, 0.12f, 0.12f}},        // step, upper: 6 x 6 x 4 cm
    {{-0.11f, -0.09f, kPlateTop}, {-0.05f, -0.03f, 0.08f}}, // cube: 6 cm
    {{0.0f, -0.10f, kPlateTop}, {0.14f, -0.06f, 0.05f}},   // bar: 14 x 4 x 3 cm
};

}  // namespace

mesh::Model make_blocks() {
  MeshBuilder plate("plate", paint(0.55f, 0.56f, 0.58f));
  plate.add_box_between({-kPlateHalfX, -kPlateHalfY, 0.0f}, {kPlateHalfX, kPlateHalfY, kPlateTop});
  MeshBuilder blocks("blocks", paint(0.75f, 0.32f, 0.12f));
  for (const Block& b : kBlocks) blocks.add_box_between(b.low, b.high);
  return {{plate.build(), blocks.build()}};
}

}  // namespace vkloco::assets
