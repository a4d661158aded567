#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <sstream>

#include "loaders.hpp"
#include "vkloco/error.hpp"

namespace vkloco::mesh {

namespace {

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };
enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float32;
  bool is_list = false;
  PlyType count_type = PlyType::UInt8;
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  std::size_t data_offset = 0;
};

std::optional<PlyType> type_from_name(const std::string& name) {
  if (name == "char" || name == "int8") return PlyType::Int8;
  if (name == "uchar" || name == "uint8") return PlyType::UInt8;
  if (name == "short" || name == "int16") return PlyType::Int16;
  if (name == "ushort" || name == "uint16") return PlyType::UInt16;
  if (name == "int" || name == "int32") return PlyType::Int32;
  if (name == "uint" || name == "uint32") return PlyType::UInt32;
  if (name == "float" || name == "float32") return PlyType::Float32;
  if (name == "double" || name == "float64") return PlyType::Float64;
  return std::nullopt;
}

PlyType parse_type(const std::string& name, const std::string& file) {
  const std::optional<PlyType> type = type_from_name(name);
  if (!type) throw Error(file + ": unknown PLY property type '" + name + "'");
  return *type;
}

PlyFormat parse_format(const std::string& name, const std::string& file) {
  if (name == "ascii") return PlyFormat::Ascii;
  if (name == "binary_little_endian") return PlyFormat::BinaryLittleEndian;
  if (name == "binary_big_endian") return PlyFormat::BinaryBigEndian;
  throw Error(file + ": unknown PLY format '" + name +
              "', expected ascii, binary_little_endian or binary_big_endian");
}

PlyHeader parse_header(const std::string& bytes, const std::string& file) {
  const std::size_t end = bytes.find("end_header");
  if (bytes.rfind("ply", 0) != 0 || end == std::string::npos) {
    throw Error(file + ": not a PLY file, expected 'ply' ... 'end_header'");
  }
  PlyHeader header;
  const std::size_t newline = bytes.find('\n', end);
  header.data_offset = newline == std::string::npos ? bytes.size() : newline + 1;
  std::istringstream lines(bytes.substr(0, end));
  std::string line;
  bool has_format = false;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "format") {
      std::string format;
      words >> format;
      header.format = parse_format(format, file);
      has_format = true;
    } else if (keyword == "element") {
      PlyElement element;
      std::string count;
      if (!(words >> element.name >> count)) throw Error(file + ": malformed PLY line '" + line + "'");
      // Digits only: istream's unsigned extraction reads "-1" as the largest size_t.
      const auto [stop, error] = std::from_chars(count.data(), count.data() + count.size(), element.count);
      if (error != std::errc{} || stop != count.data() + count.size()) {
        throw Error(file + ": the PLY element '" + element.name + "' has the count '" + count +
                    "', expected a whole number of records");
      }
      header.elements.push_back(element);
    } else if (keyword == "property") {
      if (header.elements.empty()) throw Error(file + ": PLY property before any element");
      PlyProperty property;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type;
        words >> count_type >> type;
        property.is_list = true;
        property.count_type = parse_type(count_type, file);
      }
      property.type = parse_type(type, file);
      if (!(words >> property.name)) throw Error(file + ": malformed PLY line '" + line + "'");
      header.elements.back().properties.push_back(property);
    }
  }
  if (!has_format) throw Error(file + ": the PLY header has no format line");
  return header;
}

std::size_t size_of(PlyType type) {
  switch (type) {
    case PlyType::Int8: case PlyType::UInt8: return 1;
    case PlyType::Int16: case PlyType::UInt16: return 2;
    case PlyType::Int32: case PlyType::UInt32: case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 0;
}

// Reads PLY values one at a time in the file's format; every value is returned as a
// double, which holds all PLY types exactly.
class PlyValueReader {
 public:
  PlyValueReader(std::string_view data, PlyFormat format, const std::string& file)
      : data_(data), format_(format), file_(file) {}

  const std::string& file() const { return file_; }

  double read(PlyType type, const std::string& context) {
    return format_ == PlyFormat::Ascii ? read_ascii(context) : read_binary(type, context);
  }

 private:
  double read_ascii(const std::string& context) {
    const std::size_t begin = data_.find_first_not_of(" \t\r\n", at_);
    if (begin == std::string_view::npos) throw truncated(context);
    const std::size_t end = std::min(data_.find_first_of(" \t\r\n", begin), data_.size());
    double value = 0.0;
    const auto [stop, error] = std::from_chars(data_.data() + begin, data_.data() + end, value);
    if (error != std::errc{} || stop != data_.data() + end) {
      throw Error(file_ + ": cannot read '" + std::string(data_.substr(begin, end - begin)) +
                  "' as a number in " + context);
    }
    at_ = end;
    return value;
  }

  double read_binary(PlyType type, const std::string& context) {
    const std::size_t size = size_of(type);
    if (at_ + size > data_.size()) throw truncated(context);
    unsigned char bytes[8];
    std::memcpy(bytes, data_.data() + at_, size);
    at_ += size;
    const bool file_is_little = format_ == PlyFormat::BinaryLittleEndian;
    if (file_is_little != (std::endian::native == std::endian::little)) std::reverse(bytes, bytes + size);
    switch (type) {
      case PlyType::Int8: return as<std::int8_t>(bytes);
      case PlyType::UInt8: return as<std::uint8_t>(bytes);
      case PlyType::Int16: return as<std::int16_t>(bytes);
      case PlyType::UInt16: return as<std::uint16_t>(bytes);
      case PlyType::Int32: return as<std::int32_t>(bytes);
      case PlyType::UInt32: return as<std::uint32_t>(bytes);
      case PlyType::Float32: return as<float>(bytes);
      case PlyType::Float64: return as<double>(bytes);
    }
    return 0.0;
  }

  template <typename T>
  static double as(const unsigned char* bytes) {
    T value;
    std::memcpy(&value, bytes, sizeof(T));
    return static_cast<double>(value);
  }

  Error truncated(const std::string& context) const {
    return Error(file_ + ": the PLY data ends early, in " + context);
  }

  std::string_view data_;
  PlyFormat format_;
  const std::string& file_;
  std::size_t at_ = 0;
};

// Longer lists only come from corrupt files; refusing them keeps a bad count from
// running through the rest of the data.
constexpr double kMaxListLength = 1 << 16;

// A list's count or a vertex index as the file gave it: every value reads as a double,
// so it may be NaN, huge or fractional, which no cast to an integer type may meet.
bool is_whole_in(double value, double min, double max) {
  return value >= min && value <= max && value == std::floor(value);
}

std::string value_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

// One element's scalar properties by position; list properties are read and returned
// separately (only faces have one that matters).
struct PlyRecord {
  std::vector<double> scalars;
  std::vector<double> list;
};

PlyRecord read_record(PlyValueReader& reader, const PlyElement& element, std::size_t index,
                      const std::string& list_name) {
  const std::string context = "element '" + element.name + "' " + std::to_string(index);
  PlyRecord record;
  for (const PlyProperty& property : element.properties) {
    if (!property.is_list) {
      record.scalars.push_back(reader.read(property.type, context));
      continue;
    }
    record.scalars.push_back(0.0);
    const double count = reader.read(property.count_type, context);
    if (!is_whole_in(count, 0.0, kMaxListLength)) {
      throw Error(reader.file() + ": a PLY list of " + value_text(count) + " items in " + context +
                  ", expected a whole number from 0 to " + value_text(kMaxListLength));
    }
    for (std::size_t i = 0; i < static_cast<std::size_t>(count); ++i) {
      const double value = reader.read(property.type, context);
      if (property.name == list_name) record.list.push_back(value);
    }
  }
  return record;
}

int property_slot(const PlyElement& element, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    for (std::size_t i = 0; i < element.properties.size(); ++i) {
      if (element.properties[i].name == name && !element.properties[i].is_list) return static_cast<int>(i);
    }
  }
  return -1;
}

// Where each vertex property sits in a record; -1: absent.
struct VertexSlots {
  int x = -1, y = -1, z = -1, nx = -1, ny = -1, nz = -1, u = -1, v = -1;
};

VertexSlots vertex_slots(const PlyElement& vertex, const std::string& file) {
  const VertexSlots slots{property_slot(vertex, {"x"}),  property_slot(vertex, {"y"}),
                          property_slot(vertex, {"z"}),  property_slot(vertex, {"nx"}),
                          property_slot(vertex, {"ny"}), property_slot(vertex, {"nz"}),
                          property_slot(vertex, {"u", "s", "texture_u"}),
                          property_slot(vertex, {"v", "t", "texture_v"})};
  if (slots.x < 0 || slots.y < 0 || slots.z < 0) {
    throw Error(file + ": the PLY vertex element has no x, y and z properties");
  }
  return slots;
}

void add_vertex(Mesh& mesh, const PlyRecord& record, const VertexSlots& slots) {
  const auto value = [&](int slot) { return static_cast<float>(record.scalars[slot]); };
  mesh.positions.emplace_back(value(slots.x), value(slots.y), value(slots.z));
  if (slots.nx >= 0 && slots.ny >= 0 && slots.nz >= 0) {
    mesh.normals.emplace_back(value(slots.nx), value(slots.ny), value(slots.nz));
  }
  if (slots.u >= 0 && slots.v >= 0) {
    // PLY exporters write OpenGL texture coordinates (v = 0 at the bottom); vkloco uses
    // glTF's (v = 0 at the top).
    mesh.uvs.emplace_back(value(slots.u), 1.0f - value(slots.v));
  }
}

void add_face(Mesh& mesh, const PlyRecord& record, std::size_t face, std::size_t vertex_count,
              const std::string& file) {
  if (record.list.size() < 3) {
    throw Error(file + ": PLY face " + std::to_string(face) + " has " +
                std::to_string(record.list.size()) + " vertices, expected at least 3");
  }
  std::vector<std::uint32_t> polygon;
  for (double index : record.list) {
    if (!is_whole_in(index, 0.0, static_cast<double>(vertex_count) - 1.0)) {
      throw Error(file + ": PLY face " + std::to_string(face) + " index " + value_text(index) +
                  " is out of range, the file has " + std::to_string(vertex_count) + " vertices");
    }
    polygon.push_back(static_cast<std::uint32_t>(index));
  }
  // Polygons are triangulated as fans, which is exact for the convex faces CAD exports.
  for (std::size_t i = 1; i + 1 < polygon.size(); ++i) {
    mesh.indices.insert(mesh.indices.end(), {polygon[0], polygon[i], polygon[i + 1]});
  }
}

std::string face_list_name(const PlyElement& face, const std::string& file) {
  for (const PlyProperty& property : face.properties) {
    if (property.is_list && (property.name == "vertex_indices" || property.name == "vertex_index")) {
      return property.name;
    }
  }
  throw Error(file + ": the PLY face element has no vertex_indices list");
}

std::size_t vertex_count(const PlyHeader& header) {
  for (const PlyElement& element : header.elements) {
    if (element.name == "vertex") return element.count;
  }
  return 0;
}

}  // namespace

Model load_ply(const std::filesystem::path& path) {
  const std::string bytes = files::read_file_bytes(path, "model file");
  const std::string file = path.string();
  const PlyHeader header = parse_header(bytes, file);
  PlyValueReader reader(std::string_view(bytes).substr(header.data_offset), header.format, file);
  const std::size_t vertices = vertex_count(header);
  Mesh mesh;
  mesh.name = path.stem().string();
  for (const PlyElement& element : header.elements) {
    const bool is_vertex = element.name == "vertex";
    const bool is_face = element.name == "face";
    const VertexSlots slots = is_vertex ? vertex_slots(element, file) : VertexSlots{};
    const std::string list_name = is_face ? face_list_name(element, file) : "";
    // Records without properties hold no data; counting through them would only take time
    // (up to 2^64 records for a count of "-1", found by fuzz/ply.cpp).
    if (element.properties.empty()) continue;
    for (std::size_t i = 0; i < element.count; ++i) {
      const PlyRecord record = read_record(reader, element, i, list_name);
      if (is_vertex) add_vertex(mesh, record, slots);
      if (is_face) add_face(mesh, record, i, vertices, file);
    }
  }
  Model model;
  model.meshes.push_back(std::move(mesh));
  return model;
}

}  // namespace vkloco::mesh
