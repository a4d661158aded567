#pragma once
// The enriched map's dense point cloud (map.hpp, DenseCloud), fused from the keyframes'
// depth images at their optimized poses: what machines are registered to and what the
// floor is fitted to. Points stream in one depth image at a time, so that memory grows with
// the mapped surface, not with the frames: each voxel keeps the count-weighted mean of the
// points that fell into it (a running voxel grid; Open3D's VoxelDownSample needs every
// point at once and averages averages when applied in batches).

#include <cstdint>
#include <filesystem>
#include <span>
#include <unordered_map>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vkloco/camera/ray_table.hpp"
#include "vkloco/slam/map.hpp"

namespace vkloco::slam {

// The voxel size, depth range and normals of a CloudFusion.
struct CloudFusionOptions {
  double voxel_m = 0.02;
  // Depth beyond this is left out: a structured-light or ToF camera's noise grows with the
  // square of the distance (1.5 mm at 1 m, 6 mm at 2 m for the Azure Kinect).
  double max_depth_m = 2.5;
  // A voxel becomes a point only when this many depth images saw it: a flying pixel at a
  // depth edge or a speckle of noise seldom falls into the same voxel twice.
  int min_images = 2;
  // Normals from the points within this many voxels (principal axes of the neighbourhood,
  // Open3D), at most 30 of them.
  double normal_radius_voxels = 2.5;
};

// Fuses depth images into one voxel-grid point cloud, an image at a time.
class CloudFusion {
 public:
  // Throws vkloco::Error for a voxel <= 0, a range <= 0 or min_images < 1.
  explicit CloudFusion(const CloudFusionOptions& options = {});

  // Adds the points of one depth image of the camera `rays` unprojects (row-major depth in
  // metres, 0 for none), seen from w_T_c. Throws vkloco::Error when the sizes differ or
  // the pose is not finite.
  void add_depth(const camera::RayTable& rays, std::span<const float> depth_m, const Eigen::Isometry3d& w_T_c);

  // The depth images added so far.
  std::size_t images() const { return images_; }
  // The voxels that hold points so far, however many images saw each.
  std::size_t voxels() const { return voxels_.size(); }

  // The cloud: one point per voxel seen by min_images images, in the order of the voxels'
  // coordinates (deterministic), each with a unit normal facing the cameras that saw it.
  DenseCloud cloud() const;

 private:
  struct Voxel {
    Eigen::Vector3d sum_w = Eigen::Vector3d::Zero();
    Eigen::Vector3d towards_cameras = Eigen::Vector3d::Zero();  // sum of unit point-to-camera rays
    std::uint32_t points = 0;
    std::uint32_t images = 0;
    std::uint32_t last_image = 0;  // 1-based, 0 for none
  };

  CloudFusionOptions options_;
  std::unordered_map<std::uint64_t, Voxel> voxels_;
  std::size_t images_ = 0;
};

// Writes the cloud as a binary PLY (Open3D's writer: vertices with x y z nx ny nz), to a
// temporary file that then replaces `path`. Throws vkloco::Error naming the file for an
// empty cloud or when it cannot be written.
void write_cloud_ply(const DenseCloud& cloud, const std::filesystem::path& path);

}  // namespace vkloco::slam
