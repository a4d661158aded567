#include "vkloco/mask/undistort_color.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>

#include <gtest/gtest.h>

#include "support/error_of.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/camera/camera_model.hpp"
#include "vkloco/mask/rectify_depth.hpp"

namespace vkloco::mask {
namespace {

camera::Intrinsics kinect_color() {
  return *camera::read_calibration(std::filesystem::path(VKLOCO_ASSETS_DIR) / "calibrations" /
                                   "azure_kinect_wfov_2x2binned.json")
              .color;
}

// A colour that is a smooth function of the ray (x, y) = (X/Z, Y/Z): red and green
// grow with x and y, blue marks "has a ray".
std::uint8_t red_of(double x) { return static_cast<std::uint8_t>(std::lround(128.0 + 80.0 * x)); }
std::uint8_t green_of(double y) {
  return static_cast<std::uint8_t>(std::lround(128.0 + 80.0 * y));
}
constexpr std::uint8_t kBlue = 200;

// The Azure Kinect's 720p colour camera (strong rational distortion) imaging the
// function of the ray; after undistortion each pinhole pixel must show the function of
// its own pinhole ray, up to rounding and bilinear interpolation (1 level; measured 0.56 against
// the unrounded function).
TEST(UndistortColor, EachPixelShowsTheColourOfItsPinholeRay) {
  const camera::Intrinsics color = kinect_color();
  const camera::CameraModel<double> model(color);
  const std::size_t bytes = std::size_t{3} * color.width * color.height;
  io::ColorImage distorted{color.width, color.height, 3, std::vector<std::uint8_t>(bytes, 0)};
  for (int v = 0; v < color.height; ++v) {
    for (int u = 0; u < color.width; ++u) {
      const auto xy = model.unproject(Eigen::Vector2d(u, v));
      if (!xy) continue;
      std::uint8_t* pixel = &distorted.pixels[(static_cast<std::size_t>(v) * color.width + u) * 3];
      pixel[0] = red_of(xy->x());
      pixel[1] = green_of(xy->y());
      pixel[2] = kBlue;
    }
  }
  const camera::Intrinsics pinhole = undistorted_pinhole(color, 640, 360);
  const io::ColorImage undistorted = undistort_color(distorted, color, pinhole);
  ASSERT_EQ(undistorted.width, 640);
  ASSERT_EQ(undistorted.height, 360);
  ASSERT_EQ(undistorted.channels, 3);

  int sampled = 0;
  for (int v = 0; v < 360; ++v) {
    for (int u = 0; u < 640; ++u) {
      const std::uint8_t* pixel = &undistorted.pixels[(static_cast<std::size_t>(v) * 640 + u) * 3];
      // Outside the colour image, or interpolated with a pixel that has no ray.
      if (pixel[2] != kBlue) continue;
      ++sampled;
      const double x = (u - pinhole.cx) / pinhole.fx;
      const double y = (v - pinhole.cy) / pinhole.fy;
      EXPECT_NEAR(pixel[0], red_of(x), 1) << u << "," << v;
      EXPECT_NEAR(pixel[1], green_of(y), 1) << u << "," << v;
    }
  }
  // The pinhole has the colour camera's focal length, so barrel distortion pushes only
  // its outer rim outside the colour image (measured: 89.7 % of the pixels sampled).
  EXPECT_GT(sampled, 0.8 * 640 * 360);
  EXPECT_EQ(undistorted.pixels[(static_cast<std::size_t>(180) * 640 + 320) * 3 + 2], kBlue);
}

// With a pinhole colour camera the resampling is the identity on pixel centres.
TEST(UndistortColor, PinholeColourAtItsOwnSizeIsUnchangedAndAlphaIsKept) {
  camera::Intrinsics color;
  color.model = camera::LensModel::pinhole;
  color.width = 8;
  color.height = 6;
  color.fx = color.fy = 10.0;
  color.cx = 3.5;
  color.cy = 2.5;
  io::ColorImage rgba{8, 6, 4, {}};
  for (int i = 0; i < 8 * 6 * 4; ++i) rgba.pixels.push_back(static_cast<std::uint8_t>(i));
  EXPECT_EQ(undistort_color(rgba, color, undistorted_pinhole(color, 8, 6)).pixels, rgba.pixels);
}

TEST(UndistortColor, ErrorsNameTheInputAndTheExpectation) {
  const camera::Intrinsics color = kinect_color();
  const ColorUndistortion undistortion(color, undistorted_pinhole(color, 64, 36));
  const io::ColorImage small{640, 360, 3, std::vector<std::uint8_t>(640 * 360 * 3, 0)};
  EXPECT_EQ(test::error_of([&] { undistortion.apply(small); }),
            "undistort colour: the image is 640x360, the colour camera 1280x720");
  const io::ColorImage grey{1280, 720, 1, std::vector<std::uint8_t>(1280 * 720, 0)};
  EXPECT_EQ(test::error_of([&] { undistortion.apply(grey); }),
            "undistort colour: the image must have 3 or 4 channels, got 1");
  EXPECT_EQ(test::error_of([&] { ColorUndistortion(color, color); }),
            "undistort colour: the target camera's model must be \"pinhole\", got "
            "\"brown_conrady\"");
}

}  // namespace
}  // namespace vkloco::mask
