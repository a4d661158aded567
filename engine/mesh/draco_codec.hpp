#pragma once
// KHR_draco_mesh_compression payloads. Debian's tinygltf is built without Draco, so the
// glTF reader and writer hand the compressed buffer views to these functions.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "vkloco/mesh/mesh.hpp"

namespace vkloco::mesh {

// Draco unique attribute ids, as the extension's "attributes" object maps them; -1: absent.
struct DracoAttributeIds {
  int position = -1;
  int normal = -1;
  int texcoord = -1;
};

// Decodes a Draco triangle mesh; normals and UVs stay empty where the ids say absent.
// Throws vkloco::Error starting with `where` when the bytes do not decode to triangles.
Mesh decode_draco_mesh(std::span<const std::uint8_t> bytes, const DracoAttributeIds& ids,
                       const std::string& where);

struct DracoPayload {
  std::vector<std::uint8_t> bytes;
  DracoAttributeIds ids;
};

// Compresses the mesh's positions, normals, UVs and triangles, with position quantization
// fine enough that no position moves by more than `position_tolerance_m`.
DracoPayload encode_draco_mesh(const Mesh& mesh, double position_tolerance_m);

}  // namespace vkloco::mesh
