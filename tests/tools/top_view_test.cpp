#include "vkloco/top_view/top_view.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>

#include "support/error_of.hpp"

namespace vkloco::top_view {
namespace {

using ::testing::HasSubstr;

// Pixels of colour (r, g, b) within 40 per channel.
int count_near(const io::ColorImage& image, int r, int g, int b) {
  int n = 0;
  for (std::size_t i = 0; i + 2 < image.pixels.size(); i += 3) {
    n += std::abs(image.pixels[i] - r) < 40 && std::abs(image.pixels[i + 1] - g) < 40 &&
                 std::abs(image.pixels[i + 2] - b) < 40
             ? 1
             : 0;
  }
  return n;
}

TEST(TopView, ScaleBarIsOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(scale_bar_length_m(0.37), 0.2);
  EXPECT_DOUBLE_EQ(scale_bar_length_m(1.0), 1.0);
  EXPECT_DOUBLE_EQ(scale_bar_length_m(7.5), 5.0);
  EXPECT_NEAR(scale_bar_length_m(0.0123), 0.01, 1e-12);
}

// A 2 m square walk in the x-z plane (camera y down): the trajectory's blue, the keyframes'
// orange and the reference's green all appear, and nothing is drawn off the image.
TEST(TopView, DrawsTrajectoryKeyframesAndReference) {
  TopViewScene scene{.title = "square"};
  for (int i = 0; i <= 40; ++i) {
    const double s = i / 10.0;
    const Eigen::Vector3d p = s <= 1 ? Eigen::Vector3d(2 * s, 0, 0)
                            : s <= 2 ? Eigen::Vector3d(2, 0, 2 * (s - 1))
                            : s <= 3 ? Eigen::Vector3d(2 - 2 * (s - 2), 0, 2)
                                     : Eigen::Vector3d(0, 0, 2 - 2 * (s - 3));
    scene.trajectory_w.push_back(p);
    scene.reference_w.push_back(p + Eigen::Vector3d(0.05, 0, 0.05));
    if (i % 10 == 0) scene.keyframes_w.push_back(p);
  }
  const io::ColorImage image = draw_top_view(scene, {.width_px = 400, .height_px = 300});
  EXPECT_EQ(image.width, 400);
  EXPECT_EQ(image.height, 300);
  EXPECT_EQ(image.channels, 3);
  EXPECT_GT(count_near(image, 20, 90, 200), 200);   // trajectory
  EXPECT_GT(count_near(image, 230, 120, 0), 100);   // keyframes
  EXPECT_GT(count_near(image, 30, 160, 60), 200);   // reference
}

TEST(TopView, EmptySceneGivesABlankImageWithItsLegend) {
  const io::ColorImage image = draw_top_view({.title = "nothing"});
  EXPECT_EQ(image.width, 800);
  EXPECT_GT(count_near(image, 255, 255, 255), 800 * 800 / 2);
}

TEST(TopView, TooSmallAnImageIsRefused) {
  EXPECT_THAT(test::error_of([] { draw_top_view({}, {.width_px = 32, .height_px = 32}); }),
              HasSubstr("at least 64x64 pixels, got 32x32"));
}

}  // namespace
}  // namespace vkloco::top_view
