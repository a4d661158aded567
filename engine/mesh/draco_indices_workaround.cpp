#include "draco_indices_workaround.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>

namespace vkloco::mesh {

namespace {

constexpr const char* kDracoExtension = "KHR_draco_mesh_compression";
constexpr std::size_t kGlbHeaderBytes = 12;
constexpr std::size_t kChunkHeaderBytes = 8;

std::uint32_t read_u32(const std::string& bytes, std::size_t at) {
  std::uint32_t value = 0;
  std::memcpy(&value, bytes.data() + at, 4);  // glb is little-endian, as are our targets
  return value;
}

void write_u32(std::string& bytes, std::size_t at, std::uint32_t value) {
  std::memcpy(bytes.data() + at, &value, 4);
}

// Removes the indices of Draco primitives; false when nothing needed to change.
bool drop_draco_indices(nlohmann::json& document) {
  bool changed = false;
  if (!document.contains("meshes") || !document["meshes"].is_array()) return false;
  for (nlohmann::json& mesh : document["meshes"]) {
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
    for (nlohmann::json& primitive : mesh["primitives"]) {
      if (primitive.is_object() && primitive.contains("extensions") &&
          primitive["extensions"].is_object() && primitive["extensions"].contains(kDracoExtension) &&
          primitive.erase("indices") > 0) {
        changed = true;
      }
    }
  }
  return changed;
}

std::string rewritten_gltf(std::string text) {
  nlohmann::json document = nlohmann::json::parse(text, nullptr, false);
  if (document.is_discarded() || !drop_draco_indices(document)) return text;
  return document.dump();
}

std::string rewritten_glb(std::string bytes) {
  if (bytes.size() < kGlbHeaderBytes + kChunkHeaderBytes) return bytes;
  const std::size_t json_length = read_u32(bytes, kGlbHeaderBytes);
  const std::size_t json_begin = kGlbHeaderBytes + kChunkHeaderBytes;
  if (json_begin + json_length > bytes.size()) return bytes;
  nlohmann::json document =
      nlohmann::json::parse(bytes.begin() + static_cast<std::ptrdiff_t>(json_begin),
                            bytes.begin() + static_cast<std::ptrdiff_t>(json_begin + json_length), nullptr, false);
  if (document.is_discarded() || !drop_draco_indices(document)) return bytes;
  std::string json = document.dump();
  json.append((4 - json.size() % 4) % 4, ' ');  // chunks stay 4-byte aligned
  std::string out = bytes.substr(0, json_begin);
  out += json;
  out += bytes.substr(json_begin + json_length);
  write_u32(out, 8, static_cast<std::uint32_t>(out.size()));
  write_u32(out, kGlbHeaderBytes, static_cast<std::uint32_t>(json.size()));
  return out;
}

}  // namespace

std::string without_draco_index_accessors(std::string bytes, bool binary) {
  if (bytes.find(kDracoExtension) == std::string::npos) return bytes;
  return binary ? rewritten_glb(std::move(bytes)) : rewritten_gltf(std::move(bytes));
}

}  // namespace vkloco::mesh
