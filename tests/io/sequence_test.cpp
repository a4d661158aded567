#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "temp_folder.hpp"
#include "vkloco/io/sequence.hpp"

namespace vkloco::io {
namespace {

using ::testing::HasSubstr;
using test::error_of;

class SequenceFolder : public test::TempFolderTest {
 protected:
  static camera::Calibration small_calibration() {
    camera::Calibration c;
    c.depth = {.model = camera::LensModel::pinhole, .width = 8, .height = 6, .fx = 5, .fy = 5, .cx = 3.5, .cy = 2.5};
    c.color = camera::Intrinsics{.model = camera::LensModel::pinhole, .width = 4, .height = 2, .fx = 3, .fy = 3,
                                 .cx = 1.5, .cy = 0.5};
    return c;
  }
  static DepthImage depth_image(std::uint16_t value) {
    return {.width = 8, .height = 6, .pixels = std::vector<std::uint16_t>(48, value)};
  }
  static ColorImage color_image(std::uint8_t value) {
    return {.width = 4, .height = 2, .channels = 3, .pixels = std::vector<std::uint8_t>(24, value)};
  }
  std::filesystem::path out() const { return folder() / "seq"; }

  void write_two_frames(const SequenceWriterOptions& options = {}) const {
    SequenceWriter writer = SequenceWriter::create(out(), small_calibration(), options);
    for (int i = 0; i < 2; ++i) {
      const double t = i / 30.0;
      writer.add_depth(t, depth_image(std::uint16_t(1000 + i)));
      writer.add_rgb(t, color_image(std::uint8_t(10 + i)));
      Eigen::Isometry3d w_T_c = Eigen::Isometry3d::Identity();
      w_T_c.translation().x() = 0.01 * i;
      writer.add_groundtruth(t, w_T_c);
      writer.add_object(t, "bobbin", w_T_c.inverse());
    }
    writer.finish();
  }
};

TEST_F(SequenceFolder, WrittenSequenceReadsBack) {
  write_two_frames();
  const Sequence s = read_sequence(out());
  EXPECT_EQ(s.calibration.depth, small_calibration().depth);
  ASSERT_EQ(s.depth.size(), 2u);
  ASSERT_EQ(s.rgb.size(), 2u);
  EXPECT_EQ(s.depth[1].path, std::filesystem::path("depth/0.033333.png"));
  EXPECT_EQ(read_depth(s, 1).pixels, depth_image(1001).pixels);
  EXPECT_EQ(read_rgb(s, 0).pixels, color_image(10).pixels);
  ASSERT_EQ(s.groundtruth.size(), 2u);
  EXPECT_NEAR(s.groundtruth[1].pose.translation().x(), 0.01, 1e-9);
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].name, "bobbin");
  const std::vector<FramePair> pairs = associate_frames(s);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[1].rgb, std::optional<std::size_t>(1));
}

TEST_F(SequenceFolder, ImuSamplesAndTheirFrameLoadWithTheSequence) {
  camera::Calibration calibration = small_calibration();
  Eigen::Isometry3d imu_T_depth = Eigen::Isometry3d::Identity();
  imu_T_depth.linear() = Eigen::AngleAxisd(0.1, Eigen::Vector3d(0.2, 1, 0).normalized()).toRotationMatrix();
  imu_T_depth.translation() = Eigen::Vector3d(-0.0511, 0.0035, 0.0014);
  calibration.imu_T_depth = imu_T_depth;
  SequenceWriter writer = SequenceWriter::create(out(), calibration);
  writer.add_depth(0.0, depth_image(1));
  for (int k = 0; k < 8; ++k) {
    writer.add_imu({.timestamp_s = k / 200.0, .accel_mps2 = {0.1 * k, -9.8, 0.2}, .gyro_radps = {0.0, 0.01 * k, -0.5}});
  }
  writer.finish();
  const Sequence s = read_sequence(out());
  ASSERT_EQ(s.imu.size(), 8u);
  EXPECT_EQ(s.imu[5].timestamp_s, 0.025);
  EXPECT_EQ(s.imu[5].accel_mps2, Eigen::Vector3d(0.5, -9.8, 0.2));
  EXPECT_EQ(s.imu[5].gyro_radps, Eigen::Vector3d(0.0, 0.05, -0.5));
  ASSERT_TRUE(s.calibration.imu_T_depth);
  EXPECT_TRUE(s.calibration.imu_T_depth->isApprox(imu_T_depth, 1e-12));
  // Overwriting with a sequence that has no IMU leaves no stale imu.txt behind.
  write_two_frames({.overwrite = true});
  EXPECT_FALSE(std::filesystem::exists(out() / "imu.txt"));
  EXPECT_TRUE(read_sequence(out()).imu.empty());
}

TEST_F(SequenceFolder, ImuErrorsNameFileAndLine) {
  write_two_frames();
  write_text("seq/imu.txt", "0 0 0 9.81 0 0 0\n0.005 0 0 9.81 0 0 nan\n");
  EXPECT_THAT(error_of([&] { read_sequence(out()); }), HasSubstr("imu.txt:2: field 7 must be a finite number, got 'nan'"));
}

TEST_F(SequenceFolder, DepthOnlySequenceHasNoRgb) {
  SequenceWriter writer = SequenceWriter::create(out(), small_calibration());
  writer.add_depth(0.5, depth_image(7));
  writer.finish();
  EXPECT_FALSE(std::filesystem::exists(out() / "rgb.txt"));
  EXPECT_FALSE(std::filesystem::exists(out() / "rgb"));
  const Sequence s = read_sequence(out());
  EXPECT_TRUE(s.rgb.empty());
  EXPECT_TRUE(s.groundtruth.empty());
  EXPECT_FALSE(associate_frames(s)[0].rgb.has_value());
}

TEST_F(SequenceFolder, PlainTumDatasetLoadsWithTheCallersCalibration) {
  // TUM's layout: no calibration.json, rgb and depth at their own times, a comment header.
  std::filesystem::create_directories(out() / "depth");
  std::filesystem::create_directories(out() / "rgb");
  write_depth_png(out() / "depth/1305031102.160407.png", depth_image(5000));
  write_color_png(out() / "rgb/1305031102.175304.png", color_image(1));
  write_color_png(out() / "rgb/1305031102.211214.png", color_image(2));
  write_text("seq/depth.txt", "# depth maps\n# file: 'rgbd_dataset_freiburg1_xyz.bag'\n# timestamp filename\n"
                              "1305031102.160407 depth/1305031102.160407.png\n");
  write_text("seq/rgb.txt", "# color images\n1305031102.175304 rgb/1305031102.175304.png\n"
                            "1305031102.211214 rgb/1305031102.211214.png\n");
  EXPECT_THAT(error_of([&] { read_sequence(out()); }), HasSubstr("seq: no calibration.json"));
  camera::Calibration tum = small_calibration();
  tum.depth_scale = 1.0 / 5000.0;
  const Sequence s = read_sequence(out(), {.calibration = tum});
  EXPECT_EQ(s.calibration.depth_scale, 1.0 / 5000.0);
  EXPECT_EQ(read_depth(s, 0).pixels[0], 5000);
  const std::vector<FramePair> pairs = associate_frames(s);
  EXPECT_EQ(pairs[0].rgb, std::optional<std::size_t>(0));  // 14.9 ms apart, within 20 ms
}

TEST_F(SequenceFolder, ListErrorsNameFileAndLine) {
  write_two_frames();
  write_text("seq/depth.txt", "# timestamp filename\n0 depth/0.000000.png\n0.1 depth/missing.png\n");
  EXPECT_THAT(error_of([&] { read_sequence(out()); }),
              HasSubstr("depth.txt:3: listed image depth/missing.png does not exist"));
  write_text("seq/depth.txt", "0 depth/0.000000.png extra\n");
  EXPECT_THAT(error_of([&] { read_sequence(out()); }), HasSubstr("depth.txt:1: expected 2 fields 'timestamp path', got 3"));
  write_text("seq/depth.txt", "0.1 depth/0.000000.png\n0.1 depth/0.033333.png\n");
  EXPECT_THAT(error_of([&] { read_sequence(out()); }), HasSubstr("depth.txt:2: timestamp 0.1 does not increase"));
  write_text("seq/rgb.txt", "zero rgb/0.000000.png\n");
  write_text("seq/depth.txt", "0 depth/0.000000.png\n");
  EXPECT_THAT(error_of([&] { read_sequence(out()); }), HasSubstr("rgb.txt:1: field 1 must be a finite number, got 'zero'"));
}

TEST_F(SequenceFolder, MissingPiecesAreErrors) {
  EXPECT_THAT(error_of([&] { read_sequence(folder() / "nowhere"); }), HasSubstr("nowhere: no such sequence folder"));
  EXPECT_THAT(error_of([&] { read_sequence(folder()); }), HasSubstr("not a sequence folder, depth.txt is missing"));
  write_two_frames();
  write_text("seq/calibration.json", "{}");
  EXPECT_THAT(error_of([&] { read_sequence(out()); }), HasSubstr("calibration.json"));
}

TEST_F(SequenceFolder, ImageOfTheWrongSizeIsAnError) {
  write_two_frames();
  write_depth_png(out() / "depth/0.000000.png", {.width = 2, .height = 2, .pixels = {1, 2, 3, 4}});
  const Sequence s = read_sequence(out());
  EXPECT_THAT(error_of([&] { read_depth(s, 0); }),
              HasSubstr("0.000000.png: the image is 2x2, the calibration's depth camera is 8x6"));
  SequenceWriter writer = SequenceWriter::create(folder() / "other", small_calibration());
  EXPECT_THAT(error_of([&] { writer.add_rgb(0, color_image(1)); writer.add_depth(0, {.width = 1, .height = 1, .pixels = {1}}); }),
              HasSubstr("a depth image of 1x1 does not fit the calibration's 8x6 camera"));
}

TEST_F(SequenceFolder, NonEmptyFolderNeedsOverwriteWhichKeepsForeignFiles) {
  write_two_frames();
  write_text("seq/notes.md", "my notes");
  EXPECT_THAT(error_of([&] { write_two_frames(); }), HasSubstr("seq: the output folder is not empty; refusing to overwrite it"));
  write_text("seq/depth/stale.png", "old");
  write_two_frames({.overwrite = true});
  EXPECT_TRUE(std::filesystem::exists(out() / "notes.md"));
  EXPECT_FALSE(std::filesystem::exists(out() / "depth/stale.png"));
  EXPECT_EQ(read_sequence(out()).depth.size(), 2u);
}

TEST_F(SequenceFolder, UnwritableOutputIsAnError) {
  write_text("file", "x");
  EXPECT_THAT(error_of([&] { SequenceWriter::create(folder() / "file", small_calibration()); }),
              HasSubstr("file: the output exists and is not a folder"));
  EXPECT_THAT(error_of([&] { SequenceWriter::create(folder() / "file" / "seq", small_calibration()); }),
              HasSubstr("cannot create the output folder"));
}

TEST_F(SequenceFolder, BytesWrittenCountsEveryFile) {
  SequenceWriter writer = SequenceWriter::create(out(), small_calibration());
  writer.add_depth(0, depth_image(1));
  writer.finish();
  std::uintmax_t on_disk = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(out())) {
    if (e.is_regular_file()) on_disk += e.file_size();
  }
  EXPECT_EQ(writer.bytes_written(), on_disk);
}

}  // namespace
}  // namespace vkloco::io
