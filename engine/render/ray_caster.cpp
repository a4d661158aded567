#include "vkloco/render/ray_caster.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <numeric>
#include <thread>

#include "vkloco/error.hpp"
#include "vkloco/render/normal_code.hpp"

namespace vkloco::render {
namespace {

struct Triangle {
  Eigen::Vector3d a, b, c;
  std::uint32_t object_id;
};

struct Box {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  void grow(const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
};

// Slab test of the ray t * dir, t in [0, max_t], against a box.
bool hits_box(const Box& box, const Eigen::Vector3d& inv_dir, double max_t) {
  double t0 = 0.0, t1 = max_t;
  for (int k = 0; k < 3; ++k) {
    double a = box.lo[k] * inv_dir[k], b = box.hi[k] * inv_dir[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  return true;
}

// Moller-Trumbore from the origin; the ray's z component is 1, so t is the depth.
double intersect(const Triangle& t, const Eigen::Vector3d& dir) {
  const Eigen::Vector3d e1 = t.b - t.a, e2 = t.c - t.a;
  const Eigen::Vector3d p = dir.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-18) return -1.0;
  const Eigen::Vector3d s = -t.a;
  const double u = s.dot(p) / det;
  if (u < 0.0 || u > 1.0) return -1.0;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = dir.dot(q) / det;
  if (v < 0.0 || u + v > 1.0) return -1.0;
  return e2.dot(q) / det;
}

// A bounding-volume hierarchy with median splits on the longest axis: enough to cast a
// 512 x 512 image against 10^5 triangles in a test.
class Bvh {
 public:
  explicit Bvh(std::vector<Triangle> triangles) : triangles_(std::move(triangles)) {
    order_.resize(triangles_.size());
    std::iota(order_.begin(), order_.end(), 0u);
    if (!triangles_.empty()) build(0, static_cast<std::uint32_t>(order_.size()));
  }

  struct Hit {
    double depth_m = 0.0;
    std::uint32_t object_id = 0;    // 0: nothing
    std::uint32_t normal_code = 0;  // the triangle's normal, facing the camera
  };

  // Nearest hit along (x, y, 1) with depth in (near, far).
  Hit cast(const Eigen::Vector3d& dir, double near_m, double far_m) const {
    double best = far_m;
    std::uint32_t best_id = 0;
    const Triangle* best_triangle = nullptr;
    if (nodes_.empty()) return {};
    const Eigen::Vector3d inv_dir = dir.cwiseInverse();
    std::array<std::uint32_t, 128> stack{};
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      if (!hits_box(node.box, inv_dir, best)) continue;
      if (node.count > 0) {
        for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
          const Triangle& t = triangles_[order_[i]];
          const double z = intersect(t, dir);
          if (z > near_m && z < best) {
            best = z;
            best_id = t.object_id;
            best_triangle = &t;
          }
        }
      } else {
        stack[top++] = node.left;
        stack[top++] = node.right;
      }
    }
    if (best_id == 0) return {};
    Eigen::Vector3d n = (best_triangle->b - best_triangle->a).cross(best_triangle->c - best_triangle->a).normalized();
    if (n.dot(dir) > 0.0) n = -n;
    return {best, best_id, encode_normal(n.cast<float>())};
  }

 private:
  struct Node {
    Box box;
    std::uint32_t first = 0, count = 0;  // a leaf holds order_[first, first + count)
    std::uint32_t left = 0, right = 0;   // an inner node's children
  };

  double centre(std::uint32_t triangle, int axis) const {
    const Triangle& t = triangles_[triangle];
    return t.a[axis] + t.b[axis] + t.c[axis];
  }

  std::uint32_t build(std::uint32_t first, std::uint32_t count) {
    const auto index = static_cast<std::uint32_t>(nodes_.size());
    nodes_.emplace_back();
    Box box, centres;
    for (std::uint32_t i = first; i < first + count; ++i) {
      const Triangle& t = triangles_[order_[i]];
      box.grow(t.a), box.grow(t.b), box.grow(t.c);
      centres.grow((t.a + t.b + t.c) / 3.0);
    }
    nodes_[index].box = box;
    if (count <= 4) {
      nodes_[index].first = first;
      nodes_[index].count = count;
      return index;
    }
    int axis = 0;
    (centres.hi - centres.lo).maxCoeff(&axis);
    const std::uint32_t mid = first + count / 2;
    std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count,
                     [&](std::uint32_t l, std::uint32_t r) { return centre(l, axis) < centre(r, axis); });
    const std::uint32_t left = build(first, mid - first);
    const std::uint32_t right = build(mid, first + count - mid);
    nodes_[index].left = left;
    nodes_[index].right = right;
    return index;
  }

  std::vector<Triangle> triangles_;
  std::vector<std::uint32_t> order_;
  std::vector<Node> nodes_;
};

std::vector<Triangle> posed_triangles(std::span<const TriangleMesh> meshes,
                                      std::span<const MeshInstance> instances) {
  std::vector<Triangle> triangles;
  for (const MeshInstance& instance : instances) {
    if (instance.mesh >= meshes.size()) {
      throw Error("mesh index " + std::to_string(instance.mesh) + " out of range for " +
                  std::to_string(meshes.size()) + " meshes");
    }
    const TriangleMesh& mesh = meshes[instance.mesh];
    const auto vertex = [&](std::uint32_t i) -> Eigen::Vector3d {
      if (i >= mesh.positions_m.size()) throw Error("mesh index " + std::to_string(i) + " out of range");
      return instance.c_T_o * mesh.positions_m[i].cast<double>();
    };
    for (std::size_t t = 0; t + 2 < mesh.triangle_indices.size(); t += 3) {
      triangles.push_back({vertex(mesh.triangle_indices[t]), vertex(mesh.triangle_indices[t + 1]),
                           vertex(mesh.triangle_indices[t + 2]), instance.object_id});
    }
  }
  return triangles;
}

// Casts rows [first_row, end_row) of `frame` (sized by the caller).
void cast_rows(const Bvh& bvh, const camera::RayTable& rays, const DepthRenderOptions& options, int first_row,
               int end_row, DepthFrame& frame) {
  for (int v = first_row; v < end_row; ++v) {
    for (int u = 0; u < frame.width; ++u) {
      const auto ray = rays.ray(u, v);
      if (!ray) continue;
      const Bvh::Hit hit = bvh.cast(Eigen::Vector3d(ray->x(), ray->y(), 1.0), options.near_m, options.far_m);
      const std::size_t i = std::size_t(v) * std::size_t(frame.width) + std::size_t(u);
      frame.depth_m[i] = static_cast<float>(hit.depth_m);
      frame.object_id[i] = hit.object_id;
      frame.normal_code[i] = hit.normal_code;
    }
  }
}

}  // namespace

DepthFrame ray_cast(const camera::RayTable& rays, std::span<const TriangleMesh> meshes,
                    std::span<const MeshInstance> instances, const DepthRenderOptions& options, unsigned threads) {
  if (threads < 1) throw Error("the ray-caster needs at least one thread, got 0");
  const Bvh bvh(posed_triangles(meshes, instances));
  DepthFrame frame;
  frame.width = rays.width();
  frame.height = rays.height();
  frame.depth_m.assign(std::size_t(frame.width) * std::size_t(frame.height), 0.0f);
  frame.object_id.assign(frame.depth_m.size(), 0u);
  frame.normal_code.assign(frame.depth_m.size(), 0u);
  const auto band_start = [&](unsigned band) { return int(std::int64_t(frame.height) * band / threads); };
  std::vector<std::jthread> workers;
  for (unsigned band = 1; band < threads; ++band) {
    workers.emplace_back([&, band] { cast_rows(bvh, rays, options, band_start(band), band_start(band + 1), frame); });
  }
  cast_rows(bvh, rays, options, 0, band_start(1), frame);
  workers.clear();  // joins them: the frame is complete before it is returned
  return frame;
}

}  // namespace vkloco::render
