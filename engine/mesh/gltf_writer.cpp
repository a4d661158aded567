#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <map>
#include <sstream>

#include "draco_codec.hpp"
#include "vkloco/files/files.hpp"
#include "png_encoder.hpp"
#include "vkloco/error.hpp"
#include "vkloco/mesh/write_gltf.hpp"

namespace vkloco::mesh {

namespace {

constexpr const char* kDracoExtension = "KHR_draco_mesh_compression";
// Index values must stay below the component type's maximum (glTF 2.0, 3.7.2.1).
constexpr std::size_t kMaxUint16Vertices = 65535;

// Builds a tinygltf model with all binary data in one buffer.
class GltfBuilder {
 public:
  explicit GltfBuilder(const GltfWriteOptions& options) : options_(options) {
    gltf_.asset.version = "2.0";
    gltf_.asset.generator = "vkloco";
    gltf_.buffers.emplace_back();
    gltf_.scenes.emplace_back();
    gltf_.defaultScene = 0;
    if (options_.draco) {
      gltf_.extensionsUsed.push_back(kDracoExtension);
      gltf_.extensionsRequired.push_back(kDracoExtension);
    }
  }

  void add_mesh(const Mesh& mesh) {
    tinygltf::Primitive primitive =
        options_.draco ? draco_primitive(mesh) : plain_primitive(mesh);
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    primitive.material = add_material(mesh.material);
    tinygltf::Mesh gltf_mesh;
    gltf_mesh.name = mesh.name;
    gltf_mesh.primitives.push_back(std::move(primitive));
    gltf_.meshes.push_back(std::move(gltf_mesh));
    tinygltf::Node node;
    node.name = mesh.name;
    node.mesh = static_cast<int>(gltf_.meshes.size() - 1);
    gltf_.nodes.push_back(std::move(node));
    gltf_.scenes[0].nodes.push_back(static_cast<int>(gltf_.nodes.size() - 1));
  }

  const tinygltf::Model& model() const { return gltf_; }

 private:
  int add_view(const void* data, std::size_t size, int target) {
    std::vector<unsigned char>& buffer = gltf_.buffers[0].data;
    // Views start 4-byte aligned, so that float and uint32 accessors are aligned too.
    buffer.resize((buffer.size() + 3) / 4 * 4, 0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = buffer.size();
    view.byteLength = size;
    view.target = target;
    const auto* bytes = static_cast<const unsigned char*>(data);
    buffer.insert(buffer.end(), bytes, bytes + size);
    gltf_.bufferViews.push_back(view);
    return static_cast<int>(gltf_.bufferViews.size() - 1);
  }

  template <int N>
  int add_float_accessor(const std::vector<Eigen::Matrix<float, N, 1>>& values, bool with_view,
                         bool with_bounds) {
    tinygltf::Accessor accessor;
    accessor.bufferView = with_view ? add_view(values.data(), values.size() * sizeof(float) * N,
                                               TINYGLTF_TARGET_ARRAY_BUFFER)
                                    : -1;
    accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    accessor.type = N == 3 ? TINYGLTF_TYPE_VEC3 : TINYGLTF_TYPE_VEC2;
    accessor.count = values.size();
    if (with_bounds) {  // required for POSITION (glTF 2.0, 3.7.2.1)
      Eigen::Matrix<float, N, 1> low = values.front(), high = values.front();
      for (const auto& v : values) {
        low = low.cwiseMin(v);
        high = high.cwiseMax(v);
      }
      accessor.minValues.assign(low.data(), low.data() + N);
      accessor.maxValues.assign(high.data(), high.data() + N);
    }
    gltf_.accessors.push_back(accessor);
    return static_cast<int>(gltf_.accessors.size() - 1);
  }

  int add_index_accessor(const std::vector<std::uint32_t>& indices, std::size_t vertex_count,
                         bool with_view) {
    tinygltf::Accessor accessor;
    accessor.type = TINYGLTF_TYPE_SCALAR;
    accessor.count = indices.size();
    const bool narrow = vertex_count <= kMaxUint16Vertices;
    accessor.componentType = narrow ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT : TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    if (with_view && narrow) {
      const std::vector<std::uint16_t> shorts(indices.begin(), indices.end());
      accessor.bufferView = add_view(shorts.data(), shorts.size() * 2, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    } else if (with_view) {
      accessor.bufferView = add_view(indices.data(), indices.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    }
    gltf_.accessors.push_back(accessor);
    return static_cast<int>(gltf_.accessors.size() - 1);
  }

  // Attributes and indices of `mesh`; without views when Draco holds the data.
  tinygltf::Primitive primitive_accessors(const Mesh& mesh, bool with_views) {
    tinygltf::Primitive primitive;
    primitive.attributes["POSITION"] = add_float_accessor<3>(mesh.positions, with_views, true);
    primitive.attributes["NORMAL"] = add_float_accessor<3>(mesh.normals, with_views, false);
    if (!mesh.uvs.empty()) primitive.attributes["TEXCOORD_0"] = add_float_accessor<2>(mesh.uvs, with_views, false);
    primitive.indices = add_index_accessor(mesh.indices, mesh.positions.size(), with_views);
    return primitive;
  }

  tinygltf::Primitive plain_primitive(const Mesh& mesh) { return primitive_accessors(mesh, true); }

  tinygltf::Primitive draco_primitive(const Mesh& mesh) {
    const DracoPayload payload = encode_draco_mesh(mesh, options_.draco_position_tolerance_m);
    // The accessors must describe the decoded data (KHR_draco_mesh_compression), which
    // Draco reorders and may duplicate, so describe what a reader will decode.
    const Mesh decoded = decode_draco_mesh(payload.bytes, payload.ids, "vkloco's own Draco encoding");
    tinygltf::Primitive primitive = primitive_accessors(decoded, false);
    tinygltf::Value::Object attributes;
    attributes["POSITION"] = tinygltf::Value(payload.ids.position);
    attributes["NORMAL"] = tinygltf::Value(payload.ids.normal);
    if (payload.ids.texcoord >= 0) attributes["TEXCOORD_0"] = tinygltf::Value(payload.ids.texcoord);
    tinygltf::Value::Object extension;
    extension["bufferView"] = tinygltf::Value(add_view(payload.bytes.data(), payload.bytes.size(), 0));
    extension["attributes"] = tinygltf::Value(std::move(attributes));
    primitive.extensions[kDracoExtension] = tinygltf::Value(std::move(extension));
    return primitive;
  }

  int add_texture(const std::shared_ptr<const Texture>& texture) {
    if (const auto known = texture_index_.find(texture.get()); known != texture_index_.end()) {
      return known->second;
    }
    if (gltf_.samplers.empty()) {
      tinygltf::Sampler sampler;
      sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
      sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
      sampler.wrapS = sampler.wrapT = TINYGLTF_TEXTURE_WRAP_REPEAT;
      gltf_.samplers.push_back(sampler);
    }
    const std::vector<std::uint8_t> png = encode_png(*texture);
    tinygltf::Image image;
    image.bufferView = add_view(png.data(), png.size(), 0);
    image.mimeType = "image/png";
    gltf_.images.push_back(std::move(image));
    tinygltf::Texture gltf_texture;
    gltf_texture.sampler = 0;
    gltf_texture.source = static_cast<int>(gltf_.images.size() - 1);
    gltf_.textures.push_back(gltf_texture);
    const int index = static_cast<int>(gltf_.textures.size() - 1);
    texture_index_[texture.get()] = index;
    return index;
  }

  int add_material(const Material& material) {
    tinygltf::Material gltf_material;
    tinygltf::PbrMetallicRoughness& pbr = gltf_material.pbrMetallicRoughness;
    pbr.baseColorFactor.assign(material.base_color.data(), material.base_color.data() + 4);
    // CAD models are painted, not bare metal: glTF's defaults (metallic 1) would render
    // them black in every viewer.
    pbr.metallicFactor = 0.0;
    pbr.roughnessFactor = 0.8;
    if (material.texture) pbr.baseColorTexture.index = add_texture(material.texture);
    gltf_.materials.push_back(std::move(gltf_material));
    return static_cast<int>(gltf_.materials.size() - 1);
  }

  GltfWriteOptions options_;
  tinygltf::Model gltf_;
  std::map<const Texture*, int> texture_index_;
};

bool is_binary_path(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension != ".gltf" && extension != ".glb") {
    throw Error(path.string() + ": cannot write '" + extension + "' files, expected .gltf or .glb");
  }
  return extension == ".glb";
}

}  // namespace

void write_gltf(const Model& model, const std::filesystem::path& path, const GltfWriteOptions& options) {
  const bool binary = is_binary_path(path);
  if (triangle_count(model) == 0) throw Error(path.string() + ": the model to write has no triangles");
  if (!(options.draco_position_tolerance_m > 0.0)) {
    throw Error(path.string() + ": the Draco position tolerance must be > 0, got " +
                std::to_string(options.draco_position_tolerance_m));
  }
  GltfBuilder builder(options);
  for (const Mesh& mesh : model.meshes) {
    check_mesh(mesh, path.string());
    if (!mesh.indices.empty()) builder.add_mesh(mesh);
  }
  std::ostringstream stream;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&builder.model(), stream, !binary, binary)) {
    throw Error(path.string() + ": tinygltf could not serialize the model");
  }
  files::write_file_atomically(path, stream.str());
}

}  // namespace vkloco::mesh
