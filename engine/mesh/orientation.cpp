#include "vkloco/mesh/orientation.hpp"

#include <Eigen/Geometry>
#include <array>
#include <bit>
#include <unordered_map>
#include <vector>

namespace vkloco::mesh {
namespace {

struct PositionHash {
  std::size_t operator()(const std::array<std::uint32_t, 3>& p) const {
    return std::size_t(p[0]) * 73856093u ^ std::size_t(p[1]) * 19349663u ^ std::size_t(p[2]) * 83492791u;
  }
};

// One id per distinct position (bit-exact; -0 and +0 are kept apart, as a mesh writer
// that shares a vertex writes the same bits).
std::vector<std::uint32_t> welded_ids(std::span<const Eigen::Vector3f> positions) {
  std::unordered_map<std::array<std::uint32_t, 3>, std::uint32_t, PositionHash> ids;
  std::vector<std::uint32_t> out(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const std::array<std::uint32_t, 3> key{std::bit_cast<std::uint32_t>(positions[i].x()),
                                           std::bit_cast<std::uint32_t>(positions[i].y()),
                                           std::bit_cast<std::uint32_t>(positions[i].z())};
    out[i] = ids.try_emplace(key, std::uint32_t(ids.size())).first->second;
  }
  return out;
}

}  // namespace

Closure closure(std::span<const Eigen::Vector3f> positions, std::span<const std::uint32_t> indices) {
  const std::vector<std::uint32_t> id = welded_ids(positions);
  // Uses of each undirected edge (low, high) in either direction: a closed, consistently
  // wound surface uses every edge as often one way as the other (once each, or twice
  // each where two closed parts share an edge).
  std::unordered_map<std::uint64_t, std::array<int, 2>> edges;  // forward and backward uses
  double six_volume = 0.0;
  bool any = false;
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    const std::array<std::uint32_t, 3> v{id[indices[t]], id[indices[t + 1]], id[indices[t + 2]]};
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;
    any = true;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = v[std::size_t(k)], b = v[std::size_t((k + 1) % 3)];
      const bool forward = a < b;
      const std::uint64_t key = forward ? (std::uint64_t(a) << 32 | b) : (std::uint64_t(b) << 32 | a);
      ++edges[key][forward ? 0 : 1];
    }
    const Eigen::Vector3d a = positions[indices[t]].cast<double>();
    const Eigen::Vector3d b = positions[indices[t + 1]].cast<double>();
    const Eigen::Vector3d c = positions[indices[t + 2]].cast<double>();
    six_volume += a.dot(b.cross(c));
  }
  if (!any) return Closure::open;
  for (const auto& [key, uses] : edges) {
    if (uses[0] != uses[1]) return Closure::open;
  }
  return six_volume > 0.0 ? Closure::closed_outward : Closure::closed_inward;
}

}  // namespace vkloco::mesh
