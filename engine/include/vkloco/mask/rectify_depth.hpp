#pragma once
// The masked depth seen from the colour camera, as the SLAM reads RGB-D: every valid
// depth pixel forward-projected through color_T_depth into an undistorted pinhole of the
// colour camera, nearest surface first, one-pixel holes filled.

#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "vkloco/camera/intrinsics.hpp"
#include "vkloco/camera/ray_table.hpp"

namespace vkloco::mask {

// The distortion-free pinhole with the colour camera's focal lengths and principal point
// scaled to width x height. Pixel centres stay at integers (camera::Intrinsics), so the
// principal point moves as pixel centres do: cx' = (cx + 0.5) * width / color.width - 0.5
// (same for y). Throws vkloco::Error for invalid intrinsics or a size that is not positive.
camera::Intrinsics undistorted_pinhole(const camera::Intrinsics& color, int width, int height);

// How rectify_depth_to_color fills and rejects pixels.
struct RectifyOptions {
  // A hole is filled only where the neighbours it is filled from agree within this
  // fraction of the nearest one's depth (max - min <= tolerance * min); elsewhere it sits
  // on a depth edge and a filled value would invent a surface. 2 % keeps a wall at 60 deg
  // incidence (about 1 % per colour pixel at 1 m) and drops a 10 cm step at 1 m.
  double hole_fill_relative_tolerance = 0.02;
};

// Row-major depth along the pinhole's z in metres, 0 = none, and the pinhole.
struct RectifiedDepth {
  camera::Intrinsics pinhole;
  std::vector<float> depth_m;
};

// Back-projects every pixel of `depth_m` (row-major z in metres of the depth camera whose
// rays are `depth_rays`; 0 = none) to a point, moves it by color_T_depth and splats it on
// the pinhole pixel whose centre is nearest to its projection; where several land on one
// pixel the nearest (smallest z) wins. A pixel that got none is then filled when it is a
// one-pixel hole: at least two of the four lines through it (horizontal, vertical, the
// two diagonals) have a pixel with depth on both sides; its value is the mean of those
// pixels, provided they agree within options.hole_fill_relative_tolerance. Passes repeat
// until none fills a pixel, so one-pixel-wide gaps and their crossings close; a hole at
// least two pixels wide in every direction (2x2, 3x3, a two-pixel band) stays 0, as do
// the image's border pixels. Throws vkloco::Error when depth_m does not match the ray
// table's size, for a negative tolerance, or for the errors of undistorted_pinhole().
//
// The Azure Kinect's WFOV depth at 1 m (the plane of tests/mask) covers every pixel of
// the central half of a 640x360 colour pinhole and 82 % of the whole: towards the
// pinhole's edges its pixels shrink in angle faster than the depth's, and the gaps
// there are two pixels wide.
RectifiedDepth rectify_depth_to_color(std::span<const float> depth_m,
                                      const camera::RayTable& depth_rays,
                                      const camera::Intrinsics& color,
                                      const Eigen::Isometry3d& color_T_depth, int width,
                                      int height, const RectifyOptions& options = {});

}  // namespace vkloco::mask
