#pragma once
// Points with normals and nearest-neighbour queries within a distance, as machine
// registration asks them by the million (scoring placements, telling the machine's points
// from the rest, coverage).

#include <vector>

#include <Eigen/Core>
#include <open3d/geometry/KDTreeFlann.h>
#include <open3d/geometry/PointCloud.h>

namespace vkloco::slam {

// Open3D's KD-tree over the points. A grid of cubes tried instead gave the same answers and
// registrations 1.2 to 1.45 times faster: not worth a spatial index of our own.
class SearchCloud {
 public:
  // Normals may be empty.
  SearchCloud(std::vector<Eigen::Vector3d> points, std::vector<Eigen::Vector3d> normals);
  SearchCloud(const SearchCloud&) = delete;
  SearchCloud& operator=(const SearchCloud&) = delete;

  const std::vector<Eigen::Vector3d>& points() const { return cloud_.points_; }
  const std::vector<Eigen::Vector3d>& normals() const { return normals_; }
  bool empty() const { return cloud_.points_.empty(); }

  // The index of the point nearest `query` if one is within max_distance_m, else -1.
  int nearest(const Eigen::Vector3d& query, double max_distance_m) const;

 private:
  open3d::geometry::PointCloud cloud_;  // the tree reads its points where they are
  std::vector<Eigen::Vector3d> normals_;
  open3d::geometry::KDTreeFlann tree_;
};

}  // namespace vkloco::slam
