#include "enrich/surface_visibility.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

namespace vkloco::slam {
namespace {

Eigen::Vector3i cell_of(const Eigen::Vector3d& point, double voxel_m) {
  return (point / voxel_m).array().floor().cast<int>();
}

}  // namespace

OccupancyGrid::OccupancyGrid(const Eigen::AlignedBox3d& box, double voxel_m)
    : voxel_m_(voxel_m), first_(cell_of(box.min(), voxel_m)) {
  size_ = cell_of(box.max(), voxel_m) - first_ + Eigen::Vector3i::Ones();
  cells_.assign(std::size_t(size_.x()) * std::size_t(size_.y()) * std::size_t(size_.z()), 0);
}

bool OccupancyGrid::occupied(const Eigen::Vector3i& cell) const {
  const Eigen::Vector3i c = cell - first_;
  if ((c.array() < 0).any() || (c.array() >= size_.array()).any()) return false;
  return cells_[(std::size_t(c.z()) * std::size_t(size_.y()) + std::size_t(c.y())) * std::size_t(size_.x()) +
                std::size_t(c.x())] != 0;
}

void OccupancyGrid::mark(const Eigen::Vector3d& point) {
  const Eigen::Vector3i c = cell_of(point, voxel_m_) - first_;
  if ((c.array() < 0).any() || (c.array() >= size_.array()).any()) return;
  cells_[(std::size_t(c.z()) * std::size_t(size_.y()) + std::size_t(c.y())) * std::size_t(size_.x()) +
         std::size_t(c.x())] = 1;
}

bool OccupancyGrid::blocked(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  // Every voxel the segment passes, in order (Amanatides and Woo, "A fast voxel traversal
  // algorithm for ray tracing", 1987), with t in [0, 1] along it.
  const Eigen::Vector3d d = b - a;
  Eigen::Vector3i cell = cell_of(a, voxel_m_);
  const Eigen::Vector3i last = cell_of(b, voxel_m_);
  Eigen::Vector3i step;
  Eigen::Vector3d t_next, t_delta;
  for (int k = 0; k < 3; ++k) {
    step[k] = d[k] > 0.0 ? 1 : (d[k] < 0.0 ? -1 : 0);
    if (step[k] == 0) {
      t_next[k] = t_delta[k] = std::numeric_limits<double>::infinity();
      continue;
    }
    const double boundary_m = (cell[k] + (step[k] > 0 ? 1 : 0)) * voxel_m_;
    t_next[k] = (boundary_m - a[k]) / d[k];
    t_delta[k] = voxel_m_ / std::abs(d[k]);
  }
  while (true) {
    if (occupied(cell)) return true;
    if (cell == last) return false;
    int axis = 0;
    t_next.minCoeff(&axis);
    if (t_next[axis] > 1.0) return false;
    cell[axis] += step[axis];
    t_next[axis] += t_delta[axis];
  }
}

std::vector<Eigen::Vector3d> viewpoint_ring(const Eigen::Vector2d& centre_xy, double radius_m,
                                            double height_m, int count) {
  std::vector<Eigen::Vector3d> ring;
  for (int k = 0; k < count; ++k) {
    const double angle_rad = 2.0 * std::numbers::pi * k / count;
    ring.emplace_back(centre_xy.x() + radius_m * std::cos(angle_rad), centre_xy.y() + radius_m * std::sin(angle_rad),
                      height_m);
  }
  return ring;
}

std::vector<std::uint64_t> visibility_masks(const SurfaceSamples& samples,
                                            std::span<const Eigen::Vector3d> viewpoints,
                                            const OccupancyGrid& occupancy, double max_incidence_rad,
                                            ViewCount count) {
  assert(viewpoints.size() <= 64);
  const double min_cos = std::cos(max_incidence_rad);
  // Farther off the surface than any point of a voxel that the surface passes through.
  const double standoff_m = 2.0 * occupancy.voxel_m();
  std::vector<std::uint64_t> masks(samples.size(), 0);
  struct Facing {
    double cos;  // of the angle between the sight line and the normal, signed
    std::size_t viewpoint;
  };
  std::vector<Facing> facing;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    facing.clear();
    for (std::size_t v = 0; v < viewpoints.size(); ++v) {
      const Eigen::Vector3d to_viewpoint = viewpoints[v] - samples.points[i];
      const double cos = samples.normals[i].dot(to_viewpoint) / to_viewpoint.norm();
      if (std::abs(cos) >= min_cos) facing.push_back({cos, v});
    }
    // Most head-on first: the likeliest to see the sample, which is all ViewCount::any needs.
    std::sort(facing.begin(), facing.end(),
              [](const Facing& l, const Facing& r) { return std::abs(l.cos) > std::abs(r.cos); });
    for (const Facing& f : facing) {
      const Eigen::Vector3d off_surface = samples.points[i] + std::copysign(standoff_m, f.cos) * samples.normals[i];
      // From the surface out: a hidden sample is mostly hidden close to it.
      if (occupancy.blocked(off_surface, viewpoints[f.viewpoint])) continue;
      masks[i] |= std::uint64_t{1} << f.viewpoint;
      if (count == ViewCount::any) break;
    }
  }
  return masks;
}

}  // namespace vkloco::slam
