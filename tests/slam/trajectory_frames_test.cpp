// SlamOptions::trajectory_frames: a long run keeps only its latest frames' poses (the soak,
// issue 12 item 6, found every frame's 280 bytes kept). Frames: a textured wall 2 m in
// front of a pinhole camera moving sideways, each a shifted crop of one texture.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "icl_frames.hpp"
#include "vkloco/slam/slam.hpp"

namespace vkloco::slam {
namespace {

RgbdFrame wall_frame(const cv::Mat& texture, int shift_px, double timestamp_s) {
  RgbdFrame frame;
  frame.timestamp_s = timestamp_s;
  frame.gray = texture(cv::Rect(shift_px, 0, 640, 480)).clone();
  frame.depth_m = cv::Mat(480, 640, CV_32FC1, cv::Scalar(2.0));
  return frame;
}

std::vector<double> stamps_of(const std::vector<FramePose>& poses) {
  std::vector<double> stamps;
  for (const FramePose& p : poses) stamps.push_back(p.timestamp_s);
  return stamps;
}

TEST(SlamTrajectory, KeepsOnlyTheLatestFramesWhenBounded) {
  cv::Mat noise(480, 700, CV_8UC1), texture;
  cv::RNG(7).fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(noise, texture, cv::Size(0, 0), 2.0);
  cv::normalize(texture, texture, 0, 255, cv::NORM_MINMAX);
  SlamOptions bounded{.deterministic = true, .trajectory_frames = 2};
  SlamOptions unbounded{.deterministic = true};
  Slam latest = Slam::create(testing::icl_camera(), bounded);
  Slam all = Slam::create(testing::icl_camera(), unbounded);
  for (int f = 0; f < 4; ++f) {
    ASSERT_NE(latest.track(wall_frame(texture, 4 * f, f / 30.0)).state, TrackingState::lost) << "frame " << f;
    all.track(wall_frame(texture, 4 * f, f / 30.0));
  }
  EXPECT_EQ(stamps_of(latest.trajectory()), (std::vector<double>{2 / 30.0, 3 / 30.0}));
  EXPECT_EQ(stamps_of(all.trajectory()).size(), 4u);
  EXPECT_EQ(latest.stats().tracked_frames, 4u);
}

}  // namespace
}  // namespace vkloco::slam
