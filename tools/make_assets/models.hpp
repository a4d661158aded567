#pragma once
// The procedural CAD models of assets/models; assets/models/README.md documents each
// one's dimensions and object frame. All lengths in metres.

#include "vkloco/mesh/mesh.hpp"

namespace vkloco::assets {

struct BobbinOptions {
  int spokes = 8;  // per rim, >= 3
};

// The cable bobbin of the paper's experiments: two spoked rims, hubs and an axle. Frame:
// origin at the centre of the axle, y along the axle (the rolling axis), z up.
mesh::Model make_bobbin(const BobbinOptions& options);

// The unwinder machine with its 50 cm insertion slot. Frame: origin on the floor under the
// inserted bobbin's axle, x out of the slot's open end, y across the slot, z up.
mesh::Model make_unwinder();

// A 170 x 68 x 66 cm wheelbarrow. Frame: origin on the floor under the centre of its
// bounding box, x towards the wheel, z up.
mesh::Model make_wheelbarrow();

// A confined, fuselage-like half-cylinder shell. Frame: origin on the floor at the centre
// of the open end, x into the shell, z up.
mesh::Model make_fuselage();

// A piecewise-planar test object, 30 x 24 x 16 cm: five boxes of four sizes on a base
// plate. Frame: origin at the centre of the plate's bottom face, x along its 30 cm side,
// z up.
mesh::Model make_blocks();

// A 12 x 10 m laboratory with textured floor, walls, posters, pillars and shelves. Frame:
// origin at the centre of the floor, x along the long walls, z up.
mesh::Model make_lab_scene();

// A plain painted material.
mesh::Material paint(float r, float g, float b);

}  // namespace vkloco::assets
