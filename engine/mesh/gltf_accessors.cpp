#include "gltf_accessors.hpp"

#include <algorithm>
#include <cstring>

#include "vkloco/error.hpp"

namespace vkloco::mesh {

namespace {

// Where an accessor's elements lie; data is null for an accessor without a buffer view,
// whose elements are all zero by the specification.
struct AccessorLayout {
  const unsigned char* data = nullptr;
  std::size_t stride = 0;
  std::size_t count = 0;
  int components = 0;
  int component_type = 0;
  bool normalized = false;
};

AccessorLayout locate_accessor(const tinygltf::Model& model, int index, const std::string& where) {
  if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size()) {
    throw Error(where + ": accessor " + std::to_string(index) + " does not exist");
  }
  const tinygltf::Accessor& accessor = model.accessors[index];
  if (accessor.sparse.isSparse) {
    throw Error(where + ": accessor " + std::to_string(index) + " is sparse, which is not supported");
  }
  AccessorLayout layout;
  layout.count = accessor.count;
  layout.components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(accessor.type));
  layout.component_type = accessor.componentType;
  layout.normalized = accessor.normalized;
  const int component_size = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(accessor.componentType));
  if (layout.components <= 0 || component_size <= 0) {
    throw Error(where + ": accessor " + std::to_string(index) + " has an invalid type");
  }
  if (accessor.bufferView < 0) return layout;
  if (static_cast<std::size_t>(accessor.bufferView) >= model.bufferViews.size()) {
    throw Error(where + ": accessor " + std::to_string(index) + " names buffer view " +
                std::to_string(accessor.bufferView) + ", which does not exist");
  }
  const tinygltf::BufferView& view = model.bufferViews[accessor.bufferView];
  if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size() ||
      view.byteOffset + view.byteLength > model.buffers[view.buffer].data.size()) {
    throw Error(where + ": buffer view " + std::to_string(accessor.bufferView) +
                " lies outside its buffer");
  }
  const std::size_t element_size = static_cast<std::size_t>(layout.components * component_size);
  layout.stride = view.byteStride != 0 ? view.byteStride : element_size;
  if (layout.count > 0 &&
      accessor.byteOffset + layout.stride * (layout.count - 1) + element_size > view.byteLength) {
    throw Error(where + ": accessor " + std::to_string(index) + " reads past the end of buffer view " +
                std::to_string(accessor.bufferView));
  }
  layout.data = model.buffers[view.buffer].data.data() + view.byteOffset + accessor.byteOffset;
  return layout;
}

template <typename T>
T load_unaligned(const unsigned char* bytes) {
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return value;
}

float component_as_float(const unsigned char* bytes, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return load_unaligned<float>(bytes);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      const float v = load_unaligned<std::uint8_t>(bytes);
      return normalized ? v / 255.0f : v;
    }
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const float v = load_unaligned<std::int8_t>(bytes);
      return normalized ? std::max(v / 127.0f, -1.0f) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      const float v = load_unaligned<std::uint16_t>(bytes);
      return normalized ? v / 65535.0f : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      const float v = load_unaligned<std::int16_t>(bytes);
      return normalized ? std::max(v / 32767.0f, -1.0f) : v;
    }
    default:
      return static_cast<float>(load_unaligned<std::uint32_t>(bytes));
  }
}

template <int N>
std::vector<Eigen::Matrix<float, N, 1>> read_float_accessor(const tinygltf::Model& model, int index,
                                                            const std::string& where) {
  const AccessorLayout layout = locate_accessor(model, index, where);
  if (layout.components != N) {
    throw Error(where + ": accessor " + std::to_string(index) + " has " +
                std::to_string(layout.components) + " components, expected " + std::to_string(N));
  }
  std::vector<Eigen::Matrix<float, N, 1>> values(layout.count, Eigen::Matrix<float, N, 1>::Zero());
  if (layout.data == nullptr) return values;
  const std::size_t component_size = static_cast<std::size_t>(
      tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(layout.component_type)));
  for (std::size_t i = 0; i < layout.count; ++i) {
    for (int c = 0; c < N; ++c) {
      values[i][c] = component_as_float(layout.data + i * layout.stride + c * component_size,
                                        layout.component_type, layout.normalized);
    }
  }
  return values;
}

}  // namespace

std::vector<Eigen::Vector3f> read_vec3_accessor(const tinygltf::Model& model, int index,
                                                const std::string& where) {
  return read_float_accessor<3>(model, index, where);
}

std::vector<Eigen::Vector2f> read_vec2_accessor(const tinygltf::Model& model, int index,
                                                const std::string& where) {
  return read_float_accessor<2>(model, index, where);
}

std::vector<std::uint32_t> read_index_accessor(const tinygltf::Model& model, int index,
                                               const std::string& where) {
  const AccessorLayout layout = locate_accessor(model, index, where);
  if (layout.components != 1) {
    throw Error(where + ": index accessor " + std::to_string(index) + " is not scalar");
  }
  std::vector<std::uint32_t> indices(layout.count, 0);
  if (layout.data == nullptr) return indices;
  for (std::size_t i = 0; i < layout.count; ++i) {
    const unsigned char* bytes = layout.data + i * layout.stride;
    switch (layout.component_type) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: indices[i] = load_unaligned<std::uint8_t>(bytes); break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: indices[i] = load_unaligned<std::uint16_t>(bytes); break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: indices[i] = load_unaligned<std::uint32_t>(bytes); break;
      default:
        throw Error(where + ": index accessor " + std::to_string(index) +
                    " must hold unsigned bytes, shorts or ints");
    }
  }
  return indices;
}

}  // namespace vkloco::mesh
