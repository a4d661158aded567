#pragma once
// Points on a CAD model's surface, spread evenly over its area, for registering it into a
// point cloud (machine_registration.hpp).

#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vkloco/mesh/mesh.hpp"

namespace vkloco::slam {

// Points with the unit normal of the triangle each lies on (outward for a model wound
// counter-clockwise seen from outside).
struct SurfaceSamples {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;

  std::size_t size() const { return points.size(); }
};

// The model's total triangle area, square metres.
double surface_area_m2(const mesh::Model& model);

// Samples on every triangle with an area, at the centres of a grid along its two edges at
// its largest angle, with steps of at most spacing_m: each sample stands for about the
// same area, and every point of the surface is within about spacing_m of one. The same
// model gives the same samples, in the same order.
SurfaceSamples sample_surface(const mesh::Model& model, double spacing_m);

// One sample per occupied cube of edge voxel_m (a grid aligned with the frame's origin):
// the one nearest the cube's centre, so that it lies on the surface (a mean would cut
// corners), ordered by the cubes' integer coordinates.
SurfaceSamples select_per_voxel(const SurfaceSamples& samples, double voxel_m);

// The samples mapped by a_T_m (points and normals).
SurfaceSamples transformed(const SurfaceSamples& samples, const Eigen::Isometry3d& a_T_m);

// The samples whose index `keep` marks.
SurfaceSamples selected(const SurfaceSamples& samples, const std::vector<bool>& keep);

}  // namespace vkloco::slam
