#include "vkloco/camera/ray_table.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>

#include <gtest/gtest.h>

#include "camera/test_calibrations.hpp"
#include "vkloco/camera/camera_model.hpp"

namespace vkloco::camera {
namespace {

// shared/reference/azure_kinect.md, "Golden values", from the k4a SDK's transformation
// test: a 512x512 image of 1000 mm back-projected to int16 millimetres has this mean
// absolute coordinate over all 3 x 262144 values, and the SDK checks it to 1e-3.
constexpr double kGoldenPointCloudMean = 562.20976003011071;
constexpr double kGoldenTolerance = 1e-3;
constexpr float kDepth_mm = 1000.0f;

// The SDK's back-projection: x = floor(x_table d + 0.5) in float, invalid pixels 0, 0, 0.
template <typename RayAt>
double mean_absolute_coordinate_mm(int width, int height, RayAt&& ray_at) {
  double sum = 0.0;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const std::optional<Eigen::Vector2f> ray = ray_at(u, v);
      if (!ray) continue;
      sum += std::abs(static_cast<std::int16_t>(std::floor(ray->x() * kDepth_mm + 0.5f)));
      sum += std::abs(static_cast<std::int16_t>(std::floor(ray->y() * kDepth_mm + 0.5f)));
      sum += kDepth_mm;
    }
  }
  return sum / (3.0 * width * height);
}

double table_mean_mm(const Intrinsics& intrinsics) {
  const RayTable table(intrinsics);
  return mean_absolute_coordinate_mm(table.width(), table.height(),
                                     [&](int u, int v) { return table.ray(u, v); });
}

TEST(RayTable, ReproducesAzureKinectGoldenPointCloudMean) {
  // Measured: 562.20975875854492, 1.3e-6 (one rounded millimetre in 786432) below.
  EXPECT_NEAR(table_mean_mm(test::real_wfov_unit("sdk_test_unit")), kGoldenPointCloudMean,
              kGoldenTolerance);
}

// The SDK iterates in float. That path reproduces the golden mean too (measured
// 562.20975367228186, 6.4e-6 below), but less closely than the double path the table
// uses; both find the same valid pixels.
TEST(RayTable, SdkFaithfulFloatIterationAlsoReproducesTheGoldenMean) {
  const Intrinsics sdk_unit = test::real_wfov_unit("sdk_test_unit");
  const CameraModel<float> model(sdk_unit);
  const double mean = mean_absolute_coordinate_mm(512, 512, [&](int u, int v) {
    return model.unproject(Eigen::Vector2f(static_cast<float>(u), static_cast<float>(v)));
  });
  EXPECT_NEAR(mean, kGoldenPointCloudMean, kGoldenTolerance);
}

// The radius checks cannot see a p1/p2 swap (< 0.06 px); the golden mean can: measured
// 562.1568, 0.053 off.
TEST(RayTable, GoldenMeanCatchesSwappedTangentialTerms) {
  Intrinsics swapped = test::real_wfov_unit("sdk_test_unit");
  std::swap(swapped.p1, swapped.p2);
  EXPECT_GT(std::abs(table_mean_mm(swapped) - kGoldenPointCloudMean), kGoldenTolerance);
}

TEST(RayTable, ValidPixelsAreTheDiscInscribedInTheImage) {
  const RayTable table(test::real_wfov_unit("sdk_test_unit"));
  // shared/reference/azure_kinect.md: about 78.5 % (pi / 4) of the 262144 pixels.
  const double valid_fraction = static_cast<double>(table.valid_pixel_count()) / (512.0 * 512.0);
  EXPECT_NEAR(valid_fraction, 0.785, 0.005);
  EXPECT_TRUE(table.is_valid(256, 256));
  EXPECT_FALSE(table.is_valid(0, 0));
  EXPECT_FALSE(table.is_valid(511, 0));
  EXPECT_FALSE(table.is_valid(0, 511));
  EXPECT_FALSE(table.is_valid(511, 511));
}

TEST(RayTable, HoldsTheModelsUnprojectionAndKeepsInvalidPixelsInvalid) {
  const Intrinsics intrinsics = test::real_wfov_unit("device_c");
  const RayTable table(intrinsics);
  const CameraModel<double> model(intrinsics);
  ASSERT_EQ(table.rays().size(), 512u * 512u);
  ASSERT_EQ(table.validity().size(), 512u * 512u);
  std::size_t valid = 0;
  for (int v = 0; v < 512; v += 3) {
    for (int u = 0; u < 512; u += 3) {
      const auto expected = model.unproject(Eigen::Vector2d(u, v));
      const auto ray = table.ray(u, v);
      ASSERT_EQ(expected.has_value(), ray.has_value()) << "pixel " << u << ", " << v;
      EXPECT_EQ(table.validity()[static_cast<std::size_t>(v * 512 + u)], ray ? 1 : 0);
      if (!ray) {
        EXPECT_EQ(table.rays()[static_cast<std::size_t>(v * 512 + u)], Eigen::Vector2f::Zero());
        continue;
      }
      ++valid;
      EXPECT_EQ(*ray, expected->cast<float>());
    }
  }
  EXPECT_GT(valid, 0u);
}

TEST(RayTable, PinholeTableIsValidEverywhere) {
  const Intrinsics pinhole = test::vga_pinhole();
  const RayTable table(pinhole);
  EXPECT_EQ(table.valid_pixel_count(), 640u * 480u);
  const auto corner = table.ray(0, 0);
  ASSERT_TRUE(corner);
  EXPECT_FLOAT_EQ(corner->x(), static_cast<float>(-319.5 / 525.0));
  EXPECT_FLOAT_EQ(corner->y(), static_cast<float>(-239.5 / 524.0));
}

TEST(RayTable, EachPyramidLevelHasItsOwnTable) {
  const Intrinsics level0 = test::real_wfov_unit("sdk_test_unit");
  const RayTable level2(intrinsics_at_level(level0, 2));
  EXPECT_EQ(level2.width(), 128);
  EXPECT_NEAR(static_cast<double>(level2.valid_pixel_count()) / (128.0 * 128.0), 0.785, 0.02);
  // Level-2 pixel (64, 64) sees what level-0 pixel 64 * 4 + 1.5 = 257.5 sees.
  const auto coarse = level2.ray(64, 64);
  const auto fine = CameraModel<double>(level0).unproject(Eigen::Vector2d(257.5, 257.5));
  ASSERT_TRUE(coarse && fine);
  EXPECT_LE((coarse->cast<double>() - *fine).norm(), 1e-6);
}

}  // namespace
}  // namespace vkloco::camera
