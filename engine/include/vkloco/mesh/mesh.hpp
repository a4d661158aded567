#pragma once
// Triangle meshes in metres: the one form in which every CAD model reaches the renderers
// and the tracker, whichever file format it came from.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace vkloco::mesh {

// An RGBA8 image stored row by row from the top, so that UV (0, 0) is its first texel.
struct Texture {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4 bytes
};

// A mesh's surface colour: a base colour and an optional texture.
struct Material {
  Eigen::Vector4f base_color{1.0f, 1.0f, 1.0f, 1.0f};  // linear RGBA, multiplies the texture
  std::shared_ptr<const Texture> texture;              // optional; meshes may share one
};

// Positions in metres in the model frame, one unit normal per position, UVs either empty
// or one per position (glTF convention: v = 0 is the top row of the texture), and
// triangles as index triples, counter-clockwise seen from outside.
struct Mesh {
  std::string name;
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;
  std::vector<Eigen::Vector2f> uvs;
  std::vector<std::uint32_t> indices;
  Material material;
};

// One mesh per glTF primitive (one per material), all in the same model frame.
struct Model {
  std::vector<Mesh> meshes;
};

// Number of triangles of a mesh, or of all meshes of a model.
std::size_t triangle_count(const Mesh& mesh);
// The triangles of all of the model's meshes.
std::size_t triangle_count(const Model& model);

// Axis-aligned box around all positions; empty for a mesh or model without positions.
Eigen::AlignedBox3f bounding_box(const Mesh& mesh);
// The box around all of the model's meshes.
Eigen::AlignedBox3f bounding_box(const Model& model);

// Concatenates all meshes into one with positions, normals and indices only, which is all
// a depth renderer needs; UVs and materials are dropped.
Mesh merge_meshes(const Model& model);

// Replaces the normals by area-weighted vertex normals (the sum of the cross products of
// the incident triangles), +z for a vertex that no triangle with an area uses.
void compute_normals(Mesh& mesh);

// Maps the mesh from its frame m into frame a: positions by a_T_m, normals by its inverse
// transpose; a mirroring transform also reverses the triangles so they stay
// counter-clockwise from outside.
void apply_transform(Mesh& mesh, const Eigen::Affine3d& a_T_m);

// Throws vkloco::Error naming `source` when the mesh's index count is not a multiple of
// 3, an index is out of range, an attribute has the wrong count, or a value is NaN or inf.
void check_mesh(const Mesh& mesh, const std::string& source);

}  // namespace vkloco::mesh
