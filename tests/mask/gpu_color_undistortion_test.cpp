#include "vkloco/mask/gpu_color_undistortion.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "support/error_of.hpp"
#include "support/gpu_fixture.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/mask/rectify_depth.hpp"
#include "vkloco/mask/undistort_color.hpp"

namespace vkloco::mask {
namespace {

class GpuColorUndistortionTest : public test::GpuTest {};

camera::Intrinsics kinect_color() {
  return *camera::read_calibration(std::filesystem::path(VKLOCO_ASSETS_DIR) / "calibrations" /
                                   "azure_kinect_wfov_2x2binned.json")
              .color;
}

io::ColorImage random_image(int width, int height, int channels, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> byte(0, 255);
  io::ColorImage image{width, height, channels,
                       std::vector<std::uint8_t>(static_cast<std::size_t>(width) * height * channels)};
  for (std::uint8_t& b : image.pixels) b = static_cast<std::uint8_t>(byte(rng));
  return image;
}

// Random bytes make every bilinear weight and rounding count; the Azure Kinect's 720p
// colour into its 640 x 360 pinhole (assets/calibrations) leaves pixels without a source
// at the corners, which must be black with alpha 0 on both paths.
TEST_F(GpuColorUndistortionTest, AzureKinectColourGivesTheCpuBytesForRgbAndRgba) {
  const camera::Intrinsics color = kinect_color();
  const ColorUndistortion reference(color, undistorted_pinhole(color, 640, 360));
  GpuColorUndistortion gpu = GpuColorUndistortion::create(context(), reference);
  const auto without_source = std::count_if(reference.source_pixels().begin(), reference.source_pixels().end(),
                                            [](const Eigen::Vector2f& uv) { return std::isnan(uv.x()); });
  EXPECT_GT(without_source, 0);
  for (const int channels : {3, 4}) {
    const io::ColorImage rgb = random_image(color.width, color.height, channels, unsigned(channels));
    const io::ColorImage expected = reference.apply(rgb);
    const io::ColorImage undistorted = gpu.apply(rgb);
    ASSERT_EQ(undistorted.width, 640);
    ASSERT_EQ(undistorted.height, 360);
    ASSERT_EQ(undistorted.channels, channels);
    EXPECT_EQ(undistorted.pixels, expected.pixels) << channels << " channels";
  }
}

// Odd sizes, 3 channels: rows and the image end in the middle of a 32-bit word.
TEST_F(GpuColorUndistortionTest, OddSizesGiveTheCpuBytes) {
  camera::Intrinsics color = kinect_color();
  color = camera::resized(color, 33, 19);
  for (const auto& [width, height] : {std::pair{21, 13}, std::pair{33, 19}, std::pair{1, 1}}) {
    const ColorUndistortion reference(color, undistorted_pinhole(color, width, height));
    GpuColorUndistortion gpu = GpuColorUndistortion::create(context(), reference);
    const io::ColorImage rgb = random_image(33, 19, 3, unsigned(width));
    EXPECT_EQ(gpu.apply(rgb).pixels, reference.apply(rgb).pixels) << width << "x" << height;
  }
}

TEST_F(GpuColorUndistortionTest, ErrorsAreTheCpuReferences) {
  const camera::Intrinsics color = camera::resized(kinect_color(), 32, 18);
  const ColorUndistortion reference(color, undistorted_pinhole(color, 16, 9));
  GpuColorUndistortion gpu = GpuColorUndistortion::create(context(), reference);
  for (const io::ColorImage& bad : {random_image(31, 18, 3, 1), random_image(32, 18, 2, 1)}) {
    const std::string expected = test::error_of([&] { reference.apply(bad); });
    EXPECT_NE(expected, "no error");
    EXPECT_EQ(test::error_of([&] { gpu.apply(bad); }), expected);
  }
}

}  // namespace
}  // namespace vkloco::mask
