#pragma once
// Reading glTF accessors into vkloco's vertex and index arrays, with the bounds checks
// that tinygltf leaves to its users.

#include <tiny_gltf.h>

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace vkloco::mesh {

// Accessor `index` as vectors of N floats; normalized integers map to [0, 1] or [-1, 1]
// as the glTF specification says. Throws vkloco::Error starting with `where`.
std::vector<Eigen::Vector3f> read_vec3_accessor(const tinygltf::Model& model, int index,
                                                const std::string& where);
std::vector<Eigen::Vector2f> read_vec2_accessor(const tinygltf::Model& model, int index,
                                                const std::string& where);

// Accessor `index` as triangle-list, strip or fan indices (unsigned byte, short or int).
std::vector<std::uint32_t> read_index_accessor(const tinygltf::Model& model, int index,
                                               const std::string& where);

}  // namespace vkloco::mesh
