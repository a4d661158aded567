#include "vkloco/mesh/subdivide.hpp"

#include <array>
#include <cmath>
#include <queue>
#include <string>
#include <unordered_map>

#include "vkloco/error.hpp"

namespace vkloco::mesh {

namespace {

using EdgeKey = std::uint64_t;

EdgeKey edge_key(std::uint32_t a, std::uint32_t b) {
  return a < b ? (EdgeKey{a} << 32) | b : (EdgeKey{b} << 32) | a;
}

struct QueuedEdge {
  double length_m;
  EdgeKey key;
  // Longest first; ties by key, so that the result does not depend on hashing order.
  bool operator<(const QueuedEdge& other) const {
    return length_m != other.length_m ? length_m < other.length_m : key > other.key;
  }
};

// Longest-edge bisection of the whole mesh, longest edge first. Because the edge split
// is the longest of every triangle that has it, the new median is at most sqrt(3)/2 of
// it (Rivara's bound), so lengths shrink geometrically and angles stay bounded. Splitting
// an edge depends only on its own length, which is what makes the result crack-free
// across seams and meshes.
class EdgeBisection {
 public:
  EdgeBisection(const Mesh& mesh, const SubdivisionOptions& options)
      : mesh_(mesh), max_edge_m_(options.max_edge_m), max_triangles_(options.max_triangles) {
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      triangles_.push_back({mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]});
      alive_.push_back(true);
      register_triangle(static_cast<std::uint32_t>(triangles_.size() - 1));
    }
    alive_count_ = triangles_.size();
  }

  Mesh run() {
    while (!queue_.empty()) {
      const QueuedEdge edge = queue_.top();
      queue_.pop();
      split_edge(edge.key);
    }
    mesh_.indices.clear();
    for (std::size_t t = 0; t < triangles_.size(); ++t) {
      if (alive_[t]) mesh_.indices.insert(mesh_.indices.end(), triangles_[t].begin(), triangles_[t].end());
    }
    return std::move(mesh_);
  }

 private:
  double length_m(std::uint32_t a, std::uint32_t b) const {
    return (mesh_.positions[a] - mesh_.positions[b]).cast<double>().norm();
  }

  void register_edge(std::uint32_t a, std::uint32_t b, std::uint32_t triangle) {
    const EdgeKey key = edge_key(a, b);
    auto [entry, inserted] = edge_triangles_.try_emplace(key);
    entry->second.push_back(triangle);
    if (inserted) {
      const double length = length_m(a, b);
      if (length > max_edge_m_) queue_.push({length, key});
    }
  }

  void register_triangle(std::uint32_t t) {
    const std::array<std::uint32_t, 3>& v = triangles_[t];
    for (int c = 0; c < 3; ++c) register_edge(v[c], v[(c + 1) % 3], t);
  }

  // The midpoint vertex of an edge, one per index pair: triangles that share the edge's
  // vertices share the new vertex too. (a + b) / 2 is symmetric in a and b, so a seam's
  // two copies of an edge get bit-identical midpoints.
  std::uint32_t midpoint(std::uint32_t a, std::uint32_t b) {
    const auto [entry, inserted] = midpoints_.try_emplace(edge_key(a, b), 0u);
    if (!inserted) return entry->second;
    entry->second = static_cast<std::uint32_t>(mesh_.positions.size());
    mesh_.positions.push_back((mesh_.positions[a] + mesh_.positions[b]) * 0.5f);
    const Eigen::Vector3f normal = mesh_.normals[a] + mesh_.normals[b];
    mesh_.normals.push_back(normal.norm() > 0.0f ? normal.normalized() : mesh_.normals[a]);
    if (!mesh_.uvs.empty()) mesh_.uvs.push_back((mesh_.uvs[a] + mesh_.uvs[b]) * 0.5f);
    return entry->second;
  }

  void split_edge(EdgeKey key) {
    const auto found = edge_triangles_.find(key);
    if (found == edge_triangles_.end()) return;
    const std::vector<std::uint32_t> incident = std::move(found->second);
    edge_triangles_.erase(found);
    const auto a = static_cast<std::uint32_t>(key >> 32);
    const auto b = static_cast<std::uint32_t>(key & 0xffffffffu);
    for (std::uint32_t t : incident) {
      if (alive_[t]) split_triangle(t, a, b);
    }
  }

  void split_triangle(std::uint32_t t, std::uint32_t a, std::uint32_t b) {
    const std::array<std::uint32_t, 3> v = triangles_[t];
    int c = 0;
    while (c < 3 && edge_key(v[c], v[(c + 1) % 3]) != edge_key(a, b)) ++c;
    if (c == 3) return;  // a triangle registered under an edge it has since lost
    if (alive_count_ + 1 > max_triangles_) {
      throw Error("subdividing mesh '" + mesh_.name + "' to edges of at most " +
                  std::to_string(max_edge_m_) + " m would exceed " + std::to_string(max_triangles_) +
                  " triangles; choose a larger maximum edge length");
    }
    const std::uint32_t first = v[c], second = v[(c + 1) % 3], opposite = v[(c + 2) % 3];
    const std::uint32_t middle = midpoint(first, second);
    // Both halves keep the parent's corner order, hence its orientation.
    alive_[t] = false;
    triangles_.push_back({first, middle, opposite});
    triangles_.push_back({middle, second, opposite});
    alive_.insert(alive_.end(), {true, true});
    ++alive_count_;
    register_triangle(static_cast<std::uint32_t>(triangles_.size() - 2));
    register_triangle(static_cast<std::uint32_t>(triangles_.size() - 1));
  }

  Mesh mesh_;
  double max_edge_m_;
  std::size_t max_triangles_;
  std::vector<std::array<std::uint32_t, 3>> triangles_;
  std::vector<bool> alive_;
  std::size_t alive_count_ = 0;
  std::unordered_map<EdgeKey, std::vector<std::uint32_t>> edge_triangles_;
  std::unordered_map<EdgeKey, std::uint32_t> midpoints_;
  std::priority_queue<QueuedEdge> queue_;
};

}  // namespace

double max_edge_length_for_camera(double angular_resolution_rad_per_px, double nearest_distance_m,
                                  double max_edge_px) {
  const auto require_positive = [](double value, const char* name) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw Error(std::string(name) + " must be > 0, got " + std::to_string(value));
    }
  };
  require_positive(angular_resolution_rad_per_px, "the angular resolution (rad/pixel)");
  require_positive(nearest_distance_m, "the nearest working distance (m)");
  require_positive(max_edge_px, "the maximum projected edge length (pixels)");
  // An edge facing the camera at distance d and centred on the ray spans 2 atan(L / 2d),
  // the most it can span at that distance; farther or tilted edges span less.
  return 2.0 * nearest_distance_m * std::tan(0.5 * max_edge_px * angular_resolution_rad_per_px);
}

Mesh subdivide_long_edges(const Mesh& mesh, const SubdivisionOptions& options) {
  if (!(options.max_edge_m > 0.0) || !std::isfinite(options.max_edge_m)) {
    throw Error("the maximum edge length for subdivision must be > 0 m, got " +
                std::to_string(options.max_edge_m));
  }
  check_mesh(mesh, "subdivision input");
  return EdgeBisection(mesh, options).run();
}

Model subdivide_long_edges(const Model& model, const SubdivisionOptions& options) {
  Model subdivided;
  for (const Mesh& mesh : model.meshes) subdivided.meshes.push_back(subdivide_long_edges(mesh, options));
  return subdivided;
}

}  // namespace vkloco::mesh
