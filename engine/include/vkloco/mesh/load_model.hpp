#pragma once
// Reading CAD models from files: glTF 2.0 (.gltf, .glb, with KHR_draco_mesh_compression),
// Wavefront OBJ and PLY (ascii, binary little and big endian).

#include <filesystem>

#include "vkloco/mesh/mesh.hpp"

namespace vkloco::mesh {

// Loads the model, choosing the format by the (case-insensitive) file extension; node
// transforms of glTF scenes are applied, and normals are computed where the file has none.
// Throws vkloco::Error naming the file and the problem: missing or unreadable file,
// unknown extension, malformed content, no triangles, indices out of range, NaN/inf
// values, an unsupported primitive mode or a Draco buffer that does not decode.
Model load_model(const std::filesystem::path& path);

}  // namespace vkloco::mesh
