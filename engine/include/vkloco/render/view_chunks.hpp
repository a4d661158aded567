#pragma once
// Triangles in compact chunks, each with a bounding sphere, so that a distorting renderer
// clips only the chunks that reach where the camera cannot project (behind it, or beyond
// a Brown-Conrady model's metric radius; shaders/include/view_clip.glsl). Clipping runs in
// a geometry shader, which costs lavapipe about five times the plain vertex path: a
// tracked object in front of the camera never needs it, a room around the camera only in
// its few chunks beside and behind the camera.

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "vkloco/camera/intrinsics.hpp"

namespace vkloco::render {

// A run of ChunkedTriangles::indices and the sphere around its triangles.
struct ViewChunk {
  std::uint32_t first_index = 0;  // into ChunkedTriangles::indices
  std::uint32_t index_count = 0;
  Eigen::Vector3d centre_o = Eigen::Vector3d::Zero();  // of the bounding sphere, object frame
  double radius_m = 0.0;
};

// The triangles of a mesh regrouped into ViewChunks.
struct ChunkedTriangles {
  std::vector<std::uint32_t> indices;  // the input triangles, reordered; each keeps its winding
  std::vector<ViewChunk> chunks;
};

// The triangles split at the median of their centroids along the longest axis, again and
// again, into chunks of at most `max_triangles`, so each chunk is spatially compact. `indices` holds whole
// triangles (checked by the caller).
ChunkedTriangles chunk_triangles(std::span<const Eigen::Vector3f> positions_m,
                                 std::span<const std::uint32_t> indices, std::uint32_t max_triangles = 64);

// Where a chunk's bounding sphere lies for a distorting camera.
enum class SphereView {
  outside,    // nothing of it can be seen: skip it
  inside,     // all of it at z >= near_m and, for Brown-Conrady, inside the metric radius
  straddles,  // neither: its triangles need clipping
};

// Where a sphere (camera frame) lies for the camera's model. Conservative: `inside` and
// `outside` are only said when certain, so a sphere near the rim may straddle.
SphereView sphere_view(const camera::Intrinsics& camera, const Eigen::Vector3d& centre_c, double radius_m,
                       double near_m);

// Consecutive chunks of a mesh that the camera sees the same way, as one index range: a
// mesh wholly in view is one draw, whatever its chunk count (one draw per chunk made
// lavapipe's bobbin render 8.2 -> 11.4 ms, at 320 chunks).
struct ChunkRun {
  bool clipped = false;  // straddles: drawn through the clipping pipeline
  std::uint32_t first_index = 0;
  std::uint32_t index_count = 0;
};

// The runs of `chunks` (in index order) placed at c_T_o, without the chunks outside.
std::vector<ChunkRun> chunk_runs(const camera::Intrinsics& camera, std::span<const ViewChunk> chunks,
                                 const Eigen::Isometry3d& c_T_o, double near_m);

}  // namespace vkloco::render
