#include "vkloco/mask/render_reuse.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>

#include "vkloco/error.hpp"

namespace vkloco::mask {
namespace {

// How the bound reaches from the cells' corners to every pixel of the final silhouette.
//
// 1. Between corners. Over one flat cell the image motion g(p) = pi(T_f p) - pi(T_r p) is
//    affine up to second order, and the length of an affine vector field over a
//    triangle is largest at a corner (a convex function). The remainder of linear
//    interpolation over a triangle of diameter h is at most h^2 / 2 times g's second
//    derivative along the cell, which is the difference of pi's second derivatives at
//    the two poses: at most |d3 pi| m + 2 |d2 pi| theta for a 3-D motion m of the cell and
//    a rotation theta between the poses. With the pinhole's |d2 pi| ~ 2 J / z and
//    |d3 pi| ~ 6 J / z^2 (J the projection's px per metre at the cell, z its depth), the
//    remainder is about h^2 J (3 m / z^2 + 2 theta / z): for 4 cm cells, 0.05 px after a
//    correction of 2 px at 0.6 m (5 mm, 0.01 rad), 0.7 px after the margin's 8 px at 0.4 m
//    (13 mm, 0.1 rad). interpolation_px() adds this estimate, from the frame's own m,
//    theta and z and J at the nearest corner, to the corners' largest motion.
// 2. Pixel centres. Silhouettes are sampled at pixel centres. A final silhouette pixel x
//    lies within d of a point y of the drawn silhouette; where that silhouette is locally
//    a half-plane at the scale of a pixel, some drawn pixel centre lies within d + the
//    half diagonal sqrt(2)/2 of x. Rounded up to whole pixels, that is the dilation's
//    extra. A part thinner than a pixel that vanished between pixel centres in the render
//    or a sharp convex corner can need more; the margin absorbs that, as it absorbs the
//    same rasterization error of a second render.
// So the bound exceeds the surface's true largest motion by less than 1 px (the two
// terms, before rounding up), and its corner term is that motion's own lower bound. What
// a silhouette needs can be less: the bobbin's outline moves less than its fastest
// points, and it needed 0-2 px less than the bound; a box slid across the view needed
// exactly the bound, the half diagonal included (tests/track/mask_reuse_test.cpp).
constexpr double kPixelCentrePx = 0.70710678118654752;

std::string to_text(double value) { return std::to_string(value); }

// The largest image motion of any point of the surface over that of its cell corners,
// per the estimate of point 1 above.
double interpolation_px(double cell_m, double px_per_m, double motion_m, double rotation_rad, double z_min_m) {
  return cell_m * cell_m * px_per_m * (3.0 * motion_m / (z_min_m * z_min_m) + 2.0 * rotation_rad / z_min_m);
}

}  // namespace

RenderReuse::RenderReuse(const camera::Intrinsics& depth_camera, const RenderReuseOptions& options)
    : camera_(depth_camera), options_(options) {}

RenderReuse RenderReuse::create(const camera::Intrinsics& depth_camera, const RenderReuseOptions& options) {
  camera::validate(depth_camera, "depth camera");
  if (options.margin_px < 0) throw Error("render reuse: margin_px must be >= 0, got " + std::to_string(options.margin_px));
  if (!(options.near_m > 0.0 && options.far_m > options.near_m && std::isfinite(options.far_m))) {
    throw Error("render reuse: the render's range must satisfy 0 < near_m < far_m, got " + to_text(options.near_m) +
                " and " + to_text(options.far_m));
  }
  if (!(options.max_cell_m > 0.0 && std::isfinite(options.max_cell_m))) {
    throw Error("render reuse: max_cell_m must be > 0 metres, got " + to_text(options.max_cell_m));
  }
  return RenderReuse(depth_camera, options);
}

std::uint32_t RenderReuse::add_model(std::span<const Eigen::Vector3f> positions_m,
                                     std::span<const std::uint32_t> triangle_indices) {
  if (positions_m.empty() || triangle_indices.size() < 3 || triangle_indices.size() % 3 != 0) {
    throw Error("render reuse: a model needs positions and three indices per triangle, got " +
                std::to_string(positions_m.size()) + " positions and " + std::to_string(triangle_indices.size()) +
                " indices");
  }
  for (std::uint32_t i : triangle_indices) {
    if (i >= positions_m.size()) {
      throw Error("render reuse: index " + std::to_string(i) + " out of range (" + std::to_string(positions_m.size()) +
                  " positions)");
    }
  }
  // Meshes repeat a position for each normal or texture coordinate it has; each is
  // projected once.
  Surface surface;
  std::vector<std::uint32_t> point_of(positions_m.size());
  {
    std::map<std::array<float, 3>, std::uint32_t> seen;
    for (std::size_t i = 0; i < positions_m.size(); ++i) {
      const Eigen::Vector3f& p = positions_m[i];
      const auto [at, added] = seen.try_emplace({p.x(), p.y(), p.z()}, std::uint32_t(surface.points_o.size()));
      if (added) surface.points_o.push_back(p.cast<double>());
      point_of[i] = at->second;
    }
  }
  // Cells longer than max_cell_m are halved across their longest side until none is; a
  // side's midpoint is shared by the cells on both sides of it, so that a long thin
  // triangle costs a row of cells, not a grid.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
  const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
    const auto [at, added] = midpoints.try_emplace({std::min(a, b), std::max(a, b)}, std::uint32_t(surface.points_o.size()));
    if (added) surface.points_o.push_back(0.5 * (surface.points_o[a] + surface.points_o[b]));
    return at->second;
  };
  std::vector<std::array<std::uint32_t, 3>> pending;
  for (std::size_t t = 0; t < triangle_indices.size(); t += 3) {
    pending.push_back({point_of[triangle_indices[t]], point_of[triangle_indices[t + 1]], point_of[triangle_indices[t + 2]]});
    while (!pending.empty()) {
      const std::array<std::uint32_t, 3> cell = pending.back();
      pending.pop_back();
      int longest = 0;
      double longest_m = 0.0;
      for (int k = 0; k < 3; ++k) {
        const double side_m = (surface.points_o[cell[std::size_t(k)]] - surface.points_o[cell[std::size_t((k + 1) % 3)]]).norm();
        if (side_m > longest_m) longest = k, longest_m = side_m;
      }
      if (longest_m <= options_.max_cell_m) {
        surface.cells.push_back(cell);
        surface.cell_m = std::max(surface.cell_m, longest_m);
        continue;
      }
      const std::uint32_t a = cell[std::size_t(longest)], b = cell[std::size_t((longest + 1) % 3)],
                          c = cell[std::size_t((longest + 2) % 3)];
      const std::uint32_t m = midpoint(a, b);
      pending.push_back({a, m, c});
      pending.push_back({m, b, c});
    }
  }
  surfaces_.push_back(std::move(surface));
  return std::uint32_t(surfaces_.size() - 1);
}

ObjectDisplacement RenderReuse::displacement(std::uint32_t model, const std::optional<Eigen::Isometry3d>& rendered_c_T_o,
                                             const Eigen::Isometry3d& final_c_T_o) const {
  if (model >= surfaces_.size()) throw Error("render reuse: no model " + std::to_string(model));
  const Surface& surface = surfaces_[model];
  const camera::Intrinsics& in = camera_.intrinsics();
  struct Projected {
    Eigen::Vector3d p_c;
    std::optional<Eigen::Vector2d> uv;
  };
  const std::size_t points = surface.points_o.size();
  std::vector<Projected> at_final(points), at_rendered(rendered_c_T_o ? points : 0);
  for (std::size_t i = 0; i < points; ++i) {
    Projected& f = at_final[i];
    f.p_c = final_c_T_o * surface.points_o[i];
    f.uv = camera_.project(f.p_c);
    if (!rendered_c_T_o) continue;
    Projected& r = at_rendered[i];
    r.p_c = *rendered_c_T_o * surface.points_o[i];
    r.uv = camera_.project(r.p_c);
  }
  const auto in_range = [&](const Projected& p) { return p.p_c.z() > options_.near_m && p.p_c.z() < options_.far_m; };
  // Pixel centres are at integers: the image covers [-0.5, size - 0.5).
  const auto in_image = [&](const Eigen::Vector2d& uv) {
    return uv.x() >= -0.5 && uv.y() >= -0.5 && uv.x() < in.width - 0.5 && uv.y() < in.height - 0.5;
  };

  ObjectDisplacement out{.drawn = true, .max_corner_px = 0.0};
  double motion_m = 0.0, z_min_m = options_.far_m;
  std::optional<std::uint32_t> nearest;  // the rendered corner nearest the camera
  bool any_shown = false;
  for (const std::array<std::uint32_t, 3>& cell : surface.cells) {
    const Projected* f[3] = {&at_final[cell[0]], &at_final[cell[1]], &at_final[cell[2]]};
    // Depth along z is affine over a flat cell: corners all on one side of the range
    // put the whole cell there.
    const bool all_near = std::all_of(f, f + 3, [&](const Projected* p) { return p->p_c.z() <= options_.near_m; });
    const bool all_far = std::all_of(f, f + 3, [&](const Projected* p) { return p->p_c.z() >= options_.far_m; });
    if (all_near || all_far) continue;
    const int projected = int(std::count_if(f, f + 3, [](const Projected* p) { return p->uv.has_value(); }));
    // All corners beyond the metric radius: a 4 cm cell cannot reach back inside it but
    // by a sliver far below a pixel.
    if (projected == 0) continue;
    if (projected == 3) {
      Eigen::AlignedBox2d box;
      for (const Projected* p : f) box.extend(*p->uv);
      // A cell is as straight in the image as the mesh's edges (the renderer draws them
      // straight too), so its corners' box holds it.
      if (box.max().x() < -0.5 || box.max().y() < -0.5 || box.min().x() >= in.width - 0.5 ||
          box.min().y() >= in.height - 0.5) {
        continue;
      }
    }
    // The cell shows in the final image: the render must have drawn all of it, and each
    // corner's motion must be known.
    any_shown = true;
    if (!rendered_c_T_o || projected < 3) {
      out.drawn = false;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const Projected& r = at_rendered[cell[std::size_t(k)]];
      if (!r.uv || !in_range(r) || !in_image(*r.uv)) {
        out.drawn = false;
        continue;
      }
      out.max_corner_px = std::max(out.max_corner_px, (*f[k]->uv - *r.uv).norm());
      motion_m = std::max(motion_m, (f[k]->p_c - r.p_c).norm());
      z_min_m = std::min({z_min_m, r.p_c.z(), f[k]->p_c.z()});
      if (!nearest || r.p_c.z() < at_rendered[*nearest].p_c.z()) nearest = cell[std::size_t(k)];
    }
  }
  if (!out.drawn) out.max_corner_px = std::numeric_limits<double>::infinity();
  if (out.drawn && any_shown && out.max_corner_px > 0.0) {
    const Eigen::Isometry3d delta = final_c_T_o * rendered_c_T_o->inverse();
    const double rotation_rad = Eigen::AngleAxisd(delta.linear()).angle();
    // The projection's scale (px per metre) where it is largest, nearest the camera.
    const auto projected = camera_.project_with_jacobian(at_rendered[*nearest].p_c);
    const double px_per_m = projected ? projected->d_uv.norm() : 0.0;
    out.interpolation_px =
        interpolation_px(surface.cell_m, px_per_m, motion_m, rotation_rad, std::max(z_min_m, options_.near_m));
  }
  return out;
}

ReuseDecision RenderReuse::decide(std::span<const ObjectMotion> objects) const {
  ReuseDecision decision{.reuse = true, .dilation_px = options_.margin_px, .extra_px = 0, .objects = {}};
  double bound_px = 0.0;
  for (const ObjectMotion& o : objects) {
    const ObjectDisplacement& d = decision.objects.emplace_back(displacement(o.model, o.rendered_c_T_o, o.final_c_T_o));
    decision.reuse = decision.reuse && d.drawn;
    if (d.drawn && d.max_corner_px > 0.0) bound_px = std::max(bound_px, d.max_corner_px + d.interpolation_px + kPixelCentrePx);
  }
  if (!decision.reuse) return decision;
  // Identical poses draw identical pixels: nothing to add.
  decision.extra_px = int(std::ceil(std::min(bound_px, 1e6)));
  decision.reuse = decision.extra_px <= options_.margin_px;
  if (decision.reuse) decision.dilation_px = options_.margin_px + decision.extra_px;
  return decision;
}

}  // namespace vkloco::mask
