#pragma once
// The format-specific readers behind load_model(). Each returns the meshes as the file
// describes them; load_model() then computes missing normals and checks the result.

#include <filesystem>
#include <string>

#include "vkloco/files/files.hpp"
#include "vkloco/mesh/mesh.hpp"

namespace vkloco::mesh {

Model load_gltf(const std::filesystem::path& path, bool binary);
Model load_obj(const std::filesystem::path& path);
Model load_ply(const std::filesystem::path& path);

}  // namespace vkloco::mesh
