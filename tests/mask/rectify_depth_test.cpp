#include "vkloco/mask/rectify_depth.hpp"

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>

#include "support/error_of.hpp"
#include "vkloco/camera/calibration.hpp"

namespace vkloco::mask {
namespace {

camera::Intrinsics small_pinhole(int width, int height) {
  camera::Intrinsics pinhole;
  pinhole.model = camera::LensModel::pinhole;
  pinhole.width = width;
  pinhole.height = height;
  pinhole.fx = 100.0;
  pinhole.fy = 100.0;
  pinhole.cx = (width - 1) / 2.0;
  pinhole.cy = (height - 1) / 2.0;
  return pinhole;
}

float& depth_at(std::vector<float>& depth_m, int width, int u, int v) {
  return depth_m[static_cast<std::size_t>(v) * width + u];
}

TEST(UndistortedPinhole, ScalesFocalLengthsAndMovesThePrincipalPointWithPixelCentres) {
  camera::Intrinsics color = small_pinhole(1280, 720);
  color.cx = 641.0;
  color.cy = 363.0;
  const camera::Intrinsics half = undistorted_pinhole(color, 640, 360);
  EXPECT_EQ(half.model, camera::LensModel::pinhole);
  EXPECT_DOUBLE_EQ(half.fx, 50.0);
  EXPECT_DOUBLE_EQ(half.fy, 50.0);
  // Pixels 0 and 1 of the full image are pixel 0 of the half one, centred at 0.5.
  EXPECT_DOUBLE_EQ(half.cx, (641.0 + 0.5) / 2.0 - 0.5);
  EXPECT_DOUBLE_EQ(half.cy, (363.0 + 0.5) / 2.0 - 0.5);
}

TEST(RectifyDepth, FrontoParallelPlaneWithIdentityExtrinsicKeepsItsDepthEverywhere) {
  const camera::Intrinsics depth_camera = small_pinhole(64, 48);
  const camera::RayTable rays(depth_camera);
  const std::vector<float> depth_m(64 * 48, 1.25f);
  for (const auto& [width, height] : {std::pair{64, 48}, std::pair{32, 24}}) {
    const RectifiedDepth rectified = rectify_depth_to_color(
        depth_m, rays, depth_camera, Eigen::Isometry3d::Identity(), width, height);
    ASSERT_EQ(rectified.depth_m.size(), static_cast<std::size_t>(width) * height);
    for (const float d : rectified.depth_m) EXPECT_FLOAT_EQ(d, 1.25f) << width;
  }
}

// The Azure Kinect's WFOV depth and 720p colour (assets/calibrations), a plane
// fronto-parallel to the depth camera at 1 m: in the colour frame it is the plane
// n . p = 1 + n . t with n = R e_z, so the pinhole ray r of a pixel meets it at
// z = (1 + n . t) / (n . r).
TEST(RectifyDepth, PlaneSeenByTheAzureKinectMatchesTheRayPlaneIntersection) {
  const camera::Calibration calibration = camera::read_calibration(
      std::filesystem::path(VKLOCO_ASSETS_DIR) / "calibrations" /
      "azure_kinect_wfov_2x2binned.json");
  const camera::RayTable rays(calibration.depth);
  const std::vector<float> depth_m(512 * 512, 1.0f);
  const Eigen::Isometry3d color_T_depth = *calibration.color_T_depth;
  const RectifiedDepth rectified =
      rectify_depth_to_color(depth_m, rays, *calibration.color, color_T_depth, 640, 360);

  const Eigen::Vector3d normal = color_T_depth.linear() * Eigen::Vector3d::UnitZ();
  const double offset = 1.0 + normal.dot(color_T_depth.translation());
  const camera::Intrinsics& pinhole = rectified.pinhole;
  int covered = 0;
  int central = 0;
  int central_covered = 0;
  for (int v = 0; v < 360; ++v) {
    for (int u = 0; u < 640; ++u) {
      const float d = rectified.depth_m[static_cast<std::size_t>(v) * 640 + u];
      const bool is_central = std::abs(u - 320) < 160 && std::abs(v - 180) < 90;
      central += is_central ? 1 : 0;
      if (d == 0.0f) continue;
      ++covered;
      central_covered += is_central ? 1 : 0;
      const Eigen::Vector3d ray((u - pinhole.cx) / pinhole.fx, (v - pinhole.cy) / pinhole.fy, 1.0);
      EXPECT_NEAR(d, offset / normal.dot(ray), 1e-3) << u << "," << v;
    }
  }
  // Where the depth is denser than the colour pinhole, the splats and the one-pixel
  // fill leave no hole.
  EXPECT_EQ(central_covered, central);
  // Towards the pinhole's edges its pixels are smaller in angle than the depth's and the
  // gaps two pixels wide (measured: 82.4 % of the whole image covered).
  EXPECT_GT(covered, 0.8 * 640 * 360);
}

// A colour camera 10 cm to the side: the pixel u of the depth camera at depth d lands on
// u + fx * 0.1 / d, so u = 10 at 0.5 m and u = 20 at 1 m both land on 30 (and with the
// camera on the other side, u = 40 at 1 m and u = 50 at 0.5 m on 30): the nearer wins
// whichever comes first.
TEST(RectifyDepth, NearerSurfaceWinsWhereTwoLandOnOnePixel) {
  const camera::Intrinsics camera = small_pinhole(64, 8);
  const camera::RayTable rays(camera);
  const int row = 3;
  for (const double side : {1.0, -1.0}) {
    std::vector<float> depth_m(64 * 8, 0.0f);
    const int near_u = side > 0 ? 10 : 50;
    const int far_u = side > 0 ? 20 : 40;
    depth_at(depth_m, 64, near_u, row) = 0.5f;
    depth_at(depth_m, 64, far_u, row) = 1.0f;
    Eigen::Isometry3d color_T_depth = Eigen::Isometry3d::Identity();
    color_T_depth.translation() = Eigen::Vector3d(0.1 * side, 0.0, 0.0);
    RectifiedDepth rectified = rectify_depth_to_color(depth_m, rays, camera, color_T_depth, 64, 8);
    int covered = 0;
    for (const float d : rectified.depth_m) covered += d > 0.0f ? 1 : 0;
    EXPECT_EQ(covered, 1) << side;
    EXPECT_FLOAT_EQ(depth_at(rectified.depth_m, 64, 30, row), 0.5f) << side;
  }
}

TEST(RectifyDepth, OnePixelHoleIsFilledAnd2x2And3x3HolesAreLeft) {
  const camera::Intrinsics camera = small_pinhole(32, 24);
  const camera::RayTable rays(camera);
  std::vector<float> depth_m(32 * 24, 2.0f);
  depth_at(depth_m, 32, 8, 8) = 0.0f;
  for (int v = 14; v < 17; ++v) {
    for (int u = 20; u < 23; ++u) depth_at(depth_m, 32, u, v) = 0.0f;
  }
  for (int v = 4; v < 6; ++v) {
    for (int u = 20; u < 22; ++u) depth_at(depth_m, 32, u, v) = 0.0f;
  }
  RectifiedDepth rectified =
      rectify_depth_to_color(depth_m, rays, camera, Eigen::Isometry3d::Identity(), 32, 24);
  EXPECT_FLOAT_EQ(depth_at(rectified.depth_m, 32, 8, 8), 2.0f);
  for (int v = 0; v < 24; ++v) {
    for (int u = 0; u < 32; ++u) {
      const bool in_big_hole = (u >= 20 && u < 23 && v >= 14 && v < 17) ||
                               (u >= 20 && u < 22 && v >= 4 && v < 6);
      EXPECT_EQ(depth_at(rectified.depth_m, 32, u, v), in_big_hole ? 0.0f : 2.0f) << u << "," << v;
    }
  }
}

// A line one pixel wide (here a column) is a one-pixel hole along its length; where a
// hole column crosses a hole row only the diagonals have both ends, and still two of them.
TEST(RectifyDepth, CrossingOnePixelLinesAreFilledWithTheMeanOfTheirNeighbours) {
  const camera::Intrinsics camera = small_pinhole(16, 16);
  const camera::RayTable rays(camera);
  std::vector<float> depth_m(16 * 16, 0.0f);
  for (int v = 0; v < 16; ++v) {
    for (int u = 0; u < 16; ++u) {
      depth_at(depth_m, 16, u, v) = 1.0f + 0.001f * static_cast<float>(u);
    }
  }
  for (int i = 0; i < 16; ++i) {
    depth_at(depth_m, 16, 7, i) = 0.0f;
    depth_at(depth_m, 16, i, 5) = 0.0f;
  }
  RectifiedDepth rectified =
      rectify_depth_to_color(depth_m, rays, camera, Eigen::Isometry3d::Identity(), 16, 16);
  EXPECT_NEAR(depth_at(rectified.depth_m, 16, 7, 10), 1.007f, 1e-6);
  EXPECT_NEAR(depth_at(rectified.depth_m, 16, 3, 5), 1.003f, 1e-6);
  EXPECT_NEAR(depth_at(rectified.depth_m, 16, 7, 5), 1.007f, 1e-6);
}

TEST(RectifyDepth, HoleOnADepthEdgeIsLeft) {
  const camera::Intrinsics camera = small_pinhole(16, 16);
  const camera::RayTable rays(camera);
  std::vector<float> depth_m(16 * 16, 0.0f);
  for (int v = 0; v < 16; ++v) {
    for (int u = 0; u < 16; ++u) depth_at(depth_m, 16, u, v) = u < 8 ? 1.0f : 1.1f;
  }
  depth_at(depth_m, 16, 8, 8) = 0.0f;
  RectifiedDepth rectified =
      rectify_depth_to_color(depth_m, rays, camera, Eigen::Isometry3d::Identity(), 16, 16);
  EXPECT_EQ(depth_at(rectified.depth_m, 16, 8, 8), 0.0f);
}

TEST(RectifyDepth, ErrorsNameTheInputAndTheExpectation) {
  const camera::Intrinsics camera = small_pinhole(16, 16);
  const camera::RayTable rays(camera);
  const std::vector<float> depth_m(15 * 16, 1.0f);
  EXPECT_EQ(test::error_of([&] {
              rectify_depth_to_color(depth_m, rays, camera, Eigen::Isometry3d::Identity(), 8, 8);
            }),
            "rectify depth: the depth image has 240 pixels, the depth camera 16x16 = 256");
  EXPECT_EQ(test::error_of([&] { undistorted_pinhole(camera, 0, 8); }),
            "undistorted pinhole: the size must be positive, got 0x8");
}

}  // namespace
}  // namespace vkloco::mask
