#include "draco_codec.hpp"

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include <algorithm>
#include <cmath>

#include "vkloco/error.hpp"

namespace vkloco::mesh {

namespace {

// Normals and UVs matter far less than positions (the tracker recomputes normals from
// depth), so fixed bit counts that keep them visually exact are enough.
constexpr int kNormalQuantizationBits = 12;
constexpr int kTexcoordQuantizationBits = 14;
// Draco's quantization is limited to 30 bits.
constexpr int kMaxQuantizationBits = 30;

template <int N>
std::vector<Eigen::Matrix<float, N, 1>> read_draco_attribute(const draco::Mesh& decoded,
                                                             int unique_id, const char* name,
                                                             const std::string& where) {
  const draco::PointAttribute* attribute =
      decoded.GetAttributeByUniqueId(static_cast<std::uint32_t>(unique_id));
  if (attribute == nullptr || attribute->num_components() < N) {
    throw Error(where + ": the Draco buffer has no " + name + " attribute with id " +
                std::to_string(unique_id));
  }
  std::vector<Eigen::Matrix<float, N, 1>> values(decoded.num_points());
  for (draco::PointIndex p(0); p < decoded.num_points(); ++p) {
    if (!attribute->ConvertValue<float>(attribute->mapped_index(p), N, values[p.value()].data())) {
      throw Error(where + ": the Draco " + std::string(name) + " attribute cannot be read as float");
    }
  }
  return values;
}

int position_quantization_bits(const Mesh& mesh, double tolerance_m) {
  const Eigen::AlignedBox3f box = bounding_box(mesh);
  const double range = box.isEmpty() ? 0.0 : static_cast<double>(box.sizes().maxCoeff());
  // Draco spreads the largest extent over 2^bits - 1 steps and rounds each coordinate to
  // the nearest one: at most half a step per axis, sqrt(3) / 2 steps in 3-D.
  int bits = 1;
  while (bits < kMaxQuantizationBits &&
         range / (std::ldexp(1.0, bits) - 1.0) * std::sqrt(3.0) / 2.0 > tolerance_m) {
    ++bits;
  }
  return bits;
}

template <int N>
int add_draco_attribute(draco::Mesh& target, draco::GeometryAttribute::Type type,
                        const std::vector<Eigen::Matrix<float, N, 1>>& values) {
  draco::GeometryAttribute attribute;
  attribute.Init(type, nullptr, N, draco::DT_FLOAT32, false, sizeof(float) * N, 0);
  const int id = target.AddAttribute(attribute, true, static_cast<std::uint32_t>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) {
    target.attribute(id)->SetAttributeValue(draco::AttributeValueIndex(static_cast<std::uint32_t>(i)),
                                            values[i].data());
  }
  return static_cast<int>(target.attribute(id)->unique_id());
}

}  // namespace

Mesh decode_draco_mesh(std::span<const std::uint8_t> bytes, const DracoAttributeIds& ids,
                       const std::string& where) {
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  draco::Decoder decoder;
  auto decoded_or = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded_or.ok()) {
    throw Error(where + ": the Draco buffer does not decode: " +
                decoded_or.status().error_msg_string());
  }
  const std::unique_ptr<draco::Mesh> decoded = std::move(decoded_or).value();
  if (decoded == nullptr || decoded->num_faces() == 0) {
    throw Error(where + ": the Draco buffer holds no triangles");
  }
  if (ids.position < 0) {
    throw Error(where + ": the KHR_draco_mesh_compression attributes name no POSITION");
  }
  Mesh mesh;
  mesh.positions = read_draco_attribute<3>(*decoded, ids.position, "POSITION", where);
  if (ids.normal >= 0) mesh.normals = read_draco_attribute<3>(*decoded, ids.normal, "NORMAL", where);
  if (ids.texcoord >= 0) {
    mesh.uvs = read_draco_attribute<2>(*decoded, ids.texcoord, "TEXCOORD_0", where);
  }
  mesh.indices.reserve(decoded->num_faces() * 3);
  for (draco::FaceIndex f(0); f < decoded->num_faces(); ++f) {
    for (const draco::PointIndex& corner : decoded->face(f)) mesh.indices.push_back(corner.value());
  }
  return mesh;
}

DracoPayload encode_draco_mesh(const Mesh& mesh, double position_tolerance_m) {
  draco::Mesh source;
  source.set_num_points(static_cast<std::uint32_t>(mesh.positions.size()));
  DracoPayload payload;
  payload.ids.position = add_draco_attribute<3>(source, draco::GeometryAttribute::POSITION, mesh.positions);
  payload.ids.normal = add_draco_attribute<3>(source, draco::GeometryAttribute::NORMAL, mesh.normals);
  if (!mesh.uvs.empty()) {
    payload.ids.texcoord = add_draco_attribute<2>(source, draco::GeometryAttribute::TEX_COORD, mesh.uvs);
  }
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    source.AddFace({draco::PointIndex(mesh.indices[t]), draco::PointIndex(mesh.indices[t + 1]),
                    draco::PointIndex(mesh.indices[t + 2])});
  }
  draco::Encoder encoder;
  encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION,
                                   position_quantization_bits(mesh, position_tolerance_m));
  encoder.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, kNormalQuantizationBits);
  encoder.SetAttributeQuantization(draco::GeometryAttribute::TEX_COORD, kTexcoordQuantizationBits);
  draco::EncoderBuffer encoded;
  const draco::Status status = encoder.EncodeMeshToBuffer(source, &encoded);
  if (!status.ok()) {
    throw Error("Draco cannot compress mesh '" + mesh.name + "': " + status.error_msg_string());
  }
  payload.bytes.assign(encoded.data(), encoded.data() + encoded.size());
  return payload;
}

}  // namespace vkloco::mesh
