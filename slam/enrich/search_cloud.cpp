#include "enrich/search_cloud.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>

namespace vkloco::slam {
namespace {

Eigen::Vector3i cube_of(const Eigen::Vector3d& point, double edge_m) {
  return (point / edge_m).array().floor().cast<int>();
}

}  // namespace

SearchCloud::SearchCloud(std::vector<Eigen::Vector3d> points, std::vector<Eigen::Vector3d> normals,
                         double max_distance_m)
    : points_(std::move(points)), normals_(std::move(normals)), edge_m_(max_distance_m) {
  assert(max_distance_m > 0.0);
  std::vector<std::uint64_t> keys(points_.size());
  for (std::size_t i = 0; i < points_.size(); ++i) keys[i] = key(cube_of(points_[i], edge_m_));
  order_.resize(points_.size());
  std::iota(order_.begin(), order_.end(), 0u);
  // Stable: within a cube the points keep their order, which makes ties go to the first.
  std::stable_sort(order_.begin(), order_.end(), [&](std::uint32_t l, std::uint32_t r) { return keys[l] < keys[r]; });
  for (std::uint32_t begin = 0; begin < order_.size();) {
    std::uint32_t end = begin + 1;
    while (end < order_.size() && keys[order_[end]] == keys[order_[begin]]) ++end;
    cubes_.emplace(keys[order_[begin]], std::make_pair(begin, end));
    begin = end;
  }
}

std::uint64_t SearchCloud::key(const Eigen::Vector3i& cube) const {
  // 21 bits per axis: +-10^6 cubes, 20 km at 2 cm.
  const auto bits = [](int c) { return std::uint64_t(std::uint32_t(c + (1 << 20)) & 0x1fffffu); };
  return bits(cube.x()) | bits(cube.y()) << 21 | bits(cube.z()) << 42;
}

int SearchCloud::nearest(const Eigen::Vector3d& query, double max_distance_m) const {
  assert(max_distance_m <= edge_m_);
  // The ball around the query reaches the neighbouring cube only on the side of the cube's
  // centre that the query is on.
  const Eigen::Vector3d scaled = query / edge_m_;
  const Eigen::Vector3i cube = scaled.array().floor().cast<int>();
  Eigen::Vector3i side;
  for (int k = 0; k < 3; ++k) side[k] = scaled[k] - cube[k] < 0.5 ? -1 : 1;
  const double max_d2 = max_distance_m * max_distance_m;
  double best_d2 = max_d2;
  int best = -1;
  for (int dz = 0; dz < 2; ++dz) {
    for (int dy = 0; dy < 2; ++dy) {
      for (int dx = 0; dx < 2; ++dx) {
        const auto it = cubes_.find(key(cube + Eigen::Vector3i(dx * side.x(), dy * side.y(), dz * side.z())));
        if (it == cubes_.end()) continue;
        for (std::uint32_t k = it->second.first; k < it->second.second; ++k) {
          const std::uint32_t i = order_[k];
          const double d2 = (points_[i] - query).squaredNorm();
          if (d2 > max_d2 || (best >= 0 && (d2 > best_d2 || (d2 == best_d2 && int(i) > best)))) continue;
          {
            best_d2 = d2;
            best = int(i);
          }
        }
      }
    }
  }
  return best;
}

}  // namespace vkloco::slam
