#include "vkloco/mask/rectify_depth.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>

#include "vkloco/error.hpp"

namespace vkloco::mask {

camera::Intrinsics undistorted_pinhole(const camera::Intrinsics& color, int width, int height) {
  camera::validate(color, "color");
  if (width <= 0 || height <= 0) {
    throw Error("undistorted pinhole: the size must be positive, got " + std::to_string(width) +
                "x" + std::to_string(height));
  }
  const camera::Intrinsics scaled = camera::resized(color, width, height);
  return {.model = camera::LensModel::pinhole, .width = width, .height = height, .fx = scaled.fx, .fy = scaled.fy,
          .cx = scaled.cx, .cy = scaled.cy};
}

namespace {

// One pass of the one-pixel hole fill: reads `depth_m` only, so that the result does not
// depend on the order of the pixels; returns how many it filled into `filled_m`.
int fill_pass(const std::vector<float>& depth_m, int width, int height,
              double relative_tolerance, std::vector<float>& filled_m) {
  // The four lines through a pixel, by the offset of one end (the other is its negation).
  constexpr std::array<std::array<int, 2>, 4> kLines{{{1, 0}, {0, 1}, {1, 1}, {1, -1}}};
  const auto at = [&](int u, int v) {
    return depth_m[static_cast<std::size_t>(v) * static_cast<std::size_t>(width) +
                   static_cast<std::size_t>(u)];
  };
  filled_m = depth_m;
  int filled = 0;
  for (int v = 1; v + 1 < height; ++v) {
    for (int u = 1; u + 1 < width; ++u) {
      if (at(u, v) > 0.0f) continue;
      int lines = 0;
      double sum_m = 0.0;
      float min_m = std::numeric_limits<float>::infinity();
      float max_m = 0.0f;
      for (const auto& [du, dv] : kLines) {
        const float a = at(u + du, v + dv);
        const float b = at(u - du, v - dv);
        if (a <= 0.0f || b <= 0.0f) continue;
        ++lines;
        sum_m += static_cast<double>(a) + static_cast<double>(b);
        min_m = std::min({min_m, a, b});
        max_m = std::max({max_m, a, b});
      }
      if (lines < 2 || max_m - min_m > relative_tolerance * min_m) continue;
      filled_m[static_cast<std::size_t>(v) * static_cast<std::size_t>(width) +
               static_cast<std::size_t>(u)] = static_cast<float>(sum_m / (2.0 * lines));
      ++filled;
    }
  }
  return filled;
}

// Passes until none fills a pixel: where the splat lattice is tilted against the pixel
// grid, its one-pixel gaps form staircases and crossings whose pixels get two-sided
// neighbours only once a neighbouring gap pixel is filled. A hole two pixels wide in
// every direction (2x2, 3x3, a two-pixel band) has no pixel with two such lines, so no
// pass ever eats into it.
std::vector<float> fill_one_pixel_holes(std::vector<float> depth_m, int width, int height,
                                        double relative_tolerance) {
  std::vector<float> next_m;
  while (fill_pass(depth_m, width, height, relative_tolerance, next_m) > 0) {
    depth_m.swap(next_m);
  }
  return depth_m;
}

}  // namespace

RectifiedDepth rectify_depth_to_color(std::span<const float> depth_m,
                                      const camera::RayTable& depth_rays,
                                      const camera::Intrinsics& color,
                                      const Eigen::Isometry3d& color_T_depth, int width,
                                      int height, const RectifyOptions& options) {
  const std::size_t depth_pixels = static_cast<std::size_t>(depth_rays.width()) *
                                   static_cast<std::size_t>(depth_rays.height());
  if (depth_m.size() != depth_pixels) {
    throw Error("rectify depth: the depth image has " + std::to_string(depth_m.size()) +
                " pixels, the depth camera " + std::to_string(depth_rays.width()) + "x" +
                std::to_string(depth_rays.height()) + " = " + std::to_string(depth_pixels));
  }
  if (!(options.hole_fill_relative_tolerance >= 0.0)) {
    throw Error("rectify depth: hole_fill_relative_tolerance must be >= 0, got " +
                std::to_string(options.hole_fill_relative_tolerance));
  }
  RectifiedDepth out;
  out.pinhole = undistorted_pinhole(color, width, height);
  const camera::Intrinsics& pinhole = out.pinhole;

  std::vector<float> splat_m(static_cast<std::size_t>(width) * static_cast<std::size_t>(height),
                             0.0f);
  const Eigen::Matrix3d rotation = color_T_depth.linear();
  const Eigen::Vector3d translation = color_T_depth.translation();
  for (int v = 0; v < depth_rays.height(); ++v) {
    for (int u = 0; u < depth_rays.width(); ++u) {
      const float d = depth_m[static_cast<std::size_t>(v) * depth_rays.width() + u];
      const auto ray = depth_rays.ray(u, v);
      if (!(d > 0.0f) || !ray) continue;
      // Spelled out, operation by operation, as shaders/mask/rectify_splat.comp does it:
      // the GPU twin chooses the same pixel and z only with the same roundings.
      const double z_d = d;
      const double x_d = static_cast<double>(ray->x()) * z_d;
      const double y_d = static_cast<double>(ray->y()) * z_d;
      const auto row = [&](int i) {
        return rotation(i, 0) * x_d + rotation(i, 1) * y_d + rotation(i, 2) * z_d + translation(i);
      };
      const Eigen::Vector3d p_c(row(0), row(1), row(2));
      if (!(p_c.z() > 0.0)) continue;
      // Pixel centres at integers: the pixel whose centre is nearest owns the point.
      const double uc = std::floor(pinhole.fx * p_c.x() / p_c.z() + pinhole.cx + 0.5);
      const double vc = std::floor(pinhole.fy * p_c.y() / p_c.z() + pinhole.cy + 0.5);
      if (!(uc >= 0.0 && uc < width && vc >= 0.0 && vc < height)) continue;
      float& target = splat_m[static_cast<std::size_t>(vc) * static_cast<std::size_t>(width) +
                              static_cast<std::size_t>(uc)];
      const auto z = static_cast<float>(p_c.z());
      if (target == 0.0f || z < target) target = z;
    }
  }
  out.depth_m = fill_one_pixel_holes(std::move(splat_m), width, height,
                                     options.hole_fill_relative_tolerance);
  return out;
}

}  // namespace vkloco::mask
