#include <tiny_gltf.h>

#include <cstdint>
#include <cstring>
#include <map>
#include <numeric>
#include <span>

#include "draco_codec.hpp"
#include "draco_indices_workaround.hpp"
#include "gltf_accessors.hpp"
#include "loaders.hpp"
#include "vkloco/error.hpp"

namespace vkloco::mesh {

namespace {

constexpr const char* kDracoExtension = "KHR_draco_mesh_compression";

struct GltfSource {
  const tinygltf::Model& gltf;
  std::string file;
  // Decoded once per image, shared by every mesh whose material uses it.
  std::map<int, std::shared_ptr<const Texture>> textures;
};

std::string trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

std::uint32_t glb_u32(const std::string& bytes, std::size_t at) {
  std::uint32_t value = 0;
  std::memcpy(&value, bytes.data() + at, 4);  // glb is little-endian, as are our targets
  return value;
}

// Debian's tinygltf 2.7 checks a .glb's BIN chunk against the file without the chunk's own
// 8-byte header, and then copies up to 8 bytes past the end of the file (found by
// fuzz/glb.cpp). The chunk layout is checked here first, against the length the header
// gives and the bytes there are.
void check_glb_chunks(const std::string& bytes, const std::filesystem::path& path) {
  constexpr std::size_t kHeader = 12;
  constexpr std::size_t kChunkHeader = 8;
  const auto fail = [&](const std::string& problem) {
    throw Error(path.string() + ": not a valid glTF 2.0 binary (.glb): " + problem);
  };
  if (bytes.size() < kHeader + kChunkHeader) fail("shorter than its 20-byte header");
  const std::uint64_t length = glb_u32(bytes, 8);
  if (length > bytes.size()) {
    fail("its header gives a length of " + std::to_string(length) + " bytes, the file has " +
         std::to_string(bytes.size()));
  }
  const std::uint64_t json_end = kHeader + kChunkHeader + std::uint64_t(glb_u32(bytes, kHeader));
  if (json_end > length) fail("its JSON chunk ends beyond the " + std::to_string(length) + " bytes of the file");
  if (json_end == length) return;
  if (json_end + kChunkHeader > length) fail("it ends inside the header of its second (BIN) chunk");
  const std::uint64_t bin_end = json_end + kChunkHeader + std::uint64_t(glb_u32(bytes, std::size_t(json_end)));
  if (bin_end > length) fail("its BIN chunk ends beyond the " + std::to_string(length) + " bytes of the file");
}

tinygltf::Model parse_gltf(const std::filesystem::path& path, bool binary) {
  std::string bytes = files::read_file_bytes(path, "model file");
  if (binary) check_glb_chunks(bytes, path);
  bytes = without_draco_index_accessors(std::move(bytes), binary);
  const std::string base_dir = path.parent_path().string();
  tinygltf::TinyGLTF parser;
  tinygltf::Model gltf;
  std::string error;
  std::string warning;
  const bool parsed =
      binary ? parser.LoadBinaryFromMemory(&gltf, &error, &warning,
                                           reinterpret_cast<const unsigned char*>(bytes.data()),
                                           static_cast<unsigned int>(bytes.size()), base_dir)
             : parser.LoadASCIIFromString(&gltf, &error, &warning, bytes.data(),
                                          static_cast<unsigned int>(bytes.size()), base_dir);
  if (!parsed) throw Error(path.string() + ": not a valid glTF 2.0 file: " + trimmed(error));
  return gltf;
}

Eigen::Affine3d local_transform(const tinygltf::Node& node) {
  if (node.matrix.size() == 16) {
    // glTF matrices are column-major, like Eigen's default storage.
    return Eigen::Affine3d(Eigen::Map<const Eigen::Matrix4d>(node.matrix.data()));
  }
  Eigen::Affine3d transform = Eigen::Affine3d::Identity();
  if (node.translation.size() == 3) {
    transform.translate(Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]));
  }
  if (node.rotation.size() == 4) {
    transform.rotate(Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1],
                                        node.rotation[2]).normalized());
  }
  if (node.scale.size() == 3) {
    transform.scale(Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]));
  }
  return transform;
}

std::shared_ptr<const Texture> decode_texture(GltfSource& source, int texture_index) {
  const tinygltf::Model& gltf = source.gltf;
  if (texture_index < 0 || static_cast<std::size_t>(texture_index) >= gltf.textures.size()) {
    throw Error(source.file + ": texture " + std::to_string(texture_index) + " does not exist");
  }
  const int image_index = gltf.textures[texture_index].source;
  if (image_index < 0 || static_cast<std::size_t>(image_index) >= gltf.images.size()) {
    throw Error(source.file + ": texture " + std::to_string(texture_index) + " has no image");
  }
  if (auto cached = source.textures.find(image_index); cached != source.textures.end()) {
    return cached->second;
  }
  const tinygltf::Image& image = gltf.images[image_index];
  const std::size_t texels = static_cast<std::size_t>(std::max(image.width, 0)) * std::max(image.height, 0);
  const int bytes_per_channel = image.bits == 16 ? 2 : 1;
  if (texels == 0 || image.component < 1 || image.component > 4 ||
      image.image.size() != texels * image.component * bytes_per_channel) {
    throw Error(source.file + ": image " + std::to_string(image_index) +
                " could not be decoded to 8 or 16 bit pixels");
  }
  auto texture = std::make_shared<Texture>();
  texture->width = image.width;
  texture->height = image.height;
  texture->rgba.resize(texels * 4);
  for (std::size_t t = 0; t < texels; ++t) {
    std::uint8_t channels[4] = {0, 0, 0, 255};
    for (int c = 0; c < image.component; ++c) {
      // 16-bit samples are stored in the host's byte order; their high byte is the 8-bit value.
      const std::size_t at = (t * image.component + c) * bytes_per_channel;
      channels[c] = bytes_per_channel == 2
                        ? static_cast<std::uint8_t>(
                              (image.image[at] | (image.image[at + 1] << 8)) >> 8)
                        : image.image[at];
    }
    if (image.component <= 2) {  // grey or grey + alpha
      channels[3] = image.component == 2 ? channels[1] : std::uint8_t{255};
      channels[1] = channels[2] = channels[0];
    }
    std::copy(channels, channels + 4, texture->rgba.begin() + static_cast<std::ptrdiff_t>(t * 4));
  }
  source.textures[image_index] = texture;
  return texture;
}

// The material and the TEXCOORD set that its base colour texture reads.
std::pair<Material, int> read_material(GltfSource& source, int material_index) {
  if (material_index < 0) return {Material{}, 0};
  if (static_cast<std::size_t>(material_index) >= source.gltf.materials.size()) {
    throw Error(source.file + ": material " + std::to_string(material_index) + " does not exist");
  }
  const tinygltf::PbrMetallicRoughness& pbr = source.gltf.materials[material_index].pbrMetallicRoughness;
  Material material;
  if (pbr.baseColorFactor.size() == 4) {
    material.base_color = Eigen::Vector4d(pbr.baseColorFactor[0], pbr.baseColorFactor[1],
                                          pbr.baseColorFactor[2], pbr.baseColorFactor[3]).cast<float>();
  }
  if (pbr.baseColorTexture.index >= 0) {
    material.texture = decode_texture(source, pbr.baseColorTexture.index);
  }
  return {material, pbr.baseColorTexture.texCoord};
}

const char* primitive_mode_name(int mode) {
  switch (mode) {
    case TINYGLTF_MODE_POINTS: return "POINTS";
    case TINYGLTF_MODE_LINE: return "LINES";
    case TINYGLTF_MODE_LINE_LOOP: return "LINE_LOOP";
    case TINYGLTF_MODE_LINE_STRIP: return "LINE_STRIP";
    default: return "unknown";
  }
}

std::vector<std::uint32_t> triangle_list(int mode, const std::vector<std::uint32_t>& v,
                                         const std::string& where) {
  const auto degenerate = [](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    return a == b || b == c || a == c;
  };
  std::vector<std::uint32_t> triangles;
  switch (mode) {
    case -1:  // a primitive without "mode" is a triangle list
    case TINYGLTF_MODE_TRIANGLES:
      if (v.size() % 3 != 0) {
        throw Error(where + ": " + std::to_string(v.size()) + " triangle indices, expected a multiple of 3");
      }
      return v;
    case TINYGLTF_MODE_TRIANGLE_STRIP:
      for (std::size_t i = 0; i + 2 < v.size(); ++i) {
        // Every second triangle of a strip runs the other way round; swapping its first two
        // corners keeps all of them counter-clockwise.
        const std::uint32_t a = i % 2 == 0 ? v[i] : v[i + 1];
        const std::uint32_t b = i % 2 == 0 ? v[i + 1] : v[i];
        if (!degenerate(a, b, v[i + 2])) triangles.insert(triangles.end(), {a, b, v[i + 2]});
      }
      return triangles;
    case TINYGLTF_MODE_TRIANGLE_FAN:
      for (std::size_t i = 1; i + 1 < v.size(); ++i) {
        if (!degenerate(v[0], v[i], v[i + 1])) triangles.insert(triangles.end(), {v[0], v[i], v[i + 1]});
      }
      return triangles;
    default:
      throw Error(where + ": primitive mode " + primitive_mode_name(mode) + " (" +
                  std::to_string(mode) + ") is not supported, only triangles, triangle strips and "
                  "triangle fans are");
  }
}

int attribute_accessor(const tinygltf::Primitive& primitive, const std::string& name) {
  const auto found = primitive.attributes.find(name);
  return found == primitive.attributes.end() ? -1 : found->second;
}

Mesh decode_draco_primitive(const GltfSource& source, const tinygltf::Value& extension,
                            const std::string& texcoord, const std::string& where) {
  const tinygltf::Model& gltf = source.gltf;
  const int view_index = extension.Has("bufferView") ? extension.Get("bufferView").GetNumberAsInt() : -1;
  if (view_index < 0 || static_cast<std::size_t>(view_index) >= gltf.bufferViews.size()) {
    throw Error(where + ": " + kDracoExtension + " names no valid buffer view");
  }
  const tinygltf::BufferView& view = gltf.bufferViews[view_index];
  if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= gltf.buffers.size() ||
      view.byteOffset + view.byteLength > gltf.buffers[view.buffer].data.size()) {
    throw Error(where + ": the Draco buffer view " + std::to_string(view_index) + " lies outside its buffer");
  }
  const tinygltf::Value& attributes = extension.Get("attributes");
  const auto id_of = [&](const std::string& name) {
    return attributes.IsObject() && attributes.Has(name) ? attributes.Get(name).GetNumberAsInt() : -1;
  };
  const DracoAttributeIds ids{id_of("POSITION"), id_of("NORMAL"), id_of(texcoord)};
  const std::span<const std::uint8_t> bytes(gltf.buffers[view.buffer].data.data() + view.byteOffset,
                                            view.byteLength);
  return decode_draco_mesh(bytes, ids, where);
}

Mesh read_primitive(GltfSource& source, const tinygltf::Primitive& primitive, const std::string& where) {
  auto [material, texcoord_set] = read_material(source, primitive.material);
  const std::string texcoord = "TEXCOORD_" + std::to_string(texcoord_set);
  Mesh mesh;
  if (const auto draco = primitive.extensions.find(kDracoExtension); draco != primitive.extensions.end()) {
    mesh = decode_draco_primitive(source, draco->second, texcoord, where);
  } else {
    const int position_accessor = attribute_accessor(primitive, "POSITION");
    if (position_accessor < 0) throw Error(where + ": the primitive has no POSITION attribute");
    mesh.positions = read_vec3_accessor(source.gltf, position_accessor, where + " POSITION");
    if (const int normal_accessor = attribute_accessor(primitive, "NORMAL"); normal_accessor >= 0) {
      mesh.normals = read_vec3_accessor(source.gltf, normal_accessor, where + " NORMAL");
    }
    if (const int uv_accessor = attribute_accessor(primitive, texcoord); uv_accessor >= 0) {
      mesh.uvs = read_vec2_accessor(source.gltf, uv_accessor, where + " " + texcoord);
    }
    std::vector<std::uint32_t> corners;
    if (primitive.indices >= 0) {
      corners = read_index_accessor(source.gltf, primitive.indices, where + " indices");
    } else {
      corners.resize(mesh.positions.size());
      std::iota(corners.begin(), corners.end(), 0u);
    }
    mesh.indices = triangle_list(primitive.mode, corners, where);
  }
  mesh.material = std::move(material);
  return mesh;
}

void add_node_meshes(GltfSource& source, int node_index, const Eigen::Affine3d& parent_T_root,
                     std::vector<bool>& visited, Model& model) {
  const tinygltf::Model& gltf = source.gltf;
  if (node_index < 0 || static_cast<std::size_t>(node_index) >= gltf.nodes.size()) {
    throw Error(source.file + ": node " + std::to_string(node_index) + " does not exist");
  }
  if (visited[node_index]) {
    throw Error(source.file + ": node " + std::to_string(node_index) +
                " occurs twice in the scene hierarchy, expected a tree");
  }
  visited[node_index] = true;
  const tinygltf::Node& node = gltf.nodes[node_index];
  const Eigen::Affine3d root_T_node = parent_T_root * local_transform(node);
  if (node.mesh >= 0) {
    if (static_cast<std::size_t>(node.mesh) >= gltf.meshes.size()) {
      throw Error(source.file + ": node " + std::to_string(node_index) + " names mesh " +
                  std::to_string(node.mesh) + ", which does not exist");
    }
    const tinygltf::Mesh& gltf_mesh = gltf.meshes[node.mesh];
    const std::string name = gltf_mesh.name.empty() ? "mesh " + std::to_string(node.mesh) : gltf_mesh.name;
    for (std::size_t p = 0; p < gltf_mesh.primitives.size(); ++p) {
      const std::string where = source.file + ": mesh '" + name + "' primitive " + std::to_string(p);
      Mesh mesh = read_primitive(source, gltf_mesh.primitives[p], where);
      mesh.name = name;
      apply_transform(mesh, root_T_node);
      model.meshes.push_back(std::move(mesh));
    }
  }
  for (int child : node.children) add_node_meshes(source, child, root_T_node, visited, model);
}

// The nodes to draw: the default scene's (or the first scene's) roots; a file without
// scenes draws every node that is no other node's child.
std::vector<int> scene_roots(const tinygltf::Model& gltf, const std::string& file) {
  if (!gltf.scenes.empty()) {
    const int scene = gltf.defaultScene >= 0 ? gltf.defaultScene : 0;
    if (static_cast<std::size_t>(scene) >= gltf.scenes.size()) {
      throw Error(file + ": the default scene " + std::to_string(scene) + " does not exist");
    }
    return gltf.scenes[scene].nodes;
  }
  std::vector<bool> is_child(gltf.nodes.size(), false);
  for (const tinygltf::Node& node : gltf.nodes) {
    for (int child : node.children) {
      if (child >= 0 && static_cast<std::size_t>(child) < is_child.size()) is_child[child] = true;
    }
  }
  std::vector<int> roots;
  for (std::size_t n = 0; n < gltf.nodes.size(); ++n) {
    if (!is_child[n]) roots.push_back(static_cast<int>(n));
  }
  return roots;
}

}  // namespace

Model load_gltf(const std::filesystem::path& path, bool binary) {
  const tinygltf::Model gltf = parse_gltf(path, binary);
  GltfSource source{gltf, path.string(), {}};
  Model model;
  std::vector<bool> visited(gltf.nodes.size(), false);
  for (int root : scene_roots(gltf, source.file)) {
    add_node_meshes(source, root, Eigen::Affine3d::Identity(), visited, model);
  }
  return model;
}

}  // namespace vkloco::mesh
