#include "enrich/surface_samples.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace vkloco::slam {
namespace {

using VoxelKey = std::array<std::int64_t, 3>;

struct VoxelKeyHash {
  std::size_t operator()(const VoxelKey& key) const {
    // The usual spatial hash's large primes (Teschner et al. 2003).
    return static_cast<std::size_t>(key[0] * 73856093 ^ key[1] * 19349663 ^ key[2] * 83492791);
  }
};

VoxelKey voxel_of(const Eigen::Vector3d& point, double voxel_m) {
  return {static_cast<std::int64_t>(std::floor(point.x() / voxel_m)),
          static_cast<std::int64_t>(std::floor(point.y() / voxel_m)),
          static_cast<std::int64_t>(std::floor(point.z() / voxel_m))};
}

// Appends the samples of triangle (a, b, c), counter-clockwise.
void sample_triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                     double spacing_m, SurfaceSamples& out) {
  const Eigen::Vector3d cross = (b - a).cross(c - a);
  if (cross.norm() < 1e-12) return;
  const Eigen::Vector3d normal = cross.normalized();
  // The grid runs along the two edges at the largest angle (the one opposite the longest
  // edge), so that its cells are never long slivers. Rotating (a, b, c) keeps the winding.
  const std::array<Eigen::Vector3d, 3> v{a, b, c};
  const std::array<double, 3> opposite{(b - c).squaredNorm(), (c - a).squaredNorm(), (a - b).squaredNorm()};
  const auto apex = static_cast<std::size_t>(std::max_element(opposite.begin(), opposite.end()) - opposite.begin());
  const Eigen::Vector3d& origin = v[apex];
  const Eigen::Vector3d e1 = v[(apex + 1) % 3] - origin;
  const Eigen::Vector3d e2 = v[(apex + 2) % 3] - origin;
  const int n1 = std::max(1, static_cast<int>(std::ceil(e1.norm() / spacing_m)));
  const int n2 = std::max(1, static_cast<int>(std::ceil(e2.norm() / spacing_m)));
  for (int i = 0; i < n1; ++i) {
    const double s = (i + 0.5) / n1;
    for (int j = 0; j < n2; ++j) {
      const double t = (j + 0.5) / n2;
      if (s + t > 1.0) break;
      out.points.push_back(origin + s * e1 + t * e2);
      out.normals.push_back(normal);
    }
  }
}

}  // namespace

double surface_area_m2(const mesh::Model& model) {
  double area_m2 = 0.0;
  for (const mesh::Mesh& m : model.meshes) {
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
      const Eigen::Vector3d a = m.positions[m.indices[t]].cast<double>();
      const Eigen::Vector3d b = m.positions[m.indices[t + 1]].cast<double>();
      const Eigen::Vector3d c = m.positions[m.indices[t + 2]].cast<double>();
      area_m2 += 0.5 * (b - a).cross(c - a).norm();
    }
  }
  return area_m2;
}

SurfaceSamples sample_surface(const mesh::Model& model, double spacing_m) {
  SurfaceSamples samples;
  for (const mesh::Mesh& m : model.meshes) {
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
      sample_triangle(m.positions[m.indices[t]].cast<double>(), m.positions[m.indices[t + 1]].cast<double>(),
                      m.positions[m.indices[t + 2]].cast<double>(), spacing_m, samples);
    }
  }
  return samples;
}

SurfaceSamples select_per_voxel(const SurfaceSamples& samples, double voxel_m) {
  struct Choice {
    std::size_t index;
    double centre_distance2;
  };
  std::unordered_map<VoxelKey, Choice, VoxelKeyHash> chosen;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const VoxelKey key = voxel_of(samples.points[i], voxel_m);
    const Eigen::Vector3d corner{static_cast<double>(key[0]), static_cast<double>(key[1]), static_cast<double>(key[2])};
    const Eigen::Vector3d centre = (corner + Eigen::Vector3d::Constant(0.5)) * voxel_m;
    const double d2 = (samples.points[i] - centre).squaredNorm();
    const auto [it, added] = chosen.try_emplace(key, Choice{i, d2});
    // Ties go to the first sample, so that the choice never depends on the hash's order.
    if (!added && d2 < it->second.centre_distance2) it->second = {i, d2};
  }
  std::vector<std::pair<VoxelKey, std::size_t>> ordered;
  ordered.reserve(chosen.size());
  for (const auto& [key, choice] : chosen) ordered.emplace_back(key, choice.index);
  std::sort(ordered.begin(), ordered.end());
  SurfaceSamples out;
  out.points.reserve(ordered.size());
  out.normals.reserve(ordered.size());
  for (const auto& [key, index] : ordered) {
    out.points.push_back(samples.points[index]);
    out.normals.push_back(samples.normals[index]);
  }
  return out;
}

SurfaceSamples transformed(const SurfaceSamples& samples, const Eigen::Isometry3d& a_T_m) {
  SurfaceSamples out;
  out.points.reserve(samples.size());
  out.normals.reserve(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    out.points.push_back(a_T_m * samples.points[i]);
    out.normals.push_back(a_T_m.linear() * samples.normals[i]);
  }
  return out;
}

SurfaceSamples selected(const SurfaceSamples& samples, const std::vector<bool>& keep) {
  SurfaceSamples out;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!keep[i]) continue;
    out.points.push_back(samples.points[i]);
    out.normals.push_back(samples.normals[i]);
  }
  return out;
}

}  // namespace vkloco::slam
