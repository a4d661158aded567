#pragma once
// Debian's tinygltf 2.7 is built without Draco and then rejects a primitive whose indices
// accessor has no buffer view ("accessor[N] invalid bufferView"), which is exactly how
// KHR_draco_mesh_compression stores indices. Those accessors only describe data inside
// the Draco buffer, which the loader decodes itself, so dropping the primitive's
// "indices" before tinygltf parses the document loses nothing.

#include <string>

namespace vkloco::mesh {

// The .gltf text or .glb bytes with "indices" removed from every Draco-compressed
// primitive; unchanged when there is none or the JSON does not parse (tinygltf then
// reports the problem).
std::string without_draco_index_accessors(std::string bytes, bool binary);

}  // namespace vkloco::mesh
