#include "vkloco/slam_input/slam_input.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/error_of.hpp"
#include "support/gpu_fixture.hpp"
#include "support/shapes.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/slam_input/object_masker.hpp"

namespace vkloco::slam_input {
namespace {

using ::testing::HasSubstr;

camera::Intrinsics pinhole(int width, int height, double f) {
  return {.model = camera::LensModel::pinhole, .width = width, .height = height, .fx = f, .fy = f,
          .cx = (width - 1) / 2.0, .cy = (height - 1) / 2.0};
}

io::DepthImage constant_depth(int width, int height, std::uint16_t value) {
  return {.width = width, .height = height, .pixels = std::vector<std::uint16_t>(std::size_t(width * height), value)};
}

io::ColorImage constant_rgb(int width, int height, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  io::ColorImage image{.width = width, .height = height, .channels = 3, .pixels = {}};
  for (int i = 0; i < width * height; ++i) image.pixels.insert(image.pixels.end(), {r, g, b});
  return image;
}

camera::Calibration azure_kinect() {
  return camera::read_calibration(std::string(VKLOCO_ASSETS_DIR) + "/calibrations/azure_kinect_wfov_2x2binned.json");
}

TEST(SlamInput, RegisteredDataKeepTheCameraTheGreyAndTheDepthPixelForPixel) {
  const camera::Calibration calibration{.depth_scale = 0.0002, .depth = pinhole(8, 6, 10.0)};
  const SlamInput input = SlamInput::create(calibration);
  EXPECT_EQ(input.registration(), Registration::registered);
  EXPECT_EQ(input.camera(), calibration.depth);
  EXPECT_TRUE(input.c_T_depth().isApprox(Eigen::Isometry3d::Identity()));
  io::DepthImage depth = constant_depth(8, 6, 5000);
  depth.pixels[7] = 0;
  const slam::RgbdFrame frame = input.make_frame(2.5, depth, 2.51, constant_rgb(8, 6, 200, 100, 50));
  // The frame is of the colour's instant; the depth was taken 10 ms before it.
  EXPECT_DOUBLE_EQ(frame.timestamp_s, 2.51);
  EXPECT_NEAR(frame.depth_offset_s, -0.01, 1e-12);
  ASSERT_EQ(frame.gray.type(), CV_8UC1);
  ASSERT_EQ(frame.depth_m.type(), CV_32FC1);
  EXPECT_EQ(frame.gray.cols, 8);
  EXPECT_EQ(frame.gray.rows, 6);
  // BT.601: 0.299 R + 0.587 G + 0.114 B.
  EXPECT_NEAR(frame.gray.at<std::uint8_t>(3, 4), 0.299 * 200 + 0.587 * 100 + 0.114 * 50, 1.0);
  EXPECT_FLOAT_EQ(frame.depth_m.at<float>(0, 0), 1.0f);
  EXPECT_EQ(frame.depth_m.at<float>(0, 7), 0.0f);
}

TEST(SlamInput, SameIntrinsicsAndIdentityExtrinsicAreRegistered) {
  camera::Calibration calibration{.depth = pinhole(8, 6, 10.0)};
  EXPECT_TRUE(is_registered(calibration));
  calibration.color = calibration.depth;
  EXPECT_TRUE(is_registered(calibration));
  calibration.color_T_depth = Eigen::Isometry3d::Identity();
  EXPECT_TRUE(is_registered(calibration));
  calibration.color_T_depth->translation().x() = 0.03;
  EXPECT_FALSE(is_registered(calibration));
  calibration.color_T_depth = Eigen::Isometry3d::Identity();
  calibration.color->fx = 11.0;
  EXPECT_FALSE(is_registered(calibration));
}

TEST(SlamInput, AzureKinectIsRectifiedInto640x360ByDefault) {
  const camera::Calibration calibration = azure_kinect();
  ASSERT_TRUE(calibration.color.has_value());
  EXPECT_FALSE(is_registered(calibration));
  const ImageSize size = default_rectified_size(calibration);
  EXPECT_EQ(size.width, 640);
  EXPECT_EQ(size.height, 360);
  const SlamInput input = SlamInput::create(calibration);
  EXPECT_EQ(input.registration(), Registration::rectified);
  EXPECT_EQ(input.camera().model, camera::LensModel::pinhole);
  EXPECT_EQ(input.camera().width, 640);
  EXPECT_TRUE(input.c_T_depth().isApprox(*calibration.color_T_depth));
  const SlamInput smaller = SlamInput::create(calibration, {.rectified_width = 320, .rectified_height = 180});
  EXPECT_EQ(smaller.camera().width, 320);
  EXPECT_EQ(smaller.camera().height, 180);
}

// A wall 1 m in front of the depth camera, seen by the colour camera a few millimetres away
// and turned by about 6 deg: the centre of the pinhole sees it near 1 m, and a uniform colour
// stays uniform.
TEST(SlamInput, RectifiedWallKeepsItsDepthAtTheCentre) {
  const camera::Calibration calibration = azure_kinect();
  const SlamInput input = SlamInput::create(calibration);
  const slam::RgbdFrame frame = input.make_frame(
      0.0, constant_depth(calibration.depth.width, calibration.depth.height, 1000), 0.0,
      constant_rgb(calibration.color->width, calibration.color->height, 90, 90, 90));
  ASSERT_EQ(frame.depth_m.cols, 640);
  ASSERT_EQ(frame.depth_m.rows, 360);
  EXPECT_NEAR(frame.depth_m.at<float>(180, 320), 1.0f, 0.12f);
  EXPECT_NEAR(frame.gray.at<std::uint8_t>(180, 320), 90, 1);
}

TEST(SlamInput, ImagesOfTheWrongSizeAreNamed) {
  const SlamInput input = SlamInput::create({.depth = pinhole(8, 6, 10.0)});
  EXPECT_THAT(test::error_of([&] { input.make_frame(0.0, constant_depth(4, 6, 1), 0.0, constant_rgb(8, 6, 0, 0, 0)); }),
              HasSubstr("the depth image is 4x6, the depth camera is 8x6"));
  EXPECT_THAT(test::error_of([&] { input.make_frame(0.0, constant_depth(8, 6, 1), 0.0, constant_rgb(8, 5, 0, 0, 0)); }),
              HasSubstr("the colour image is 8x5"));
}

TEST(SlamInput, DepthOnlySequencesAreRefused) {
  io::Sequence sequence{.folder = "/data/walk"};
  EXPECT_THAT(test::error_of([&] { require_color(sequence); }),
              HasSubstr("/data/walk: a depth-only sequence (no rgb.txt); the SLAM detects its features in colour"));
}

TEST(NearestPose, TakesTheNearestWithinTheWindowOnly) {
  const std::vector<io::StampedPose> poses{{1.0, {}}, {1.1, {}}, {1.2, {}}};
  EXPECT_EQ(nearest_pose(poses, 1.1, 0.02), &poses[1]);
  EXPECT_EQ(nearest_pose(poses, 1.115, 0.02), &poses[1]);
  EXPECT_EQ(nearest_pose(poses, 1.19, 0.02), &poses[2]);
  EXPECT_EQ(nearest_pose(poses, 1.15, 0.02), nullptr);
  EXPECT_EQ(nearest_pose(poses, 0.5, 0.02), nullptr);
  EXPECT_EQ(nearest_pose(poses, 1.21, 0.02), &poses[2]);
  EXPECT_EQ(nearest_pose({}, 1.0, 0.02), nullptr);
}

class ObjectMaskerTest : public test::GpuTest {
 protected:
  // A 20 cm cube as an OBJ file, for the masker's model loader.
  std::filesystem::path write_cube() const {
    const test::Shape cube = test::make_box({0.2f, 0.2f, 0.2f}, 2);
    const std::filesystem::path path = std::filesystem::temp_directory_path() / "vkloco_slam_input_cube.obj";
    std::ofstream out(path);
    for (const Eigen::Vector3f& p : cube.positions) out << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
    for (std::size_t i = 0; i < cube.indices.size(); i += 3) {
      out << "f " << cube.indices[i] + 1 << " " << cube.indices[i + 1] + 1 << " " << cube.indices[i + 2] + 1 << "\n";
    }
    return path;
  }
};

// The cube 1 m ahead in front of a wall at 2 m: its pixels, and a margin around them, are 0
// in the SLAM's depth; the wall elsewhere keeps its depth; a frame without a pose within
// the window is not masked and is counted so.
TEST_F(ObjectMaskerTest, MaskedObjectPixelsAreZeroInTheSlamInput) {
  const camera::Calibration calibration{.depth_scale = 0.001, .depth = pinhole(96, 72, 100.0)};
  Eigen::Isometry3d c_T_o = Eigen::Isometry3d::Identity();
  c_T_o.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
  ObjectMasker masker = ObjectMasker::create(context(), calibration.depth,
                                             {{.model = write_cube(), .c_T_o = {{10.0, c_T_o}}, .name = "cube"}},
                                             {.margin_px = 3});
  const SlamInput input = SlamInput::create(calibration);
  io::DepthImage depth = constant_depth(96, 72, 2000);
  const std::size_t zeroed = masker.apply(10.01, depth);
  const slam::RgbdFrame frame = input.make_frame(10.01, depth, 10.01, constant_rgb(96, 72, 10, 20, 30));
  // The cube's front face at 0.9 m spans 100 * 0.1 / 0.9 = 11.1 px either side of the
  // principal point (47.5, 35.5); with the margin, 13 px either side of pixel (48, 36).
  const int cx = 48, cy = 36;
  for (int d = -13; d <= 13; ++d) {
    EXPECT_EQ(frame.depth_m.at<float>(cy, cx + d), 0.0f) << "column offset " << d;
    EXPECT_EQ(frame.depth_m.at<float>(cy + d, cx), 0.0f) << "row offset " << d;
  }
  EXPECT_FLOAT_EQ(frame.depth_m.at<float>(cy, cx + 20), 2.0f);
  EXPECT_FLOAT_EQ(frame.depth_m.at<float>(2, 2), 2.0f);
  // The 22 x 22 px face grown by 3 px, its corners rounded: about 28 x 28.
  EXPECT_GE(zeroed, std::size_t(26 * 26));
  EXPECT_LE(zeroed, std::size_t(29 * 29));

  io::DepthImage later = constant_depth(96, 72, 2000);
  EXPECT_EQ(masker.apply(10.05, later), 0u);
  EXPECT_EQ(later.pixels, constant_depth(96, 72, 2000).pixels);
  ASSERT_EQ(masker.counts().size(), 1u);
  EXPECT_EQ(masker.counts()[0].name, "cube");
  EXPECT_EQ(masker.counts()[0].masked_frames, 1u);
  EXPECT_EQ(masker.counts()[0].unposed_frames, 1u);
  EXPECT_EQ(masker.counts()[0].masked_pixels, zeroed);
}

TEST_F(ObjectMaskerTest, NegativeMarginIsRefused) {
  EXPECT_THAT(test::error_of([&] {
                ObjectMasker::create(context(), pinhole(8, 6, 10.0), {}, {.margin_px = -1});
              }),
              HasSubstr("the mask margin must be >= 0 pixels, got -1"));
}

}  // namespace
}  // namespace vkloco::slam_input
