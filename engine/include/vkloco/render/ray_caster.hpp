#pragma once
// The CPU reference of DepthRenderer: casts every valid pixel's ray (ray table) against
// the posed triangles and keeps the nearest hit. Slow and exact; tests hold the GPU
// renderer against it.

#include <Eigen/Core>
#include <span>

#include "vkloco/camera/ray_table.hpp"
#include "vkloco/render/depth_renderer.hpp"

namespace vkloco::render {

// Posed triangles for ray_cast: positions and indices, viewed, not owned.
struct TriangleMesh {
  std::span<const Eigen::Vector3f> positions_m;
  std::span<const std::uint32_t> triangle_indices;
};

// Depth (metres along z), object id and triangle normal per pixel, as DepthRenderer would render
// `instances`, whose `mesh` index `meshes`. The rows are cast in `threads` (>= 1) bands of
// consecutive rows; each pixel depends on its own ray only, so the image is bit-identical
// for any thread count. Throws vkloco::Error for a bad mesh index or no thread.
DepthFrame ray_cast(const camera::RayTable& rays, std::span<const TriangleMesh> meshes,
                    std::span<const MeshInstance> instances, const DepthRenderOptions& options = {},
                    unsigned threads = 1);

}  // namespace vkloco::render
