#pragma once
// DenseCloud to and from Open3D's point cloud, for the enrichment's Open3D steps (normals,
// plane fits, registration). Private to slam/: Open3D stays out of the public headers.

#include <open3d/geometry/PointCloud.h>

#include "vkloco/slam/map.hpp"

namespace vkloco::slam {

inline open3d::geometry::PointCloud to_open3d(const DenseCloud& cloud) {
  open3d::geometry::PointCloud out;
  out.points_.reserve(cloud.points_w.size());
  for (const Eigen::Vector3f& p : cloud.points_w) out.points_.push_back(p.cast<double>());
  out.normals_.reserve(cloud.normals_w.size());
  for (const Eigen::Vector3f& n : cloud.normals_w) out.normals_.push_back(n.cast<double>());
  return out;
}

}  // namespace vkloco::slam
