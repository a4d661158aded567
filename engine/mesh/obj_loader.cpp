#include <charconv>
#include <map>
#include <sstream>
#include <string_view>
#include <tuple>

#include "loaders.hpp"
#include "vkloco/error.hpp"

namespace vkloco::mesh {

namespace {

struct Location {
  const std::string& file;
  std::size_t line = 0;
  std::string prefix() const { return file + ":" + std::to_string(line); }
};

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t at = 0;
  while (at < line.size()) {
    const std::size_t begin = line.find_first_not_of(" \t\r", at);
    if (begin == std::string_view::npos) break;
    const std::size_t end = std::min(line.find_first_of(" \t\r", begin), line.size());
    words.push_back(line.substr(begin, end - begin));
    at = end;
  }
  return words;
}

float parse_float(std::string_view word, const Location& where) {
  float value = 0.0f;
  const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
  if (error != std::errc{} || end != word.data() + word.size()) {
    throw Error(where.prefix() + ": cannot read '" + std::string(word) + "' as a number");
  }
  return value;
}

template <int N>
Eigen::Matrix<float, N, 1> parse_vector(const std::vector<std::string_view>& words, const Location& where) {
  if (words.size() < N + 1) {
    throw Error(where.prefix() + ": '" + std::string(words[0]) + "' needs " + std::to_string(N) + " numbers");
  }
  Eigen::Matrix<float, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = parse_float(words[i + 1], where);
  return v;
}

// An OBJ index: 1-based, or negative to count back from the last element defined so far.
int resolve_index(std::string_view word, std::size_t defined, const char* what, const Location& where) {
  long value = 0;
  const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
  if (error != std::errc{} || end != word.data() + word.size() || value == 0) {
    throw Error(where.prefix() + ": cannot read '" + std::string(word) + "' as a " + what + " index");
  }
  const long resolved = value > 0 ? value - 1 : static_cast<long>(defined) + value;
  if (resolved < 0 || resolved >= static_cast<long>(defined)) {
    throw Error(where.prefix() + ": " + what + " index " + std::string(word) +
                " is out of range, " + std::to_string(defined) + " are defined so far");
  }
  return static_cast<int>(resolved);
}

// Position, UV and normal index of one face corner; -1 where the corner has none.
using Corner = std::tuple<int, int, int>;

struct ObjData {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector2f> uvs;
  std::vector<Eigen::Vector3f> normals;
};

// The triangles of one material; OBJ indexes positions, UVs and normals separately, so
// each distinct corner becomes one vertex.
struct MeshUnderConstruction {
  Mesh mesh;
  std::map<Corner, std::uint32_t> vertex_of_corner;
  bool all_corners_have_uv = true;
  bool all_corners_have_normal = true;
};

Corner parse_corner(std::string_view word, const ObjData& data, const Location& where) {
  const std::size_t slash1 = word.find('/');
  const std::size_t slash2 = slash1 == std::string_view::npos ? slash1 : word.find('/', slash1 + 1);
  const std::string_view v = word.substr(0, slash1);
  const std::string_view vt = slash1 == std::string_view::npos ? std::string_view{}
                                                               : word.substr(slash1 + 1, slash2 - slash1 - 1);
  const std::string_view vn = slash2 == std::string_view::npos ? std::string_view{} : word.substr(slash2 + 1);
  return {resolve_index(v, data.positions.size(), "vertex", where),
          vt.empty() ? -1 : resolve_index(vt, data.uvs.size(), "texture coordinate", where),
          vn.empty() ? -1 : resolve_index(vn, data.normals.size(), "normal", where)};
}

std::uint32_t vertex_for(MeshUnderConstruction& target, const Corner& corner, const ObjData& data) {
  const auto [found, inserted] = target.vertex_of_corner.try_emplace(
      corner, static_cast<std::uint32_t>(target.mesh.positions.size()));
  if (!inserted) return found->second;
  const auto [p, t, n] = corner;
  target.mesh.positions.push_back(data.positions[p]);
  target.all_corners_have_uv = target.all_corners_have_uv && t >= 0;
  target.all_corners_have_normal = target.all_corners_have_normal && n >= 0;
  // OBJ puts v = 0 at the bottom of the image, glTF (and vkloco) at the top.
  target.mesh.uvs.push_back(t >= 0 ? Eigen::Vector2f(data.uvs[t].x(), 1.0f - data.uvs[t].y())
                                   : Eigen::Vector2f::Zero());
  target.mesh.normals.push_back(n >= 0 ? data.normals[n] : Eigen::Vector3f::UnitZ());
  return found->second;
}

// Kd colours by material name from an .mtl library; other material properties do not
// matter to depth rendering.
std::map<std::string, Eigen::Vector4f> read_diffuse_colours(const std::filesystem::path& mtl_path) {
  std::map<std::string, Eigen::Vector4f> colours;
  const std::string text = files::read_file_bytes(mtl_path, "material file");
  const std::string file = mtl_path.string();
  std::istringstream lines(text);
  std::string line;
  std::string current;
  Location where{file, 0};
  while (std::getline(lines, line)) {
    ++where.line;
    const std::vector<std::string_view> words = split_words(line);
    if (words.empty()) continue;
    if (words[0] == "newmtl" && words.size() >= 2) {
      current = std::string(words[1]);
      colours[current] = Eigen::Vector4f(1.0f, 1.0f, 1.0f, 1.0f);
    } else if (words[0] == "Kd" && !current.empty()) {
      colours[current].head<3>() = parse_vector<3>(words, where);
    }
  }
  return colours;
}

Mesh finish_mesh(MeshUnderConstruction& target) {
  Mesh mesh = std::move(target.mesh);
  if (!target.all_corners_have_uv) mesh.uvs.clear();
  // Normals for only some corners cannot be completed consistently: compute them all.
  if (!target.all_corners_have_normal) mesh.normals.clear();
  return mesh;
}

}  // namespace

Model load_obj(const std::filesystem::path& path) {
  const std::string text = files::read_file_bytes(path, "model file");
  const std::string file = path.string();
  ObjData data;
  std::map<std::string, Eigen::Vector4f> colours;
  std::map<std::string, MeshUnderConstruction> meshes_by_material;
  std::vector<std::string> material_order;
  std::string material;
  std::istringstream lines(text);
  std::string line;
  Location where{file, 0};
  while (std::getline(lines, line)) {
    ++where.line;
    const std::vector<std::string_view> words = split_words(line);
    if (words.empty() || words[0].front() == '#') continue;
    const std::string_view keyword = words[0];
    if (keyword == "v") {
      data.positions.push_back(parse_vector<3>(words, where));
    } else if (keyword == "vt") {
      data.uvs.push_back(parse_vector<2>(words, where));
    } else if (keyword == "vn") {
      data.normals.push_back(parse_vector<3>(words, where));
    } else if (keyword == "mtllib" && words.size() >= 2) {
      // Exports often name a library they do not ship; colours are all it could add.
      const std::filesystem::path library = path.parent_path() / std::string(words[1]);
      if (std::filesystem::exists(library)) colours.merge(read_diffuse_colours(library));
    } else if (keyword == "usemtl" && words.size() >= 2) {
      material = std::string(words[1]);
    } else if (keyword == "f") {
      if (words.size() < 4) throw Error(where.prefix() + ": a face needs at least 3 vertices");
      auto [entry, inserted] = meshes_by_material.try_emplace(material);
      if (inserted) material_order.push_back(material);
      MeshUnderConstruction& target = entry->second;
      std::vector<std::uint32_t> polygon;
      for (std::size_t i = 1; i < words.size(); ++i) {
        polygon.push_back(vertex_for(target, parse_corner(words[i], data, where), data));
      }
      // Polygons are triangulated as fans, which is exact for the convex faces CAD exports.
      for (std::size_t i = 1; i + 1 < polygon.size(); ++i) {
        target.mesh.indices.insert(target.mesh.indices.end(), {polygon[0], polygon[i], polygon[i + 1]});
      }
    }
  }
  Model model;
  for (const std::string& name : material_order) {
    Mesh mesh = finish_mesh(meshes_by_material.at(name));
    mesh.name = name.empty() ? path.stem().string() : name;
    if (const auto colour = colours.find(name); colour != colours.end()) {
      mesh.material.base_color = colour->second;
    }
    model.meshes.push_back(std::move(mesh));
  }
  return model;
}

}  // namespace vkloco::mesh
