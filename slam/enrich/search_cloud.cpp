#include "enrich/search_cloud.hpp"

namespace vkloco::slam {

SearchCloud::SearchCloud(std::vector<Eigen::Vector3d> points, std::vector<Eigen::Vector3d> normals)
    : normals_(std::move(normals)) {
  cloud_.points_ = std::move(points);
  if (!cloud_.points_.empty()) tree_.SetGeometry(cloud_);
}

int SearchCloud::nearest(const Eigen::Vector3d& query, double max_distance_m) const {
  if (empty()) return -1;
  // Per thread, so that queries by the million allocate nothing.
  thread_local std::vector<int> indices;
  thread_local std::vector<double> distances2;
  if (tree_.SearchKNN(query, 1, indices, distances2) < 1) return -1;
  return distances2[0] <= max_distance_m * max_distance_m ? indices[0] : -1;
}

}  // namespace vkloco::slam
