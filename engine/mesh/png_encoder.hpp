#pragma once
// PNG encoding of textures for the glTF writer (tinygltf decodes PNG on reading).

#include <cstdint>
#include <vector>

#include "vkloco/mesh/mesh.hpp"

namespace vkloco::mesh {

// The texture as a PNG file in memory: RGB when every texel is opaque (smaller), RGBA
// otherwise. The same texture always gives the same bytes.
std::vector<std::uint8_t> encode_png(const Texture& texture);

}  // namespace vkloco::mesh
