#pragma once
// Adaptive subdivision at load time. The depth renderer distorts vertices, not pixels, so
// a long straight edge would be drawn as a straight chord where the lens shows a curve
// (paper section IV); splitting long edges bounds that error. Raster cost on lavapipe
// grows with the triangle count, so edges are split only as far as needed.

#include <cstddef>

#include "vkloco/mesh/mesh.hpp"

namespace vkloco::mesh {

struct SubdivisionOptions {
  double max_edge_m = 0.0;  // required, > 0: no edge is longer after subdivision
  // Refuses (vkloco::Error) to grow a mesh beyond this, so that a far too small
  // max_edge_m reports itself instead of exhausting memory.
  std::size_t max_triangles = 20'000'000;
};

// Longest model edge whose image spans at most `max_edge_px` pixels when it lies at
// `nearest_distance_m` from the camera, facing it, for a camera resolving
// `angular_resolution_rad_per_px` (about 1/fx at the image centre; take the finest over
// the image). Throws vkloco::Error when an argument is not > 0.
double max_edge_length_for_camera(double angular_resolution_rad_per_px,
                                  double nearest_distance_m, double max_edge_px);

// Splits every edge longer than options.max_edge_m at its midpoint, longest first, in all
// triangles that share it, until no edge is longer. New vertices lie on existing edges, so
// the surface is unchanged; an edge is split the same way wherever it occurs (also across
// UV or normal seams and between meshes), so no cracks or T-junctions appear. UVs are
// interpolated, normals interpolated and renormalized.
Mesh subdivide_long_edges(const Mesh& mesh, const SubdivisionOptions& options);
Model subdivide_long_edges(const Model& model, const SubdivisionOptions& options);

}  // namespace vkloco::mesh
