// imu.txt (DESIGN.md, "Data formats"): `timestamp ax ay az gx gy gz`, read and written like
// the folder's other text files, every error naming the file and the line.
#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "temp_folder.hpp"
#include "vkloco/io/imu.hpp"

namespace vkloco::io {
namespace {

using ::testing::HasSubstr;
using test::error_of;

class ImuFile : public test::TempFolderTest {};

std::vector<ImuSample> walking_samples() {
  std::vector<ImuSample> samples;
  for (int k = 0; k < 400; ++k) {
    const double t = 1305031102.0 + k / 200.0;  // TUM-like epoch stamps at 200 Hz
    samples.push_back({.timestamp_s = t,
                       .accel_mps2 = {0.3 * std::sin(k * 0.1), 9.80665 + 1e-4 * k, -0.0125 * std::cos(k * 0.3)},
                       .gyro_radps = {2.96 * std::sin(k * 0.05), -9.4e-4, 1e-7 * k}});
  }
  return samples;
}

TEST_F(ImuFile, WrittenSamplesReadBack) {
  const std::vector<ImuSample> written = walking_samples();
  write_imu_samples(folder() / "imu.txt", written);
  const std::vector<ImuSample> read = read_imu_samples(folder() / "imu.txt");
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    // Microsecond timestamps (TUM's) and nine significant digits.
    EXPECT_NEAR(read[i].timestamp_s, written[i].timestamp_s, 1e-6) << i;
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_NEAR(read[i].accel_mps2[axis], written[i].accel_mps2[axis], 1e-8 * std::abs(written[i].accel_mps2[axis]));
      EXPECT_NEAR(read[i].gyro_radps[axis], written[i].gyro_radps[axis], 1e-8 * std::abs(written[i].gyro_radps[axis]));
    }
  }
}

TEST_F(ImuFile, SkipsCommentsAndBlankLines) {
  write_text("imu.txt", "# IMU samples\n# timestamp ax ay az gx gy gz\n\n0.000 0 0 9.81 0 0 0\n  # note\n0.005 0.1 -0.2 9.7 0.01 0.02 -0.03\n");
  const std::vector<ImuSample> samples = read_imu_samples(folder() / "imu.txt");
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_EQ(samples[1].timestamp_s, 0.005);
  EXPECT_EQ(samples[1].accel_mps2, Eigen::Vector3d(0.1, -0.2, 9.7));
  EXPECT_EQ(samples[1].gyro_radps, Eigen::Vector3d(0.01, 0.02, -0.03));
}

TEST_F(ImuFile, MalformedLineNamesFileAndLine) {
  const auto path = write_text("imu.txt", "# t ax ay az gx gy gz\n0 0 0 9.81 0 0 0\n0.005 0 0 9.81 0 0\n");
  EXPECT_THAT(error_of([&] { read_imu_samples(path); }),
              HasSubstr(path.string() + ":3: expected 7 fields 'timestamp ax ay az gx gy gz', got 6"));
  write_text("imu.txt", "0 0 0 9.81 0 0 zero\n");
  EXPECT_THAT(error_of([&] { read_imu_samples(path); }),
              HasSubstr(path.string() + ":1: field 7 must be a finite number, got 'zero'"));
}

TEST_F(ImuFile, TimestampsThatDoNotIncreaseNameFileAndLine) {
  const auto path = write_text("imu.txt", "0.010 0 0 9.81 0 0 0\n0.005 0 0 9.81 0 0 0\n");
  EXPECT_THAT(error_of([&] { read_imu_samples(path); }), HasSubstr(path.string() + ":2: timestamp 0.005 does not increase"));
  write_text("imu.txt", "# a repeated sample\n0.005 0 0 9.81 0 0 0\n0.005 0 0 9.81 0 0 0\n");
  EXPECT_THAT(error_of([&] { read_imu_samples(path); }), HasSubstr(path.string() + ":3: timestamp 0.005 does not increase"));
}

TEST_F(ImuFile, NanNamesFileAndLine) {
  const auto path = write_text("imu.txt", "0 0 0 9.81 0 0 0\n0.005 0 nan 9.81 0 0 0\n");
  EXPECT_THAT(error_of([&] { read_imu_samples(path); }),
              HasSubstr(path.string() + ":2: field 3 must be a finite number, got 'nan'"));
  write_text("imu.txt", "0 0 0 9.81 0 0 0\n0.005 0 0 9.81 0 -inf 0\n");
  EXPECT_THAT(error_of([&] { read_imu_samples(path); }),
              HasSubstr(path.string() + ":2: field 6 must be a finite number, got '-inf'"));
}

TEST_F(ImuFile, MissingFileIsNamed) {
  EXPECT_THAT(error_of([&] { read_imu_samples(folder() / "imu.txt"); }), HasSubstr("imu.txt"));
}

TEST_F(ImuFile, WriteRefusesWhatWouldNotReadBack) {
  std::vector<ImuSample> samples = walking_samples();
  samples[7].gyro_radps.y() = std::numeric_limits<double>::quiet_NaN();
  const auto path = folder() / "imu.txt";
  EXPECT_THAT(error_of([&] { write_imu_samples(path, samples); }), HasSubstr("imu.txt: IMU sample 7 has a value that is not finite"));
  samples = walking_samples();
  samples[3].timestamp_s = samples[2].timestamp_s + 2e-7;  // the same microsecond in the file
  EXPECT_THAT(error_of([&] { write_imu_samples(path, samples); }),
              HasSubstr("imu.txt: IMU sample 3 at 1305031102.010000 s does not come after the one before"));
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace vkloco::io
