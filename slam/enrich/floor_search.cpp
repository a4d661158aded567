#include "enrich/floor_search.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

#include <Eigen/Geometry>

namespace vkloco::slam {
namespace {

double wrapped_rad(double angle_rad) { return std::remainder(angle_rad, 2.0 * std::numbers::pi); }

// The cells of edge cell_m that hold a map point, each marked with its 26 neighbours, on
// a box around the points.
class DilatedOccupancy {
 public:
  DilatedOccupancy(const std::vector<Eigen::Vector3d>& points, double cell_m) : cell_m_(cell_m) {
    Eigen::AlignedBox3d box;
    for (const Eigen::Vector3d& p : points) box.extend(p);
    origin_ = box.min() - Eigen::Vector3d::Constant(cell_m);  // room for the neighbours
    for (int axis = 0; axis < 3; ++axis) {
      size_[axis] = static_cast<int>(std::floor((box.max()[axis] - origin_[axis]) / cell_m)) + 2;
    }
    cells_.assign(std::size_t(size_[0]) * std::size_t(size_[1]) * std::size_t(size_[2]), 0);
    for (const Eigen::Vector3d& p : points) {
      const std::array<int, 3> c{index_of(p.x(), 0), index_of(p.y(), 1), index_of(p.z(), 2)};
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dz = -1; dz <= 1; ++dz) mark(c[0] + dx, c[1] + dy, c[2] + dz);
        }
      }
    }
  }

  int size(int axis) const { return size_[axis]; }
  double cell_m() const { return cell_m_; }
  // The index along `axis` of the cell that holds coordinate v.
  int index_of(double v, int axis) const { return static_cast<int>(std::floor((v - origin_[axis]) / cell_m_)); }
  // The coordinate of a cell's centre along `axis`.
  double centre_of(int index, int axis) const { return origin_[axis] + (index + 0.5) * cell_m_; }

  bool occupied(int i, int j, int k) const { return inside(i, j, k) && cells_[offset(i, j, k)] != 0; }

 private:
  bool inside(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < size_[0] && j < size_[1] && k < size_[2];
  }
  // A point on the box's lower face can round into the margin's cell 0 (its quotient by
  // the cell just under 1): its neighbour below is outside the grid, where occupied() is
  // false anyway. (ASan found the write it made before the grid.)
  void mark(int i, int j, int k) {
    if (inside(i, j, k)) cells_[offset(i, j, k)] = 1;
  }

  std::size_t offset(int i, int j, int k) const {
    return (std::size_t(k) * std::size_t(size_[1]) + std::size_t(j)) * std::size_t(size_[0]) + std::size_t(i);
  }

  double cell_m_;
  Eigen::Vector3d origin_;
  std::array<int, 3> size_{};
  std::vector<std::uint8_t> cells_;
};

// Where each sample lands, as cell offsets from the cell whose centre the model's origin
// stands on (x, y) and as the cell's layer (z), with the model turned by yaw_rad.
std::vector<std::array<int, 3>> landing_cells(const SurfaceSamples& samples, double yaw_rad,
                                              const DilatedOccupancy& occupancy) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<std::array<int, 3>> cells;
  cells.reserve(samples.size());
  for (const Eigen::Vector3d& s : samples.points) {
    const Eigen::Vector3d o = R * s;
    // floor(i + 0.5 + o / cell) for the cell centre's index i.
    cells.push_back({static_cast<int>(std::floor(0.5 + o.x() / occupancy.cell_m())),
                     static_cast<int>(std::floor(0.5 + o.y() / occupancy.cell_m())), occupancy.index_of(o.z(), 2)});
  }
  return cells;
}

}  // namespace

double covered_share(const SurfaceSamples& samples, const Eigen::Isometry3d& map_T_model, const SearchCloud& map,
                     double distance_m, double min_abs_cos) {
  if (samples.size() == 0) return 0.0;
  std::size_t covered = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const int j = map.nearest(map_T_model * samples.points[i], distance_m);
    if (j < 0) continue;
    const Eigen::Vector3d normal = map_T_model.linear() * samples.normals[i];
    if (std::abs(map.normals()[std::size_t(j)].dot(normal)) >= min_abs_cos) ++covered;
  }
  return double(covered) / double(samples.size());
}

std::vector<ScoredPlacement> placements_around(const FloorPlacement& guess, double radius_m, double yaw_rad,
                                               double step_m, double step_rad, const PlacementScore& score) {
  const int xy_steps = static_cast<int>(std::floor(radius_m / step_m));
  const int yaw_steps = static_cast<int>(std::floor(yaw_rad / step_rad));
  std::vector<ScoredPlacement> placements;
  for (int ix = -xy_steps; ix <= xy_steps; ++ix) {
    for (int iy = -xy_steps; iy <= xy_steps; ++iy) {
      if (std::hypot(ix * step_m, iy * step_m) > radius_m) continue;
      for (int k = -yaw_steps; k <= yaw_steps; ++k) {
        const FloorPlacement p{guess.x_m + ix * step_m, guess.y_m + iy * step_m, guess.yaw_rad + k * step_rad};
        placements.push_back({p, score(p)});
      }
    }
  }
  return placements;
}

std::vector<ScoredPlacement> placements_everywhere(const SurfaceSamples& model_samples,
                                                   const std::vector<Eigen::Vector3d>& map_points,
                                                   const FloorGridSearch& search, const PlacementScore& score) {
  if (model_samples.size() == 0 || map_points.empty()) return {};
  const DilatedOccupancy occupancy(map_points, search.step_m);
  const int nx = occupancy.size(0);
  const int ny = occupancy.size(1);
  const int yaw_steps = static_cast<int>(std::lround(2.0 * std::numbers::pi / search.step_rad));
  // The best yaw per cell in each sector of twice the separation: a symmetric machine's
  // second placement, half a turn away on the same cell, stays for the ambiguity test.
  const int sectors = std::max(1, static_cast<int>(std::floor(std::numbers::pi / search.separation_rad)));
  std::vector<ScoredPlacement> best(std::size_t(nx) * std::size_t(ny) * std::size_t(sectors));
  for (int k = 0; k < yaw_steps; ++k) {
    const double yaw_rad = wrapped_rad(k * 2.0 * std::numbers::pi / yaw_steps);
    const std::vector<std::array<int, 3>> cells = landing_cells(model_samples, yaw_rad, occupancy);
    const std::size_t sector = std::size_t(k * sectors / yaw_steps);
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        int hits = 0;
        for (const std::array<int, 3>& c : cells) hits += occupancy.occupied(i + c[0], j + c[1], c[2]) ? 1 : 0;
        const double share = double(hits) / double(cells.size());
        const std::size_t cell = std::size_t(j) * std::size_t(nx) + std::size_t(i);
        ScoredPlacement& kept = best[cell * std::size_t(sectors) + sector];
        if (share > kept.score) kept = {{occupancy.centre_of(i, 0), occupancy.centre_of(j, 1), yaw_rad}, share};
      }
    }
  }
  std::erase_if(best, [](const ScoredPlacement& p) { return p.score <= 0.0; });
  std::vector<ScoredPlacement> candidates =
      distinct_best(std::move(best), search.candidates, search.separation_m, search.separation_rad);
  for (ScoredPlacement& candidate : candidates) candidate.score = score(candidate.placement);
  return candidates;
}

bool distinct(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double distance_m, double angle_rad) {
  const Eigen::Isometry3d d = a.inverse() * b;
  return (a.translation() - b.translation()).norm() > distance_m || Eigen::AngleAxisd(d.linear()).angle() > angle_rad;
}

std::vector<ScoredPlacement> distinct_best(std::vector<ScoredPlacement> placements, std::size_t count,
                                           double distance_m, double angle_rad) {
  // Stable, so that equal scores keep the search's order and the result never depends on
  // the sort's implementation.
  std::stable_sort(placements.begin(), placements.end(),
                   [](const ScoredPlacement& l, const ScoredPlacement& r) { return l.score > r.score; });
  std::vector<ScoredPlacement> kept;
  for (const ScoredPlacement& candidate : placements) {
    if (kept.size() == count) break;
    const Eigen::Isometry3d pose = to_pose(candidate.placement);
    const bool is_new = std::all_of(kept.begin(), kept.end(), [&](const ScoredPlacement& k) {
      return distinct(pose, to_pose(k.placement), distance_m, angle_rad);
    });
    if (is_new) kept.push_back(candidate);
  }
  return kept;
}

}  // namespace vkloco::slam
