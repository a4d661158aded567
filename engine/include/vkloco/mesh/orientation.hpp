#pragma once
// Whether a mesh bounds a solid, and from which side its triangles are seen: what decides
// if a renderer may skip the triangles that face away from the camera.

#include <Eigen/Core>
#include <cstdint>
#include <span>

namespace vkloco::mesh {

// Whether a mesh encloses a volume, judged from how its directed edges pair up.
enum class Closure {
  open,            // some edge is not used as often in one direction as in the other:
                   // a sheet, a hole, a crack or inconsistent winding
  closed_outward,  // closed and counter-clockwise seen from outside (positive volume)
  closed_inward,   // closed and consistently wound, but clockwise seen from outside
};

// Vertices are matched by position, so that seams (a vertex repeated for its normals or
// UVs) do not open the surface; triangles with a repeated position cover nothing and are
// left out. Several closed parts (a bobbin's spokes through its rims, boxes sharing an
// edge) are closed.
Closure closure(std::span<const Eigen::Vector3f> positions, std::span<const std::uint32_t> indices);

}  // namespace vkloco::mesh
