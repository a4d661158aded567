#pragma once
// Adaptive subdivision at load time. The depth renderer distorts vertices, not pixels, so
// a long straight edge would be drawn as a straight chord where the lens shows a curve
// (paper section IV); splitting edges bounds that error. Raster cost on lavapipe grows
// with the triangle count (shared/reference/lavapipe.md), so edges are split only as far
// as needed.
//
// Two ways to choose what to split:
// - subdivide_long_edges: every edge, down to one length (from the angular resolution).
// - subdivide_creases: only crease and boundary edges, down to the length at which the
//   lens bends a straight edge by at most a sagitta bound (max_crease_edge_for_sagitta).
//   The renderer's fragment depth is the exact intersection of each pixel's ray with its
//   triangle's plane, so an edge between two coplanar triangles may be drawn anywhere
//   near its true image: the pixels it hands to the wrong triangle get the same plane,
//   hence the same depth. Only the outline of each plane's footprint (creases, where the
//   plane changes, and boundaries, where the surface ends) must follow the lens, and the
//   triangles along them must not be so thin that the lens folds them over.

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <numbers>
#include <optional>

#include "vkloco/mesh/mesh.hpp"

namespace vkloco::mesh {

// How subdivide_long_edges bounds the edges and the mesh's growth.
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
// subdivide_long_edges() of every mesh of a model.
Model subdivide_long_edges(const Model& model, const SubdivisionOptions& options);

// A camera's distorted projection: a camera-frame point (metres) to its pixel, nullopt
// where the camera sees nothing (behind it, beyond the metric radius, outside the image).
// Bind e.g. camera::CameraModel<double>::project; the mesh library needs no camera code.
using PixelProjection = std::function<std::optional<Eigen::Vector2d>(const Eigen::Vector3d&)>;

// How far the image of the straight segment a_c-b_c (camera frame, metres) bends away
// from the chord between the images of its ends: the largest distance, in pixels, of the
// image of one of 16 evenly spaced points of the segment from that chord's line. nullopt
// when a point of the segment does not project.
std::optional<double> projected_sagitta_px(const PixelProjection& project,
                                           const Eigen::Vector3d& a_c, const Eigen::Vector3d& b_c);

// Longest straight edge whose image bends by at most `max_sagitta_px` from its chord
// wherever it lies in the working volume: at least `nearest_distance_m` from the camera
// centre (range, not depth: conservative at the image's rim), any direction the camera
// sees, any orientation. Derivation:
// - Projection ignores scale, pi(s p) = pi(p), so a segment of length L whose midpoint is
//   at range d has the same image as one of length L / d at range 1: the sagitta depends
//   on L / d only and grows with it, so the nearest distance is the worst case, and the
//   allowed length grows in proportion to the distance.
// - For short segments the image is a smooth curve c(t), and its sagitta is
//   |c''_perp| L^2 / 8 to leading order: about quadratic in L, the constant depending on
//   the direction (the lens bends most near the rim of the valid disc) and orientation
//   (an edge along the ray does not bend at all).
// - So segments are placed with their midpoints at d on a polar grid of directions (1 deg
//   by 10 deg, those that project) in 16 orientations spread over the half sphere; the
//   worst sagitta S(L) over them gives, from the quadratic law, L' = L sqrt(bound / S(L)),
//   iterated to the fixed point, then shortened until S(L) <= bound.
// The result is at most nearest_distance_m (a pinhole, which keeps lines straight, gets
// exactly that). Throws vkloco::Error when an argument is not > 0 or no segment projects.
double max_crease_edge_for_sagitta(const PixelProjection& project, double nearest_distance_m,
                                   double max_sagitta_px);

// How subdivide_creases bounds crease and boundary edges.
struct CreaseSubdivisionOptions {
  // Required, > 0: no crease or boundary edge is longer after subdivision; typically
  // max_crease_edge_for_sagitta().
  double max_crease_edge_m = 0.0;
  // An edge is a crease when the normals of its two triangles differ by more than this:
  // a pixel that a chord hands to the wrong side of a crease of angle a at depth error
  // e ~ (its distance from the edge) * tan(a), under 0.02 mm at 1 deg for a half-pixel
  // error at 0.5 m. Edges with one triangle (boundaries) or more than two, and edges of
  // degenerate triangles, always count.
  double crease_angle_rad = std::numbers::pi / 180.0;
  std::size_t max_triangles = 20'000'000;  // as in SubdivisionOptions
};

// Splits crease and boundary edges longer than options.max_crease_edge_m at their
// midpoints, longest first, until none is longer. Before a crease is split, any longer
// interior edge of its triangles is split first (Rivara's longest-edge propagation): the
// triangles along creases keep their shape, while interior triangles away from them stay
// as they are. (Splitting the crease alone leaves fans of slivers whose long interior
// edges the lens bends across them, folding them over the plane's outline.) Every split
// halves all triangles on the edge, so the mesh stays conforming. Vertices with equal
// positions are welded to find edges, so an edge is split the same way on both sides of
// a UV or normal seam and in a triangle soup; an edge shared between meshes is a boundary
// of each and is split the same way in both. Attributes as in subdivide_long_edges.
Mesh subdivide_creases(const Mesh& mesh, const CreaseSubdivisionOptions& options);
// subdivide_creases() of every mesh of a model.
Model subdivide_creases(const Model& model, const CreaseSubdivisionOptions& options);

}  // namespace vkloco::mesh
