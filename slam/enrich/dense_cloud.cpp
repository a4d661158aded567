#include "vkloco/slam/dense_cloud.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/io/PointCloudIO.h>

#include "open3d_cloud.hpp"
#include "vkloco/error.hpp"
#include "vkloco/files/files.hpp"

namespace vkloco::slam {
namespace {

// Voxel coordinates of 21 bits each (+-20 km at 2 cm), packed into one key; the key's
// order is the coordinates' (z, then y, then x), which makes the cloud's order
// deterministic.
constexpr std::int64_t kCoordinateBias = std::int64_t(1) << 20;

std::uint64_t voxel_key(const Eigen::Vector3d& p_w, double voxel_m) {
  std::uint64_t key = 0;
  for (int axis = 2; axis >= 0; --axis) {
    const auto c = static_cast<std::int64_t>(std::floor(p_w[axis] / voxel_m)) + kCoordinateBias;
    key = (key << 21) | static_cast<std::uint64_t>(std::clamp<std::int64_t>(c, 0, (std::int64_t(1) << 21) - 1));
  }
  return key;
}

bool is_finite(const Eigen::Isometry3d& pose) { return pose.matrix().allFinite(); }

}  // namespace

CloudFusion::CloudFusion(const CloudFusionOptions& options) : options_(options) {
  if (!(options.voxel_m > 0.0)) throw Error("cloud fusion: the voxel size must be > 0 m");
  if (!(options.max_depth_m > 0.0)) throw Error("cloud fusion: the maximum depth must be > 0 m");
  if (options.min_images < 1) throw Error("cloud fusion: min_images must be >= 1");
  if (!(options.normal_radius_voxels > 0.0)) throw Error("cloud fusion: the normal radius must be > 0 voxels");
}

void CloudFusion::add_depth(const camera::RayTable& rays, std::span<const float> depth_m, const Eigen::Isometry3d& w_T_c) {
  const std::size_t pixels = std::size_t(rays.width()) * std::size_t(rays.height());
  if (depth_m.size() != pixels) {
    throw Error("cloud fusion: a depth image of " + std::to_string(depth_m.size()) + " pixels for a " +
                std::to_string(rays.width()) + "x" + std::to_string(rays.height()) + " camera");
  }
  if (!is_finite(w_T_c)) throw Error("cloud fusion: a depth image's pose is not finite");
  const std::uint32_t image = static_cast<std::uint32_t>(++images_);
  const Eigen::Vector3d camera_w = w_T_c.translation();
  const std::span<const Eigen::Vector2f> xy = rays.rays();
  const std::span<const std::uint8_t> valid = rays.validity();
  for (std::size_t i = 0; i < pixels; ++i) {
    const double d = depth_m[i];
    if (!valid[i] || !(d > 0.0) || d > options_.max_depth_m) continue;
    const Eigen::Vector3d p_w = w_T_c * Eigen::Vector3d(xy[i].x() * d, xy[i].y() * d, d);
    Voxel& v = voxels_[voxel_key(p_w, options_.voxel_m)];
    v.sum_w += p_w;
    v.towards_cameras += (camera_w - p_w).normalized();
    ++v.points;
    if (v.last_image != image) {
      v.last_image = image;
      ++v.images;
    }
  }
}

DenseCloud CloudFusion::cloud() const {
  std::vector<std::uint64_t> keys;
  for (const auto& [key, voxel] : voxels_) {
    if (voxel.images >= std::uint32_t(options_.min_images)) keys.push_back(key);
  }
  std::sort(keys.begin(), keys.end());
  // Open3D orients each estimated normal to agree with the normal the point had before:
  // the mean direction towards the cameras that saw it.
  open3d::geometry::PointCloud points;
  points.points_.reserve(keys.size());
  points.normals_.reserve(keys.size());
  for (std::uint64_t key : keys) {
    const Voxel& v = voxels_.at(key);
    points.points_.push_back(v.sum_w / double(v.points));
    points.normals_.push_back(v.towards_cameras.normalized());
  }
  if (!points.points_.empty()) {
    points.EstimateNormals(
        open3d::geometry::KDTreeSearchParamHybrid(options_.normal_radius_voxels * options_.voxel_m, 30));
  }
  DenseCloud out{.voxel_m = options_.voxel_m};
  out.points_w.reserve(keys.size());
  out.normals_w.reserve(keys.size());
  for (std::size_t i = 0; i < points.points_.size(); ++i) {
    out.points_w.push_back(points.points_[i].cast<float>());
    // A point with too few neighbours for a plane keeps its direction towards the cameras.
    const Eigen::Vector3d& n = points.normals_[i];
    out.normals_w.push_back((n.norm() > 0.5 ? n.normalized() : voxels_.at(keys[i]).towards_cameras.normalized()).cast<float>());
  }
  return out;
}

void write_cloud_ply(const DenseCloud& cloud, const std::filesystem::path& path) {
  if (cloud.points_w.empty()) throw Error(path.string() + ": the map has no dense cloud to write");
  const std::filesystem::path temporary = files::temporary_path_beside(path);
  if (!open3d::io::WritePointCloudToPLY(temporary.string(), to_open3d(cloud), {})) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw Error(path.string() + ": cannot write the PLY file");
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    throw Error(path.string() + ": cannot replace the file: " + error.message());
  }
}

}  // namespace vkloco::slam
