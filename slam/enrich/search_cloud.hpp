#pragma once
// Points with normals and nearest-neighbour queries within a fixed distance, as machine
// registration asks them by the million (scoring placements, telling the machine's points
// from the rest, coverage).

#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace vkloco::slam {

// The points sit in cubes whose edge is the largest query distance, so that the points
// within that distance of a query lie in the 2 x 2 x 2 cubes nearest it. Exact; measured
// on the unwinder's registration, about ten times faster than Open3D's KDTreeFlann, whose
// nanoflann tree has a dynamic dimension.
class SearchCloud {
 public:
  // Normals may be empty; max_distance_m > 0 bounds nearest()'s distance.
  SearchCloud(std::vector<Eigen::Vector3d> points, std::vector<Eigen::Vector3d> normals, double max_distance_m);

  const std::vector<Eigen::Vector3d>& points() const { return points_; }
  const std::vector<Eigen::Vector3d>& normals() const { return normals_; }
  bool empty() const { return points_.empty(); }

  // The index of the point nearest `query` if one is within max_distance_m (at most the
  // constructor's), else -1; of equally near points, the first.
  int nearest(const Eigen::Vector3d& query, double max_distance_m) const;

 private:
  std::uint64_t key(const Eigen::Vector3i& cube) const;

  std::vector<Eigen::Vector3d> points_;
  std::vector<Eigen::Vector3d> normals_;
  double edge_m_;
  std::vector<std::uint32_t> order_;  // point indices, cube by cube
  std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> cubes_;  // range in order_
};

}  // namespace vkloco::slam
