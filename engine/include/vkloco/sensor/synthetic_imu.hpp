#pragma once
// The synthetic Azure Kinect's IMU: gyroscope and accelerometer samples (io/imu.hpp) of an
// IMU rigidly attached to the depth camera at imu_T_depth, derived from the camera's
// trajectory in the world, with white noise and a constant bias per axis. Samples are a
// pure function of (trajectory, imu_T_depth, options): the same seed gives the same bytes.
//
// The scenarios' world (scenario.hpp) has z up and its floor at z = 0, so gravity is
// -9.80665 m/s^2 along z, and an IMU at rest reads +9.80665 m/s^2 along the world's +z
// rotated into its frame.

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <numbers>
#include <vector>

#include "vkloco/io/imu.hpp"

namespace vkloco::sensor {

// The rate of `vkloco synth`'s imu.txt. The Azure Kinect samples its LSM6DSM IMU at
// 1.6 kHz and reports to the host at 208 Hz (hardware specification, "Motion sensor");
// 200 Hz is a round rate of the same kind, plenty for a gravity prior or preintegration
// between 30 Hz frames, and every 0.1 s it meets a frame's timestamp.
inline constexpr double kAzureKinectImuRateHz = 200.0;

inline constexpr double kStandardGravityMps2 = 9.80665;

// White noise densities and the spread of the per-axis constant biases. The defaults are
// the Azure Kinect's, whose IMU is an ST LSM6DSM (hardware specification: "LSM6DSMUS"; not
// a Bosch part) that its firmware runs in high-performance mode (Azure-Kinect-Sensor-SDK
// issue 1787). Densities: the LSM6DSM datasheet's typical values in that mode, 3.8 mdps/√Hz
// and 90 µg/√Hz; at 200 Hz that is 9.4e-4 rad/s and 0.0125 m/s^2 per sample, as the gyroscope
// "Noise" of 0.00095 in the SDK test unit's factory calibration
// (tests/data/calibrations/azure_kinect_sdk_test_unit.json). Biases: the SDK's samples are
// raw, without the factory bias model (as its users note, SDK issue 667), so they carry the
// part's offsets: a real unit's factory bias model starts at -0.028, 0.041 and -0.001 (SDK issue
// 1926), and users see about -0.13 m/s^2 on the accelerometer's x and y at rest (SDK issue
// 1273).
struct ImuNoiseOptions {
  double gyro_noise_density_radps_per_sqrt_hz = 3.8e-3 * std::numbers::pi / 180.0;
  double accel_noise_density_mps2_per_sqrt_hz = 90e-6 * kStandardGravityMps2;
  double gyro_bias_sigma_radps = 0.03;
  double accel_bias_sigma_mps2 = 0.1;
};

// No noise and no bias: samples are the exact motion.
ImuNoiseOptions imu_noise_free();

// The synthetic IMU's rate, noise, seed and the world's gravity.
struct ImuOptions {
  double rate_hz = kAzureKinectImuRateHz;
  ImuNoiseOptions noise;
  std::uint64_t seed = 0;
  Eigen::Vector3d gravity_w{0.0, 0.0, -kStandardGravityMps2};  // the scenarios' world: z up
};

// The constant biases that every sample of a sensor with these options carries, drawn from
// normal distributions of the options' spreads with the seed.
struct ImuBias {
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();
};
// The constant accelerometer and gyroscope biases drawn for `options`' seed.
ImuBias imu_bias(const ImuOptions& options);

// The depth camera in the world, w_T_c, at any time (also somewhat before 0 and after the
// end: each sample looks half a sample period to either side).
using CameraTrajectory = std::function<Eigen::Isometry3d(double t_s)>;

// Samples k = 0, 1, ... at t_k = k / rate_hz, until the first at or after end_s, so that
// their intervals cover [0, end_s]. Each sample averages the motion over its interval, as
// the sensor's samples average its faster internal ones: with T = 1 / rate_hz, the
// gyroscope is the mean angular velocity over [t_k - T/2, t_k + T/2], log(R_wi(t_k - T/2)^T
// R_wi(t_k + T/2)) / T, whose exponential is that interval's rotation exactly; the
// accelerometer is the specific force R_wi(t_k)^T (a_w - g_w) with a_w the central second
// difference of the IMU's position over t_k +- T, a triangle-weighted mean of the
// acceleration that keeps every change of velocity (a speed that jumps gives one bounded
// sample, not a spike). For smooth motion both differ from the instantaneous values by
// O(T^2), far below the noise: 7e-5 rad/s and 7e-4 m/s^2 for a head that nods 0.5 rad at
// 0.8 Hz and bobs 2 cm at 1.8 Hz. Throws vkloco::Error for a rate that is not > 0 or a
// negative end_s.
std::vector<io::ImuSample> synthesize_imu(const CameraTrajectory& w_T_c, const Eigen::Isometry3d& imu_T_depth,
                                          double end_s, const ImuOptions& options = {});

}  // namespace vkloco::sensor
