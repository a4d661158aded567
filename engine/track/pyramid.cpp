#include "pyramid.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <algorithm>
#include <limits>

#include "track_layout.h"
#include "vkloco/error.hpp"
#include "vkloco/render/normal_code.hpp"

namespace vkloco::track {
namespace {

namespace layout = vkloco::shader_layout;

// The 2 x 2 block average of shaders/track/downsample_depth.comp, inside `rect`; source
// pixels outside `source_rect` count as no depth.
std::vector<float> downsample(std::span<const float> source, int source_width, const PixelRect& source_rect,
                              int width, int height, const PixelRect& rect, float depth_jump_m) {
  std::vector<float> out(std::size_t(width) * std::size_t(height), 0.0f);
  for (int y = rect.y0; y < rect.y1; ++y) {
    for (int x = rect.x0; x < rect.x1; ++x) {
      float d[4];
      float nearest = 1.0e30f;
      for (int k = 0; k < 4; ++k) {
        const int sx = 2 * x + (k & 1), sy = 2 * y + (k >> 1);
        d[k] = source_rect.contains(sx, sy) ? source[std::size_t(sy) * std::size_t(source_width) + std::size_t(sx)] : 0.0f;
        if (d[k] > 0.0f) nearest = std::min(nearest, d[k]);
      }
      float sum = 0.0f, count = 0.0f;
      for (float v : d) {
        if (v > 0.0f && v - nearest <= depth_jump_m) {
          sum += v;
          count += 1.0f;
        }
      }
      out[std::size_t(y) * std::size_t(width) + std::size_t(x)] = count > 0.0f ? sum / count : 0.0f;
    }
  }
  return out;
}

// The vertex and normal maps of shaders/track/vertex_normal.comp.
void vertex_normal(PyramidLevel& level, const camera::RayTable& rays, const PixelRect& rect,
                   float depth_jump_m) {
  const auto vertex_at = [&](int x, int y) -> Eigen::Vector4f {
    if (!rect.contains(x, y)) return Eigen::Vector4f::Zero();
    const float d = level.depth_m[std::size_t(y) * std::size_t(level.width) + std::size_t(x)];
    const auto ray = rays.ray(x, y);
    if (!(d > 0.0f) || !ray) return Eigen::Vector4f::Zero();
    return {ray->x() * d, ray->y() * d, d, 1.0f};
  };
  const std::size_t count = level.depth_m.size();
  level.vertices.assign(count, Eigen::Vector4f::Zero());
  level.normals.assign(count, Eigen::Vector4f::Zero());
  for (int y = rect.y0; y < rect.y1; ++y) {
    for (int x = rect.x0; x < rect.x1; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(level.width) + std::size_t(x);
      const Eigen::Vector4f v = vertex_at(x, y);
      level.vertices[i] = v;
      if (v.w() == 0.0f) continue;
      const Eigen::Vector4f left = vertex_at(x - 1, y), right = vertex_at(x + 1, y);
      const Eigen::Vector4f up = vertex_at(x, y - 1), down = vertex_at(x, y + 1);
      const auto near = [&](const Eigen::Vector4f& n) {
        return n.w() != 0.0f && std::abs(n.z() - v.z()) <= depth_jump_m;
      };
      if (!near(left) || !near(right) || !near(up) || !near(down)) continue;
      const Eigen::Vector3f c = (down - up).head<3>().cross((right - left).head<3>());
      const float length = c.norm();
      if (length > 0.0f) level.normals[i] = Eigen::Vector4f(c.x() / length, c.y() / length, c.z() / length, 1.0f);
    }
  }
}

layout::PyramidPush push_for(std::uint32_t width, std::uint32_t height, std::uint32_t source_width,
                             std::uint32_t source_height, const PixelRect& rect,
                             const PixelRect& source_rect, float depth_jump_m) {
  return {.size = {width, height, source_width, source_height},
          .thresholds = {depth_jump_m, 0.0f, 0.0f, 0.0f},
          .rect = {rect.x0, rect.y0, rect.x1, rect.y1},
          .source_rect = {source_rect.x0, source_rect.y0, source_rect.x1, source_rect.y1}};
}



}  // namespace

PixelRect level_rect(const PixelRect& r, int level, int width, int height) {
  const int s = 1 << level;
  return {std::clamp(r.x0 / s, 0, width), std::clamp(r.y0 / s, 0, height),
          std::clamp((r.x1 + s - 1) / s, 0, width), std::clamp((r.y1 + s - 1) / s, 0, height)};
}

std::vector<PyramidLevel> build_pyramid(std::span<const float> depth_m, const CameraLevels& cameras,
                                        const PyramidOptions& options, std::optional<PixelRect> rect) {
  const camera::Intrinsics& top = cameras.intrinsics(0);
  if (depth_m.size() != std::size_t(top.width) * std::size_t(top.height)) {
    throw Error("depth image of " + std::to_string(depth_m.size()) + " pixels, expected " +
                std::to_string(top.width) + "x" + std::to_string(top.height));
  }
  const auto jump = static_cast<float>(options.depth_jump_m);
  std::vector<PyramidLevel> levels(std::size_t(cameras.levels()));
  const PixelRect rect0 = rect.value_or(PixelRect{0, 0, top.width, top.height});
  for (int l = 0; l < cameras.levels(); ++l) {
    PyramidLevel& level = levels[std::size_t(l)];
    level.width = cameras.intrinsics(l).width;
    level.height = cameras.intrinsics(l).height;
    const PixelRect r = level_rect(rect0, l, level.width, level.height);
    if (l == 0) {
      level.depth_m.assign(depth_m.size(), 0.0f);
      for (int y = r.y0; y < r.y1; ++y) {
        for (int x = r.x0; x < r.x1; ++x) {
          const std::size_t i = std::size_t(y) * std::size_t(level.width) + std::size_t(x);
          level.depth_m[i] = depth_m[i];
        }
      }
    } else {
      const PyramidLevel& source = levels[std::size_t(l - 1)];
      level.depth_m = downsample(source.depth_m, source.width,
                                 level_rect(rect0, l - 1, source.width, source.height), level.width,
                                 level.height, r, jump);
    }
    vertex_normal(level, cameras.rays(l), r, jump);
  }
  return levels;
}

PyramidKernels PyramidKernels::create(const gpu::Context& context) {
  using gpu::BindingType;
  const auto bytes = std::uint32_t{sizeof(layout::PyramidPush)};
  return PyramidKernels(
      gpu::Pipeline::create_compute(context, {.shader = "track/downsample_depth.comp",
                                              .bindings = {BindingType::storage_buffer, BindingType::storage_buffer},
                                              .push_constant_bytes = bytes}),
      gpu::Pipeline::create_compute(context, {.shader = "track/vertex_normal.comp",
                                              .bindings = {BindingType::storage_buffer, BindingType::storage_buffer,
                                                           BindingType::storage_buffer},
                                              .push_constant_bytes = bytes}));
}

GpuPyramid GpuPyramid::create(const gpu::Context& context, const PyramidKernels& kernels,
                              const CameraLevels& cameras, const PyramidOptions& options,
                              Level0Normals level0_normals) {
  std::vector<Level> levels;
  for (int l = 0; l < cameras.levels(); ++l) {
    const auto w = static_cast<std::uint32_t>(cameras.intrinsics(l).width);
    const auto h = static_cast<std::uint32_t>(cameras.intrinsics(l).height);
    const std::size_t pixels = std::size_t(w) * h;
    Level level{.width = w, .height = h,
                .depth = gpu::Buffer::create(context, pixels * sizeof(float), gpu::BufferKind::device),
                .normals = gpu::Buffer::create(context, pixels * sizeof(std::uint32_t), gpu::BufferKind::device),
                .rays = cameras.gpu_rays(l),
                .vertex_normal_set = gpu::DescriptorSet::create(context, kernels.vertex_normal()),
                .downsample_set = std::nullopt};
    level.vertex_normal_set.bind(0, level.depth).bind(1, level.rays).bind(2, level.normals);
    if (l > 0) {
      level.downsample_set.emplace(gpu::DescriptorSet::create(context, kernels.downsample()));
      level.downsample_set->bind(0, levels.back().depth).bind(1, level.depth);
    }
    levels.push_back(std::move(level));
  }
  return GpuPyramid(context, kernels, std::move(levels), static_cast<float>(options.depth_jump_m),
                    level0_normals == Level0Normals::given);
}

void GpuPyramid::record(gpu::CommandStream& stream, std::optional<PixelRect> rect) const {
  const PixelRect rect0 = rect.value_or(PixelRect{0, 0, int(levels_[0].width), int(levels_[0].height)});
  const auto groups_for = [&](const PixelRect& r) {
    return std::max(1u, context_.grid_stride_groups(std::uint32_t(std::max(r.area(), 0))));
  };
  const auto rect_at = [&](std::size_t l) {
    return level_rect(rect0, int(l), int(levels_[l].width), int(levels_[l].height));
  };
  // Downsampling first, level by level; then every level's maps without barriers between.
  for (std::size_t l = 1; l < levels_.size(); ++l) {
    const Level& level = levels_[l];
    const Level& source = levels_[l - 1];
    const PixelRect r = rect_at(l);
    stream.barrier(gpu::Stage::compute | gpu::Stage::transfer, gpu::Stage::compute);
    stream.dispatch(kernels_.downsample(), *level.downsample_set,
                    push_for(level.width, level.height, source.width, source.height, r, rect_at(l - 1), depth_jump_m_),
                    groups_for(r));
  }
  stream.barrier(gpu::Stage::compute | gpu::Stage::transfer, gpu::Stage::compute);
  for (std::size_t l = level0_normals_given_ ? 1 : 0; l < levels_.size(); ++l) {
    const Level& level = levels_[l];
    const PixelRect r = rect_at(l);
    if (r.area() <= 0) continue;
    stream.dispatch(kernels_.vertex_normal(), level.vertex_normal_set,
                    push_for(level.width, level.height, level.width, level.height, r, r, depth_jump_m_),
                    groups_for(r));
  }
}

PyramidLevel GpuPyramid::download(int level) const {
  const Level& l = levels_.at(std::size_t(level));
  PyramidLevel out{.width = int(l.width), .height = int(l.height)};
  const std::size_t pixels = std::size_t(l.width) * l.height;
  out.depth_m.resize(pixels);
  std::vector<std::uint32_t> normal_codes(pixels);
  std::vector<Eigen::Vector2f> rays(pixels);
  l.depth.download_span(std::span(out.depth_m));
  l.normals.download_span(std::span(normal_codes));
  l.rays.download_span(std::span(rays));
  out.normals.resize(pixels);
  for (std::size_t i = 0; i < pixels; ++i) out.normals[i] = render::decode_normal(normal_codes[i]);
  out.vertices.assign(pixels, Eigen::Vector4f::Zero());
  for (std::size_t i = 0; i < pixels; ++i) {
    const float d = out.depth_m[i];
    if (d > 0.0f && rays[i].x() < float(VKLOCO_INVALID_RAY)) out.vertices[i] << rays[i] * d, d, 1.0f;
  }
  return out;
}

}  // namespace vkloco::track
