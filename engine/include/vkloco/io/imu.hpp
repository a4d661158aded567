#pragma once
// The sequence folder's imu.txt (DESIGN.md, "Data formats"): a line per sample,
// `timestamp ax ay az gx gy gz`, the accelerometer in m/s^2 and the gyroscope in rad/s, both
// in the IMU frame, whose pose is calibration.json's imu_T_depth. `#` lines are comments.

#include <Eigen/Core>
#include <filesystem>
#include <span>
#include <vector>

namespace vkloco::io {

// One line of imu.txt: an accelerometer and gyroscope sample in the IMU's frame.
struct ImuSample {
  double timestamp_s = 0.0;
  // Specific force, R_wi^T (a_w - g_w): at rest it points up, 9.81 m/s^2 long.
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();
  // Angular velocity of the IMU frame, in that frame.
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();
};

// Reads imu.txt. Throws vkloco::Error naming the file and line for a wrong field count, a
// field that is not a finite number (NaN, inf) or a timestamp that does not increase.
std::vector<ImuSample> read_imu_samples(const std::filesystem::path& path);

// Writes imu.txt atomically, with a `#` header naming the fields and units. Throws
// vkloco::Error for a value that is not finite or a timestamp that does not increase once
// written to the microsecond, so that every file written reads back.
void write_imu_samples(const std::filesystem::path& path, std::span<const ImuSample> samples);

}  // namespace vkloco::io
