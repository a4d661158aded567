// A featureless room for the SLAM (issue 12, item 7): frames with depth but nothing for
// ORB to find must be lost, with no pose, never a pose the image does not support, and
// tracking must come back when the texture does. The frames are a textured wall 2 m in
// front of a pinhole camera that moves sideways: a fronto-parallel plane moves in the image
// by exactly fx * t / z pixels, so each frame is a shifted crop of one texture.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "icl_frames.hpp"
#include "vkloco/slam/slam.hpp"

namespace vkloco::slam {
namespace {

constexpr double kWall_m = 2.0;

// The wall's texture: blurred noise, rich in ORB corners at every scale, wide enough for
// the crops below.
cv::Mat wall_texture() {
  cv::Mat noise(480, 640 + 400, CV_8UC1);
  cv::RNG random(7);
  random.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::Mat texture;
  cv::GaussianBlur(noise, texture, cv::Size(0, 0), 2.0);
  cv::normalize(texture, texture, 0, 255, cv::NORM_MINMAX);
  return texture;
}

// The camera `shift_px` pixels to the right of its start: at x = shift_px * z / fx.
double camera_x_m(int shift_px) { return shift_px * kWall_m / testing::icl_camera().fx; }

RgbdFrame wall_frame(const cv::Mat& texture, int shift_px, double timestamp_s) {
  RgbdFrame frame;
  frame.timestamp_s = timestamp_s;
  frame.gray = texture(cv::Rect(shift_px, 0, 640, 480)).clone();
  frame.depth_m = cv::Mat(480, 640, CV_32FC1, cv::Scalar(kWall_m));
  return frame;
}

// The same wall, painted one grey: depth everywhere, no feature anywhere.
RgbdFrame bare_wall_frame(double timestamp_s) {
  RgbdFrame frame;
  frame.timestamp_s = timestamp_s;
  frame.gray = cv::Mat(480, 640, CV_8UC1, cv::Scalar(128));
  frame.depth_m = cv::Mat(480, 640, CV_32FC1, cv::Scalar(kWall_m));
  return frame;
}

SlamOptions deterministic_mapping() {
  SlamOptions options;
  options.deterministic = true;
  return options;
}

TEST(FeaturelessScene, ABareWallIsLostWithoutAPoseAndTrackingComesBackOnTheTexture) {
  const cv::Mat texture = wall_texture();
  Slam slam = Slam::create(testing::icl_camera(), deterministic_mapping());
  int frame = 0;
  const auto stamp = [&] { return frame++ / 30.0; };
  for (const int shift_px : {0, 4, 8}) {
    const TrackResult result = slam.track(wall_frame(texture, shift_px, stamp()));
    ASSERT_NE(result.state, TrackingState::lost) << "textured wall, shift " << shift_px << " px";
    EXPECT_NEAR(result.w_T_c->translation().x(), camera_x_m(shift_px), 0.01);
  }
  for (int i = 0; i < 3; ++i) {
    const TrackResult result = slam.track(bare_wall_frame(stamp()));
    EXPECT_EQ(result.state, TrackingState::lost) << "bare wall frame " << i;
    EXPECT_FALSE(result.w_T_c.has_value()) << "a pose from a frame with nothing to match";
  }
  const TrackResult back = slam.track(wall_frame(texture, 12, stamp()));
  ASSERT_NE(back.state, TrackingState::lost) << "the texture is back";
  EXPECT_NEAR(back.w_T_c->translation().x(), camera_x_m(12), 0.01);
  EXPECT_NEAR(back.w_T_c->translation().z(), 0.0, 0.01);
}

TEST(FeaturelessScene, MappingThatStartsOnABareWallHasNoPoseUntilTheTextureComes) {
  const cv::Mat texture = wall_texture();
  Slam slam = Slam::create(testing::icl_camera(), deterministic_mapping());
  const TrackResult first = slam.track(bare_wall_frame(0.0));
  EXPECT_EQ(first.state, TrackingState::lost);
  EXPECT_FALSE(first.w_T_c.has_value());
  EXPECT_EQ(slam.stats().keyframes, 0u) << "a keyframe with no feature";
  const TrackResult textured = slam.track(wall_frame(texture, 0, 1.0 / 30.0));
  EXPECT_NE(textured.state, TrackingState::lost);
}

}  // namespace
}  // namespace vkloco::slam
