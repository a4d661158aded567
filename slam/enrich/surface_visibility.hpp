#pragma once
// Which of a model's surface samples a camera carried around it could see: the samples
// that a ring of viewpoints sees, not too obliquely, with no occupied voxel (the model's
// own surface, or other mapped surfaces) in between.

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "enrich/surface_samples.hpp"

namespace vkloco::slam {

// Voxels that block views, in a box of one frame.
class OccupancyGrid {
 public:
  // All voxels of edge voxel_m (aligned with the frame's origin) that meet `box`, free.
  OccupancyGrid(const Eigen::AlignedBox3d& box, double voxel_m);

  double voxel_m() const { return voxel_m_; }

  // Marks the voxel that holds `point`; points outside the box are ignored.
  void mark(const Eigen::Vector3d& point);

  // Whether the segment from a to b passes an occupied voxel (outside the box, none is).
  bool blocked(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;

 private:
  bool occupied(const Eigen::Vector3i& cell) const;

  double voxel_m_;
  Eigen::Vector3i first_;  // integer coordinates of the box's first voxel
  Eigen::Vector3i size_;
  std::vector<std::uint8_t> cells_;
};

// `count` viewpoints evenly around a horizontal circle, the first on its +x side.
std::vector<Eigen::Vector3d> viewpoint_ring(const Eigen::Vector2d& centre_xy, double radius_m,
                                            double height_m, int count);

// Whether a visibility mask needs every viewpoint that sees a sample, or one is enough.
enum class ViewCount { each, any };

// For each sample, a bit per viewpoint (at most 64) that sees it: the sample's surface
// faces the viewpoint at most max_incidence_rad off its normal (either side of it), and
// no occupied voxel lies between them. The sight line ends two voxels off the surface,
// on the viewpoint's side, so that the voxels of the sample's own surface never hide it;
// occluders closer to the surface than that are not seen. With ViewCount::any, a mask
// holds only the first viewpoint found that sees the sample (the one most head-on).
std::vector<std::uint64_t> visibility_masks(const SurfaceSamples& samples,
                                            std::span<const Eigen::Vector3d> viewpoints,
                                            const OccupancyGrid& occupancy, double max_incidence_rad,
                                            ViewCount count);

}  // namespace vkloco::slam
