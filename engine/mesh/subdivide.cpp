#include "vkloco/mesh/subdivide.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <queue>
#include <string>
#include <unordered_map>
#include <unordered_set>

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

using EdgeSet = std::unordered_set<EdgeKey>;

// Vertex v's representative: the first vertex at the same position, so that the two
// sides of a UV or normal seam, and the corners of a triangle soup (as CAD exporters
// write flat-shaded models), share their edges.
std::vector<std::uint32_t> weld_by_position(const Mesh& mesh) {
  std::map<std::array<float, 3>, std::uint32_t> first_at;
  std::vector<std::uint32_t> weld(mesh.positions.size());
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const Eigen::Vector3f& p = mesh.positions[v];
    weld[v] = first_at.try_emplace({p.x(), p.y(), p.z()}, static_cast<std::uint32_t>(v)).first->second;
  }
  return weld;
}

// Edge bisection, longest edge first, of every edge or only of crease and boundary edges.
// Edges are those of the welded surface, so a split halves every triangle on the edge
// whichever copies of its vertices they use, and no cracks or T-junctions appear.
// - Every edge: the edge split is the longest of every triangle that has it, so the new
//   median is at most sqrt(3)/2 of it (Rivara's bound), lengths shrink geometrically and
//   angles stay bounded.
// - Creases only: a crease's halves are creases, the new medians are not. Before a crease
//   is split, the longer interior edges of its triangles are (Rivara's longest-edge
//   propagation). Splitting the crease alone would leave fans of slivers whose long
//   interior edges the lens bends across them, folding them over: measured on the bobbin,
//   thousands of wrong pixels along its thin spoke facets, whatever the crease length.
class EdgeBisection {
 public:
  EdgeBisection(const Mesh& mesh, double max_edge_m, std::size_t max_triangles,
                std::optional<double> crease_angle_rad = std::nullopt)
      : mesh_(mesh), max_edge_m_(max_edge_m), max_triangles_(max_triangles), weld_(weld_by_position(mesh)) {
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      triangles_.push_back({mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]});
      alive_.push_back(true);
    }
    alive_count_ = triangles_.size();
    if (crease_angle_rad) creases_ = find_creases(*crease_angle_rad);
    for (std::uint32_t t = 0; t < triangles_.size(); ++t) register_triangle(t);
  }

  Mesh run() {
    while (!queue_.empty()) {
      const QueuedEdge edge = queue_.top();
      queue_.pop();
      if (creases_) {
        split_longest_first(edge.key);
      } else {
        split_edge(edge.key);
      }
    }
    mesh_.indices.clear();
    for (std::size_t t = 0; t < triangles_.size(); ++t) {
      if (alive_[t]) mesh_.indices.insert(mesh_.indices.end(), triangles_[t].begin(), triangles_[t].end());
    }
    return std::move(mesh_);
  }

 private:
  EdgeKey welded_edge(std::uint32_t a, std::uint32_t b) const { return edge_key(weld_[a], weld_[b]); }

  EdgeKey edge_of(std::uint32_t t, int corner) const {
    return welded_edge(triangles_[t][corner], triangles_[t][(corner + 1) % 3]);
  }

  double length_m(EdgeKey key) const {
    const auto a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key & 0xffffffffu);
    return (mesh_.positions[a] - mesh_.positions[b]).cast<double>().norm();
  }

  // Edges in a strict order, by length and ties by key, so that propagation terminates.
  std::pair<double, EdgeKey> rank(EdgeKey key) const { return {length_m(key), key}; }

  // An edge with two triangles whose normals are within the angle is interior; every
  // other edge (one triangle, several, or a degenerate one) is a crease.
  EdgeSet find_creases(double crease_angle_rad) const {
    std::unordered_map<EdgeKey, std::vector<Eigen::Vector3d>> normals;
    for (std::uint32_t t = 0; t < triangles_.size(); ++t) {
      const Eigen::Vector3d a = mesh_.positions[triangles_[t][0]].cast<double>();
      const Eigen::Vector3d normal = (mesh_.positions[triangles_[t][1]].cast<double>() - a)
                                         .cross(mesh_.positions[triangles_[t][2]].cast<double>() - a);
      for (int c = 0; c < 3; ++c) normals[edge_of(t, c)].push_back(normal);
    }
    const double cos_crease_angle = std::cos(crease_angle_rad);
    EdgeSet creases;
    for (const auto& [key, sides] : normals) {
      const double norms = sides.size() == 2 ? sides[0].norm() * sides[1].norm() : 0.0;
      if (!(norms > 0.0) || sides[0].dot(sides[1]) < cos_crease_angle * norms) creases.insert(key);
    }
    return creases;
  }

  // An interior edge that propagation may split: no crease, so two live triangles, which
  // split_edge() halves together.
  bool propagates(EdgeKey key) const { return !creases_->contains(key) && edge_triangles_.contains(key); }

  // The edge of live triangle t that must be split before `key`, if any.
  std::optional<EdgeKey> longer_interior_edge(std::uint32_t t, EdgeKey key) const {
    EdgeKey longest = key;
    for (int c = 0; c < 3; ++c) {
      if (rank(edge_of(t, c)) > rank(longest)) longest = edge_of(t, c);
    }
    if (longest != key && propagates(longest)) return longest;
    return std::nullopt;
  }

  void split_longest_first(EdgeKey key) {
    for (;;) {
      const auto found = edge_triangles_.find(key);
      if (found == edge_triangles_.end()) return;
      std::optional<EdgeKey> longer;
      for (std::uint32_t t : found->second) {
        if (alive_[t] && !longer) longer = longer_interior_edge(t, key);
      }
      if (!longer) {
        split_edge(key);
        return;
      }
      split_longest_first(*longer);
    }
  }

  void register_triangle(std::uint32_t t) {
    for (int c = 0; c < 3; ++c) {
      const EdgeKey key = edge_of(t, c);
      auto [entry, inserted] = edge_triangles_.try_emplace(key);
      entry->second.push_back(t);
      if (inserted && (!creases_ || creases_->contains(key)) && length_m(key) > max_edge_m_) {
        queue_.push({length_m(key), key});
      }
    }
  }

  // The midpoint vertex of an edge, one per index pair: triangles that share the edge's
  // vertices share the new vertex too, and the sides of a seam keep their own attributes.
  // (a + b) / 2 is symmetric in a and b, so a seam's two copies of an edge get
  // bit-identical midpoints, welded to the first of them.
  std::uint32_t midpoint(std::uint32_t a, std::uint32_t b) {
    const auto [entry, inserted] = midpoints_.try_emplace(edge_key(a, b), 0u);
    if (!inserted) return entry->second;
    entry->second = static_cast<std::uint32_t>(mesh_.positions.size());
    mesh_.positions.push_back((mesh_.positions[a] + mesh_.positions[b]) * 0.5f);
    const Eigen::Vector3f normal = mesh_.normals[a] + mesh_.normals[b];
    mesh_.normals.push_back(normal.norm() > 0.0f ? normal.normalized() : mesh_.normals[a]);
    if (!mesh_.uvs.empty()) mesh_.uvs.push_back((mesh_.uvs[a] + mesh_.uvs[b]) * 0.5f);
    weld_.push_back(welded_midpoints_.try_emplace(welded_edge(a, b), entry->second).first->second);
    return entry->second;
  }

  void split_edge(EdgeKey key) {
    const auto found = edge_triangles_.find(key);
    if (found == edge_triangles_.end()) return;
    const std::vector<std::uint32_t> incident = std::move(found->second);
    edge_triangles_.erase(found);
    for (std::uint32_t t : incident) {
      if (alive_[t]) split_triangle(t, key);
    }
  }

  void split_triangle(std::uint32_t t, EdgeKey key) {
    int c = 0;
    while (c < 3 && edge_of(t, c) != key) ++c;
    if (c == 3) return;  // a triangle registered under an edge it has since lost
    if (alive_count_ + 1 > max_triangles_) {
      throw Error("subdividing mesh '" + mesh_.name + "' to edges of at most " +
                  std::to_string(max_edge_m_) + " m would exceed " + std::to_string(max_triangles_) +
                  " triangles; choose a larger maximum edge length");
    }
    const std::array<std::uint32_t, 3> v = triangles_[t];
    const std::uint32_t first = v[c], second = v[(c + 1) % 3], opposite = v[(c + 2) % 3];
    const std::uint32_t middle = midpoint(first, second);
    if (creases_ && creases_->contains(key)) {
      creases_->insert({welded_edge(first, middle), welded_edge(middle, second)});
    }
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
  std::vector<std::uint32_t> weld_;  // per vertex, its representative
  std::vector<std::array<std::uint32_t, 3>> triangles_;
  std::vector<bool> alive_;
  std::size_t alive_count_ = 0;
  std::unordered_map<EdgeKey, std::vector<std::uint32_t>> edge_triangles_;  // by welded edge
  std::unordered_map<EdgeKey, std::uint32_t> midpoints_;                    // by index pair
  std::unordered_map<EdgeKey, std::uint32_t> welded_midpoints_;             // by welded edge
  std::priority_queue<QueuedEdge> queue_;
  std::optional<EdgeSet> creases_;  // welded edges; nullopt: every edge may be split
};

void require_positive(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw Error(std::string(name) + " must be > 0, got " + std::to_string(value));
  }
}

// Where a segment lies in the working volume: the polar angles of its midpoint's
// direction (off the camera axis, around it) and of its orientation.
struct Placement {
  std::array<double, 4> angles_rad;  // direction off-axis, around; orientation polar, azimuth
};

Eigen::Vector3d unit_vector(double polar_rad, double azimuth_rad) {
  return {std::sin(polar_rad) * std::cos(azimuth_rad), std::sin(polar_rad) * std::sin(azimuth_rad),
          std::cos(polar_rad)};
}

std::optional<double> sagitta_at(const PixelProjection& project, const Placement& placement, double distance_m,
                                 double length_m) {
  const std::array<double, 4>& a = placement.angles_rad;
  const Eigen::Vector3d middle = distance_m * unit_vector(a[0], a[1]);
  const Eigen::Vector3d half = 0.5 * length_m * unit_vector(a[2], a[3]);
  return projected_sagitta_px(project, middle - half, middle + half);
}

// Compass search from `start` for a larger sagitta. The largest lies where the lens bends
// most, at the rim of the view, and there it changes quickly between grid samples.
double refine_worst_sagitta(const PixelProjection& project, Placement best, double worst_px, double distance_m,
                            double length_m) {
  const double degree = std::numbers::pi / 180.0;
  std::array<double, 4> step{0.5 * degree, 5.0 * degree, 5.0 * degree, 5.0 * degree};
  for (int round = 0; round < 1000 && step[0] > 1e-4 * degree; ++round) {
    bool improved = false;
    for (std::size_t k = 0; k < 4; ++k) {
      for (const double sign : {-1.0, 1.0}) {
        Placement trial = best;
        trial.angles_rad[k] += sign * step[k];
        const std::optional<double> sagitta = sagitta_at(project, trial, distance_m, length_m);
        if (sagitta && *sagitta > worst_px) {
          worst_px = *sagitta;
          best = trial;
          improved = true;
        }
      }
    }
    if (!improved) {
      for (double& s : step) s *= 0.5;
    }
  }
  return worst_px;
}

// The worst sagitta of segments of length_m centred at distance_m, over those that
// project of a grid of placements, refined around the grid's worst; throws when none
// projects. The grid: directions 1 deg apart off the camera axis and 10 deg around it (an
// Azure Kinect's lens is radial but for tiny tangential terms), each in 64 orientations
// spread evenly over the half sphere (a Fibonacci lattice; a segment and its reverse are
// the same).
double worst_sagitta_px(const PixelProjection& project, double distance_m, double length_m) {
  constexpr int kOrientations = 64;
  const double degree = std::numbers::pi / 180.0;
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  std::optional<double> worst;
  Placement worst_at{};
  for (int off_axis = 0; off_axis < 90; ++off_axis) {
    for (int around = 0; around < 36; ++around) {
      for (int i = 0; i < kOrientations; ++i) {
        const Placement placement{{(off_axis + 0.5) * degree, around * 10.0 * degree,
                                   std::acos((i + 0.5) / kOrientations), i * golden_angle}};
        const std::optional<double> sagitta = sagitta_at(project, placement, distance_m, length_m);
        if (sagitta && *sagitta > worst.value_or(-1.0)) {
          worst = sagitta;
          worst_at = placement;
        }
      }
    }
  }
  if (!worst) {
    throw Error("no segment of " + std::to_string(length_m) + " m at " + std::to_string(distance_m) +
                " m from the camera projects into its view");
  }
  return refine_worst_sagitta(project, worst_at, *worst, distance_m, length_m);
}

}  // namespace

std::optional<double> projected_sagitta_px(const PixelProjection& project, const Eigen::Vector3d& a_c,
                                           const Eigen::Vector3d& b_c) {
  constexpr int kSteps = 16;
  const std::optional<Eigen::Vector2d> a_px = project(a_c);
  const std::optional<Eigen::Vector2d> b_px = project(b_c);
  if (!a_px || !b_px) return std::nullopt;
  const Eigen::Vector2d chord = *b_px - *a_px;
  const double chord_px = chord.norm();
  double sagitta = 0.0;
  for (int step = 1; step < kSteps; ++step) {
    const std::optional<Eigen::Vector2d> p_px = project(a_c + (b_c - a_c) * (double(step) / kSteps));
    if (!p_px) return std::nullopt;
    const Eigen::Vector2d offset = *p_px - *a_px;
    // A segment along its ray projects to a point: then the deviation is from that point.
    const double distance = chord_px > 0.0 ? std::abs(chord.x() * offset.y() - chord.y() * offset.x()) / chord_px
                                           : offset.norm();
    sagitta = std::max(sagitta, distance);
  }
  return sagitta;
}

double max_crease_edge_for_sagitta(const PixelProjection& project, double nearest_distance_m,
                                   double max_sagitta_px) {
  require_positive(nearest_distance_m, "the nearest working distance (m)");
  require_positive(max_sagitta_px, "the maximum sagitta (pixels)");
  // Longer segments at that distance span a large part of the view, where a bound on
  // edges is no longer about the lens's curvature.
  const double longest_m = nearest_distance_m;
  if (worst_sagitta_px(project, nearest_distance_m, longest_m) <= max_sagitta_px) return longest_m;
  double length_m = 0.01 * longest_m;  // short enough for the quadratic law to hold
  for (int iteration = 0; iteration < 8; ++iteration) {
    const double sagitta = worst_sagitta_px(project, nearest_distance_m, length_m);
    if (std::abs(sagitta - max_sagitta_px) < 1e-3 * max_sagitta_px) break;
    length_m = std::min(longest_m, length_m * std::sqrt(max_sagitta_px / sagitta));
  }
  while (worst_sagitta_px(project, nearest_distance_m, length_m) > max_sagitta_px) length_m *= 0.99;
  return length_m;
}

double max_edge_length_for_camera(double angular_resolution_rad_per_px, double nearest_distance_m,
                                  double max_edge_px) {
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
  return EdgeBisection(mesh, options.max_edge_m, options.max_triangles).run();
}

Model subdivide_long_edges(const Model& model, const SubdivisionOptions& options) {
  Model subdivided;
  for (const Mesh& mesh : model.meshes) subdivided.meshes.push_back(subdivide_long_edges(mesh, options));
  return subdivided;
}

Mesh subdivide_creases(const Mesh& mesh, const CreaseSubdivisionOptions& options) {
  require_positive(options.max_crease_edge_m, "the maximum crease edge length for subdivision (m)");
  if (!(options.crease_angle_rad >= 0.0) || !(options.crease_angle_rad <= std::numbers::pi)) {
    throw Error("the crease angle for subdivision must be in [0, pi] rad, got " +
                std::to_string(options.crease_angle_rad));
  }
  check_mesh(mesh, "subdivision input");
  return EdgeBisection(mesh, options.max_crease_edge_m, options.max_triangles, options.crease_angle_rad).run();
}

Model subdivide_creases(const Model& model, const CreaseSubdivisionOptions& options) {
  Model subdivided;
  for (const Mesh& mesh : model.meshes) subdivided.meshes.push_back(subdivide_creases(mesh, options));
  return subdivided;
}

}  // namespace vkloco::mesh
