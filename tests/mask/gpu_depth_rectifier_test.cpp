#include "vkloco/mask/gpu_depth_rectifier.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "support/error_of.hpp"
#include "support/gpu_fixture.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/mask/rectify_depth.hpp"

namespace vkloco::mask {
namespace {

class GpuDepthRectifierTest : public test::GpuTest {};

camera::Calibration kinect() {
  return camera::read_calibration(std::filesystem::path(VKLOCO_ASSETS_DIR) / "calibrations" /
                                  "azure_kinect_wfov_2x2binned.json");
}

camera::Intrinsics small_pinhole(int width, int height) {
  return {.model = camera::LensModel::pinhole, .width = width, .height = height, .fx = 100.0, .fy = 100.0,
          .cx = (width - 1) / 2.0, .cy = (height - 1) / 2.0};
}

// The rectified depth's bits: the GPU must give the CPU's floats exactly, not nearly.
std::vector<std::uint32_t> bits(const std::vector<float>& depth_m) {
  std::vector<std::uint32_t> out(depth_m.size());
  std::memcpy(out.data(), depth_m.data(), depth_m.size() * sizeof(float));
  return out;
}

int covered(const std::vector<float>& depth_m) {
  int n = 0;
  for (const float d : depth_m) n += d > 0.0f ? 1 : 0;
  return n;
}

// GPU against CPU on one depth image: no pixel may differ in a single bit.
void expect_cpu_bits(const gpu::Context& context, const std::vector<float>& depth_m, const camera::RayTable& rays,
                     const camera::Intrinsics& color, const Eigen::Isometry3d& color_T_depth, int width, int height,
                     const RectifyOptions& options = {}) {
  const RectifiedDepth expected = rectify_depth_to_color(depth_m, rays, color, color_T_depth, width, height, options);
  GpuDepthRectifier gpu = GpuDepthRectifier::create(context, rays, color, color_T_depth, width, height, options);
  const RectifiedDepth rectified = gpu.rectify(depth_m);
  EXPECT_EQ(rectified.pinhole, expected.pinhole);
  ASSERT_EQ(rectified.depth_m.size(), expected.depth_m.size());
  const std::vector<std::uint32_t> gpu_bits = bits(rectified.depth_m);
  const std::vector<std::uint32_t> cpu_bits = bits(expected.depth_m);
  int differing = 0;
  for (std::size_t i = 0; i < cpu_bits.size(); ++i) {
    if (gpu_bits[i] != cpu_bits[i] && ++differing <= 5) {
      ADD_FAILURE() << "pixel " << i % std::size_t(width) << "," << i / std::size_t(width) << ": GPU "
                    << rectified.depth_m[i] << ", CPU " << expected.depth_m[i];
    }
  }
  EXPECT_EQ(differing, 0);
  EXPECT_GT(covered(expected.depth_m), 0);
}

// The plane of the CPU reference's test (1 m, fronto-parallel to the WFOV depth camera) in
// the 640 x 360 pinhole of the Azure Kinect's colour camera: splats, z-buffer collisions
// and two hole-filling passes at the pinhole's edges.
TEST_F(GpuDepthRectifierTest, AzureKinectPlaneGivesTheCpuBits) {
  const camera::Calibration calibration = kinect();
  const camera::RayTable rays(calibration.depth);
  expect_cpu_bits(context(), std::vector<float>(512 * 512, 1.0f), rays, *calibration.color,
                  *calibration.color_T_depth, 640, 360);
}

// A step (left half 0.8 m, right half 1.5 m, tilted by 1 mm per column) hides the far
// side's points behind the near side's where both land on a pixel, and its edge is where
// the hole fill must refuse to bridge; the small pinhole gathers several depth pixels per
// pixel, so the z-buffer decides most of them.
TEST_F(GpuDepthRectifierTest, AzureKinectStepGivesTheCpuBitsAtTwoPinholeSizes) {
  const camera::Calibration calibration = kinect();
  const camera::RayTable rays(calibration.depth);
  std::vector<float> depth_m(512 * 512);
  for (int v = 0; v < 512; ++v) {
    for (int u = 0; u < 512; ++u) depth_m[std::size_t(v) * 512 + u] = (u < 256 ? 0.8f : 1.5f) + 0.001f * float(u);
  }
  for (const auto& [width, height] : {std::pair{640, 360}, std::pair{160, 90}}) {
    expect_cpu_bits(context(), depth_m, rays, *calibration.color, *calibration.color_T_depth, width, height);
  }
}

// Noisy depth (1 m +- 1 cm) with 30 % of the pixels missing: holes of one and more pixels
// everywhere, neighbours that agree within some tolerances and not others.
TEST_F(GpuDepthRectifierTest, AzureKinectNoisyDepthWithHolesGivesTheCpuBitsForEveryTolerance) {
  const camera::Calibration calibration = kinect();
  const camera::RayTable rays(calibration.depth);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> noise(-0.01f, 0.01f);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<float> depth_m(512 * 512);
  for (float& d : depth_m) d = unit(rng) < 0.3 ? 0.0f : 1.0f + noise(rng);
  for (const double tolerance : {0.0, 0.005, 0.02, 0.1}) {
    SCOPED_TRACE(tolerance);
    expect_cpu_bits(context(), depth_m, rays, *calibration.color, *calibration.color_T_depth, 640, 360,
                    {.hole_fill_relative_tolerance = tolerance});
  }
}

// Identity extrinsic and the same pinhole: the splat is the depth itself, and the holes are
// the ones cut: one pixel (filled with its neighbours' mean), two pixels wide in a row (its
// vertical and diagonal lines still have both ends: filled) and 2 x 2 (left).
TEST_F(GpuDepthRectifierTest, HolesOfOneAndTwoPixelsAreFilledOrLeftAsOnTheCpu) {
  const camera::Intrinsics camera = small_pinhole(32, 24);
  const camera::RayTable rays(camera);
  std::vector<float> depth_m(32 * 24);
  for (int v = 0; v < 24; ++v) {
    for (int u = 0; u < 32; ++u) depth_m[std::size_t(v) * 32 + u] = 2.0f + 0.01f * float(v);
  }
  const auto at = [](int u, int v) { return std::size_t(v) * 32 + std::size_t(u); };
  depth_m[at(8, 8)] = 0.0f;
  depth_m[at(12, 16)] = depth_m[at(13, 16)] = 0.0f;
  depth_m[at(20, 4)] = depth_m[at(21, 4)] = depth_m[at(20, 5)] = depth_m[at(21, 5)] = 0.0f;
  GpuDepthRectifier gpu = GpuDepthRectifier::create(context(), rays, camera, Eigen::Isometry3d::Identity(), 32, 24);
  const RectifiedDepth rectified = gpu.rectify(depth_m);
  const RectifiedDepth expected = rectify_depth_to_color(depth_m, rays, camera, Eigen::Isometry3d::Identity(), 32, 24);
  EXPECT_EQ(bits(rectified.depth_m), bits(expected.depth_m));
  EXPECT_FLOAT_EQ(rectified.depth_m[at(8, 8)], 2.08f);
  EXPECT_FLOAT_EQ(rectified.depth_m[at(12, 16)], 2.16f);
  EXPECT_EQ(rectified.depth_m[at(20, 4)], 0.0f);
  EXPECT_EQ(rectified.depth_m[at(21, 5)], 0.0f);
  EXPECT_EQ(gpu.last_fill_passes(), 2);
}

// A two-pixel-wide diagonal staircase has no pixel with two lines across it but at its
// ends; each pass closes one pixel more from each end (27 passes on 16 x 16, counted by
// running the rule by hand in a script), far more than one submission's batch, and
// everything closes but the pixel on the border.
TEST_F(GpuDepthRectifierTest, StaircaseClosingOnePixelPerPassRunsAsManyPassesAsTheCpu) {
  const camera::Intrinsics camera = small_pinhole(16, 16);
  const camera::RayTable rays(camera);
  std::vector<float> depth_m(16 * 16, 1.0f);
  for (int i = 1; i < 15; ++i) {
    depth_m[std::size_t(i) * 16 + std::size_t(i)] = 0.0f;
    depth_m[std::size_t(i) * 16 + std::size_t(i - 1)] = 0.0f;
  }
  GpuDepthRectifier gpu = GpuDepthRectifier::create(context(), rays, camera, Eigen::Isometry3d::Identity(), 16, 16);
  const RectifiedDepth rectified = gpu.rectify(depth_m);
  EXPECT_EQ(gpu.last_fill_passes(), 27);
  EXPECT_EQ(bits(rectified.depth_m),
            bits(rectify_depth_to_color(depth_m, rays, camera, Eigen::Isometry3d::Identity(), 16, 16).depth_m));
  EXPECT_EQ(covered(rectified.depth_m), 16 * 16 - 1);
  EXPECT_EQ(rectified.depth_m[16], 0.0f);
}

TEST_F(GpuDepthRectifierTest, ErrorsNameTheInputAndTheExpectation) {
  const camera::Intrinsics camera = small_pinhole(16, 16);
  const camera::RayTable rays(camera);
  GpuDepthRectifier gpu = GpuDepthRectifier::create(context(), rays, camera, Eigen::Isometry3d::Identity(), 8, 8);
  EXPECT_EQ(test::error_of([&] { gpu.rectify(std::vector<float>(15 * 16, 1.0f)); }),
            "GPU depth rectification: the depth image has 240 pixels, the depth camera 16x16 = 256");
  EXPECT_EQ(test::error_of([&] {
              GpuDepthRectifier::create(context(), rays, camera, Eigen::Isometry3d::Identity(), 8, 8,
                                        {.hole_fill_relative_tolerance = -0.1});
            }),
            "GPU depth rectification: hole_fill_relative_tolerance must be >= 0, got -0.100000");
  EXPECT_EQ(test::error_of([&] {
              GpuDepthRectifier::create(context(), rays, camera, Eigen::Isometry3d::Identity(), 0, 8);
            }),
            "undistorted pinhole: the size must be positive, got 0x8");
}

}  // namespace
}  // namespace vkloco::mask
