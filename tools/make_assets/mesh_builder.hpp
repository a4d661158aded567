#pragma once
// Assembles low-poly CAD parts (boxes, slabs, revolved sections, bars) into one mesh per
// material. Faces get flat normals, revolved surfaces smooth ones; every face is oriented
// counter-clockwise from outside, whatever order the caller lists its corners in.

#include <array>
#include <string>

#include "vkloco/mesh/mesh.hpp"

namespace vkloco::assets {

using Eigen::Isometry3f;
using Eigen::Vector2f;
using Eigen::Vector3f;

struct Vertex {
  Vector3f position;
  Vector3f normal;  // also says which side is outside
  Vector2f uv = Vector2f::Zero();
};

// A revolved section around the local z axis: the ring between two radii, over an angle
// range (measured from local +x towards +y) and an axial range. Full turns, half shells,
// discs (inner radius 0) and cylinders are all special cases.
struct RevolvedSection {
  float inner_radius_m = 0.0f;
  float outer_radius_m = 0.0f;
  float z_min_m = 0.0f;
  float z_max_m = 0.0f;
  float angle_begin_rad = 0.0f;
  float angle_end_rad = 6.283185307f;
  int segments = 32;
};

class MeshBuilder {
 public:
  MeshBuilder(std::string name, const mesh::Material& material);

  // Textured surfaces get UVs in metres divided by this tile size; 0: no UVs.
  void set_uv_tile_m(float tile_m) { uv_tile_m_ = tile_m; }

  void add_triangle(const std::array<Vertex, 3>& corners);
  // Corners in order around the quad, either way round.
  void add_quad(const std::array<Vertex, 4>& corners);
  // A quad with UVs spanning the whole texture once (posters); v = 0 along corners[0]-[1].
  void add_textured_quad(const std::array<Vector3f, 4>& corners, const Vector3f& outward);

  // A closed solid with 8 corners indexed like a box's, i = x + 2y + 4z (bit per axis).
  void add_hexahedron(const std::array<Vector3f, 8>& corners);
  // A box of `size_m` centred at the origin of `pose` (model_T_box).
  void add_box(const Isometry3f& pose, const Vector3f& size_m);
  // An axis-aligned box between two corners.
  void add_box_between(const Vector3f& low, const Vector3f& high);
  void add_revolved(const Isometry3f& pose, const RevolvedSection& section);
  // A round bar of `radius_m` from `from` to `to`.
  void add_bar(const Vector3f& from, const Vector3f& to, float radius_m, int segments);

  mesh::Mesh build() const;

 private:
  Vector2f planar_uv(const Vector3f& position, const Vector3f& normal) const;
  void add_revolved_surface(const Isometry3f& pose, const RevolvedSection& section, float radius,
                            bool outward);
  void add_revolved_end(const Isometry3f& pose, const RevolvedSection& section, float z, float side);
  void add_revolved_cut(const Isometry3f& pose, const RevolvedSection& section, float angle, float side);

  mesh::Mesh mesh_;
  float uv_tile_m_ = 0.0f;
};

// The rigid transform that moves the origin to `translation` and local z onto `z_axis`.
Isometry3f pose_with_z_axis(const Vector3f& translation, const Vector3f& z_axis);

}  // namespace vkloco::assets
