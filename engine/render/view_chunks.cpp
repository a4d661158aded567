#include "vkloco/render/view_chunks.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace vkloco::render {
namespace {

// Splits triangles [first, last) of `order` at the median centroid along the longest axis
// of their centroids' box until each part has at most max_triangles.
void split_chunks(std::vector<std::uint32_t>& order, std::size_t first, std::size_t last,
                  const std::vector<Eigen::Vector3d>& centroids, std::uint32_t max_triangles,
                  std::vector<std::pair<std::size_t, std::size_t>>& parts) {
  if (last - first <= max_triangles) {
    parts.emplace_back(first, last);
    return;
  }
  Eigen::Vector3d low = Eigen::Vector3d::Constant(INFINITY), high = -low;
  for (std::size_t i = first; i < last; ++i) {
    low = low.cwiseMin(centroids[order[i]]);
    high = high.cwiseMax(centroids[order[i]]);
  }
  Eigen::Index axis = 0;
  (high - low).maxCoeff(&axis);
  const std::size_t middle = first + (last - first) / 2;
  // Ties broken by triangle number: the same chunks on every standard library.
  std::nth_element(order.begin() + std::ptrdiff_t(first), order.begin() + std::ptrdiff_t(middle),
                   order.begin() + std::ptrdiff_t(last), [&](std::uint32_t a, std::uint32_t b) {
                     return centroids[a][axis] != centroids[b][axis] ? centroids[a][axis] < centroids[b][axis] : a < b;
                   });
  split_chunks(order, first, middle, centroids, max_triangles, parts);
  split_chunks(order, middle, last, centroids, max_triangles, parts);
}

}  // namespace

ChunkedTriangles chunk_triangles(std::span<const Eigen::Vector3f> positions_m,
                                 std::span<const std::uint32_t> indices, std::uint32_t max_triangles) {
  const std::size_t triangles = indices.size() / 3;
  const auto vertex = [&](std::size_t t, int k) { return positions_m[indices[3 * t + std::size_t(k)]].cast<double>(); };
  std::vector<Eigen::Vector3d> centroids(triangles);
  for (std::size_t t = 0; t < triangles; ++t) centroids[t] = (vertex(t, 0) + vertex(t, 1) + vertex(t, 2)) / 3.0;
  std::vector<std::uint32_t> order(triangles);
  std::iota(order.begin(), order.end(), 0u);
  std::vector<std::pair<std::size_t, std::size_t>> parts;
  split_chunks(order, 0, triangles, centroids, std::max(max_triangles, 1u), parts);

  ChunkedTriangles out;
  out.indices.reserve(indices.size());
  for (const auto& [first, last] : parts) {
    ViewChunk chunk{.first_index = std::uint32_t(out.indices.size()),
                    .index_count = std::uint32_t(3 * (last - first))};
    Eigen::Vector3d box_low = Eigen::Vector3d::Constant(INFINITY), box_high = -box_low;
    for (std::size_t i = first; i < last; ++i) {
      for (int k = 0; k < 3; ++k) {
        out.indices.push_back(indices[3 * std::size_t(order[i]) + std::size_t(k)]);
        box_low = box_low.cwiseMin(vertex(order[i], k));
        box_high = box_high.cwiseMax(vertex(order[i], k));
      }
    }
    chunk.centre_o = 0.5 * (box_low + box_high);
    for (std::size_t i = first; i < last; ++i) {
      for (int k = 0; k < 3; ++k) chunk.radius_m = std::max(chunk.radius_m, (vertex(order[i], k) - chunk.centre_o).norm());
    }
    // Float vertices, double sphere: a margin for the GPU's rounding of the transform.
    chunk.radius_m = chunk.radius_m * (1.0 + 1e-5) + 1e-6;
    out.chunks.push_back(chunk);
  }
  return out;
}

SphereView sphere_view(const camera::Intrinsics& camera, const Eigen::Vector3d& centre_c, double radius_m,
                       double near_m) {
  if (centre_c.z() + radius_m < near_m) return SphereView::outside;
  const bool in_front = centre_c.z() - radius_m >= near_m;
  if (camera.model == camera::LensModel::pinhole) return in_front ? SphereView::inside : SphereView::straddles;
  // The metric radius bounds |xy / z - cod|. Circular cones about the optical axis bound
  // that oblique cone: inside, of half-angle atan(radius - |cod|), and outside, of
  // atan(radius + |cod|). 0.999 leaves room for the shader's float projection at the rim.
  const double radius = camera::effective_metric_radius(camera);
  const double cod = std::hypot(camera.codx, camera.cody);
  const double distance_m = centre_c.norm();
  if (distance_m <= radius_m) return SphereView::straddles;
  const double off_axis_rad = std::acos(std::clamp(centre_c.z() / distance_m, -1.0, 1.0));
  const double half_width_rad = std::asin(radius_m / distance_m);
  if (off_axis_rad - half_width_rad > std::atan(1.001 * radius + cod)) return SphereView::outside;
  if (in_front && 0.999 * radius > cod && off_axis_rad + half_width_rad <= std::atan(0.999 * radius - cod)) {
    return SphereView::inside;
  }
  return SphereView::straddles;
}

std::vector<ChunkRun> chunk_runs(const camera::Intrinsics& camera, std::span<const ViewChunk> chunks,
                                 const Eigen::Isometry3d& c_T_o, double near_m) {
  std::vector<ChunkRun> runs;
  for (const ViewChunk& chunk : chunks) {
    const SphereView view = sphere_view(camera, c_T_o * chunk.centre_o, chunk.radius_m, near_m);
    if (view == SphereView::outside) continue;
    const bool clipped = view == SphereView::straddles;
    if (!runs.empty() && runs.back().clipped == clipped &&
        runs.back().first_index + runs.back().index_count == chunk.first_index) {
      runs.back().index_count += chunk.index_count;
    } else {
      runs.push_back({.clipped = clipped, .first_index = chunk.first_index, .index_count = chunk.index_count});
    }
  }
  return runs;
}

}  // namespace vkloco::render
