// The synthetic Azure Kinect's IMU against motion known in closed form, against the
// scenarios' ground truth (the gyroscope integrated between frames, the accelerometer
// against the frames' positions), and at rest. Tolerances come from the noise densities:
// each test also shows that a wrong sign or a missing term would break it.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "vkloco/camera/calibration.hpp"
#include "vkloco/error.hpp"
#include "vkloco/sensor/scenario.hpp"
#include "vkloco/sensor/synthetic_imu.hpp"

namespace vkloco::sensor {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = std::numbers::pi;
constexpr double kPeriodS = 1.0 / kAzureKinectImuRateHz;

// The Azure Kinect's IMU pose, as vkloco synth writes it (the SDK test unit's accelerometer).
Eigen::Isometry3d azure_kinect_imu_T_depth() {
  const camera::Calibration calibration =
      camera::read_calibration(VKLOCO_ASSETS_DIR "/calibrations/azure_kinect_wfov_2x2binned.json");
  EXPECT_TRUE(calibration.imu_T_depth);
  return calibration.imu_T_depth.value_or(Eigen::Isometry3d::Identity());
}

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& rotation_vector) {
  const double angle = rotation_vector.norm();
  if (angle < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, rotation_vector / angle).toRotationMatrix();
}

double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

// Per-sample white noise of the default (Azure Kinect) options.
double gyro_sigma() { return ImuNoiseOptions{}.gyro_noise_density_radps_per_sqrt_hz * std::sqrt(kAzureKinectImuRateHz); }
double accel_sigma() { return ImuNoiseOptions{}.accel_noise_density_mps2_per_sqrt_hz * std::sqrt(kAzureKinectImuRateHz); }

// A head that nods about a tilted axis (0.5 rad at 0.8 Hz) while it walks a 1.5 m circle
// and bobs 2 cm at 1.8 Hz: its angular velocity and acceleration in closed form.
struct NoddingHead {
  Eigen::Vector3d axis_w = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
  Eigen::Matrix3d w_R_start = Eigen::AngleAxisd(-1.9, Eigen::Vector3d(1, 0.4, 0.2).normalized()).toRotationMatrix();
  double amplitude_rad = 0.5, nod_radps = 2.0 * kPi * 0.8;
  double radius_m = 1.5, walk_radps = 0.3;
  double bob_m = 0.02, bob_radps = 2.0 * kPi * 1.8;

  Eigen::Isometry3d w_T_c(double t) const {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = Eigen::AngleAxisd(amplitude_rad * std::sin(nod_radps * t), axis_w) * w_R_start;
    pose.translation() = Eigen::Vector3d(radius_m * std::cos(walk_radps * t), radius_m * std::sin(walk_radps * t),
                                         1.5 + bob_m * std::sin(bob_radps * t));
    return pose;
  }
  Eigen::Vector3d omega_w(double t) const { return amplitude_rad * nod_radps * std::cos(nod_radps * t) * axis_w; }
  Eigen::Vector3d omega_dot_w(double t) const {
    return -amplitude_rad * nod_radps * nod_radps * std::sin(nod_radps * t) * axis_w;
  }
  Eigen::Vector3d camera_acceleration_w(double t) const {
    const double w2 = walk_radps * walk_radps;
    return {-radius_m * w2 * std::cos(walk_radps * t), -radius_m * w2 * std::sin(walk_radps * t),
            -bob_m * bob_radps * bob_radps * std::sin(bob_radps * t)};
  }
};

TEST(SyntheticImu, MatchesTheClosedFormMotionOfANoddingWalkingHead) {
  const NoddingHead head;
  const Eigen::Isometry3d imu_T_depth = azure_kinect_imu_T_depth();
  const Eigen::Vector3d lever_c = imu_T_depth.inverse().translation();  // the IMU in the depth camera
  const ImuOptions exact{.noise = imu_noise_free()};
  const std::vector<io::ImuSample> samples =
      synthesize_imu([&](double t) { return head.w_T_c(t); }, imu_T_depth, 10.0, exact);
  ASSERT_EQ(samples.size(), 2001u);
  EXPECT_EQ(samples.back().timestamp_s, 10.0);
  // Each sample is a mean over its interval: O(T^2) from the instantaneous value, here
  // (angular acceleration's rate 64 rad/s^3, the bob's fourth derivative 320 m/s^4) at most
  // 7e-5 rad/s and 7e-4 m/s^2 (measured 6.6e-5 and 7.0e-4).
  double worst_gyro = 0.0, worst_accel = 0.0, worst_without_lever = 0.0;
  for (const io::ImuSample& s : samples) {
    const double t = s.timestamp_s;
    const Eigen::Isometry3d w_T_c = head.w_T_c(t);
    const Eigen::Matrix3d w_R_i = w_T_c.linear() * imu_T_depth.linear().transpose();
    const Eigen::Vector3d lever_w = w_T_c.linear() * lever_c;
    const Eigen::Vector3d omega = head.omega_w(t);
    const Eigen::Vector3d a_w = head.camera_acceleration_w(t) + head.omega_dot_w(t).cross(lever_w) +
                                omega.cross(omega.cross(lever_w));
    const Eigen::Vector3d gravity_w(0, 0, -kStandardGravityMps2);
    worst_gyro = std::max(worst_gyro, (s.gyro_radps - w_R_i.transpose() * omega).norm());
    worst_accel = std::max(worst_accel, (s.accel_mps2 - w_R_i.transpose() * (a_w - gravity_w)).norm());
    const Eigen::Vector3d a_without_lever = head.camera_acceleration_w(t);
    worst_without_lever = std::max(worst_without_lever, (s.accel_mps2 - w_R_i.transpose() * (a_without_lever - gravity_w)).norm());
  }
  EXPECT_LT(worst_gyro, 1e-4);
  EXPECT_LT(worst_accel, 1.5e-3);
  // The IMU sits 51 mm behind the depth camera: its centripetal and tangential terms (up to
  // 0.6 m/s^2 here) are far outside the tolerance.
  EXPECT_GT(worst_without_lever, 100 * 1.5e-3);
}

TEST(SyntheticImu, AtRestReadsGravityUpInTheImuFrameAndTheBias) {
  // A camera looking 30 deg down, still for 60 s.
  Eigen::Isometry3d w_T_c = Eigen::Isometry3d::Identity();
  w_T_c.linear() << 1, 0, 0, 0, -std::sin(kPi / 6), -std::cos(kPi / 6), 0, std::cos(kPi / 6), -std::sin(kPi / 6);
  w_T_c.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * w_T_c.linear();  // and turned
  w_T_c.translation() = Eigen::Vector3d(0.5, -1.0, 1.5);
  ASSERT_NEAR(w_T_c.linear().determinant(), 1.0, 1e-12);
  const Eigen::Isometry3d imu_T_depth = azure_kinect_imu_T_depth();
  const ImuOptions options{.seed = 11};
  const std::vector<io::ImuSample> samples = synthesize_imu([&](double) { return w_T_c; }, imu_T_depth, 60.0, options);
  Eigen::Vector3d accel_mean = Eigen::Vector3d::Zero(), gyro_mean = Eigen::Vector3d::Zero();
  for (const io::ImuSample& s : samples) {
    accel_mean += s.accel_mps2 / double(samples.size());
    gyro_mean += s.gyro_radps / double(samples.size());
  }
  Eigen::Vector3d accel_spread = Eigen::Vector3d::Zero();
  for (const io::ImuSample& s : samples) {
    accel_spread += (s.accel_mps2 - accel_mean).cwiseAbs2() / double(samples.size() - 1);
  }
  const Eigen::Matrix3d w_R_i = w_T_c.linear() * imu_T_depth.linear().transpose();
  const Eigen::Vector3d up_i = w_R_i.transpose() * Eigen::Vector3d(0, 0, kStandardGravityMps2);
  const ImuBias bias = imu_bias(options);
  // The mean of 12001 samples: its noise is sigma / 110 per axis.
  const double accel_mean_sigma = accel_sigma() / std::sqrt(double(samples.size()));
  const double gyro_mean_sigma = gyro_sigma() / std::sqrt(double(samples.size()));
  EXPECT_LT((accel_mean - bias.accel_mps2 - up_i).norm(), 5.0 * accel_mean_sigma);
  EXPECT_LT((gyro_mean - bias.gyro_radps).norm(), 5.0 * gyro_mean_sigma);
  // Uncorrected, the direction is off by at most the bias's share of g.
  const double angle = std::acos(accel_mean.normalized().dot(up_i.normalized()));
  EXPECT_LT(angle, std::asin(bias.accel_mps2.norm() / kStandardGravityMps2) + 1e-4);
  // Upside down (gravity with the wrong sign) would be 180 deg off.
  EXPECT_GT(std::acos(accel_mean.normalized().dot(-up_i.normalized())), 3.0);
  // The spread is the white noise's: 0.0125 m/s^2 per sample at 200 Hz.
  for (int axis = 0; axis < 3; ++axis) EXPECT_NEAR(std::sqrt(accel_spread[axis]), accel_sigma(), 0.05 * accel_sigma());
  EXPECT_NEAR(accel_sigma(), 0.0125, 1e-4);
  EXPECT_NEAR(gyro_sigma(), 9.4e-4, 1e-5);
}

// The gyroscope's samples (less their bias) over [t0, t1]: each sample is the mean rate over
// its interval [t_k - T/2, t_k + T/2], applied for the part of it inside [t0, t1].
Eigen::Matrix3d integrate_gyro(const std::vector<io::ImuSample>& samples, const Eigen::Vector3d& bias, double t0,
                               double t1, double sign = 1.0) {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  for (const io::ImuSample& s : samples) {
    const double from = std::max(t0, s.timestamp_s - 0.5 * kPeriodS);
    const double to = std::min(t1, s.timestamp_s + 0.5 * kPeriodS);
    if (to > from) rotation = rotation * exp_so3(sign * (s.gyro_radps - bias) * (to - from));
  }
  return rotation;
}

struct GyroCase {
  const char* scenario;
  double max_angular_acceleration_radps2;  // of the camera, bounds the error of partial samples
};

class ScenarioGyro : public ::testing::TestWithParam<GyroCase> {};

TEST_P(ScenarioGyro, IntegratedBetweenFramesGivesTheGroundTruthRotation) {
  const Scenario scenario = make_scenario(GetParam().scenario, VKLOCO_ASSETS_DIR "/models");
  const auto w_T_c = [&](double t) { return scenario.poses_at(t).w_T_c; };
  const Eigen::Isometry3d imu_T_depth = azure_kinect_imu_T_depth();
  const Eigen::Matrix3d c_R_i = imu_T_depth.linear().transpose();
  const ImuOptions noisy{.seed = 3};
  const ImuOptions exact{.noise = imu_noise_free()};
  constexpr int kFrames = 150;  // 5 s at 30 Hz
  const double end_s = (kFrames - 1) / 30.0;
  const std::vector<io::ImuSample> measured = synthesize_imu(w_T_c, imu_T_depth, end_s, noisy);
  const std::vector<io::ImuSample> truth = synthesize_imu(w_T_c, imu_T_depth, end_s, exact);
  const Eigen::Vector3d bias = imu_bias(noisy).gyro_radps;
  // The two partial samples at a frame's ends take a mean rate for part of its interval:
  // at most angular acceleration x T^2 / 8 each.
  const double integration_tolerance = 2.0 * GetParam().max_angular_acceleration_radps2 * kPeriodS * kPeriodS / 8.0;
  // White noise over a frame: sigma x T x sqrt(6.7 samples) per axis, 1.2e-5 rad.
  const double noise_sigma = gyro_sigma() * kPeriodS * std::sqrt(kAzureKinectImuRateHz / 30.0);
  double worst_exact = 0.0, worst_noisy = 0.0, least_flipped = INFINITY, least_biased = INFINITY;
  for (int j = 0; j + 1 < kFrames; ++j) {
    const double t0 = j / 30.0, t1 = (j + 1) / 30.0;
    const Eigen::Matrix3d ground_truth = (w_T_c(t0).linear() * c_R_i).transpose() * (w_T_c(t1).linear() * c_R_i);
    worst_exact = std::max(worst_exact, angle_between(integrate_gyro(truth, Eigen::Vector3d::Zero(), t0, t1), ground_truth));
    worst_noisy = std::max(worst_noisy, angle_between(integrate_gyro(measured, bias, t0, t1), ground_truth));
    least_biased = std::min(least_biased, angle_between(integrate_gyro(measured, Eigen::Vector3d::Zero(), t0, t1), ground_truth));
    if (Eigen::AngleAxisd(ground_truth).angle() > 1e-3) {
      least_flipped = std::min(least_flipped, angle_between(integrate_gyro(measured, bias, t0, t1, -1.0), ground_truth));
    }
  }
  EXPECT_LT(worst_exact, integration_tolerance);
  // 5 sigma of a 3-axis error: exceeded once in 60000 frames.
  EXPECT_LT(worst_noisy, integration_tolerance + 5.0 * std::sqrt(3.0) * noise_sigma);
  // The gyroscope turned the other way, or its bias left in, would not pass.
  EXPECT_GT(least_flipped, 1.5e-3);
  EXPECT_GT(least_biased, 3.0 * (integration_tolerance + 5.0 * std::sqrt(3.0) * noise_sigma));
}

// lab-turn: yaw 1.885 sin(pi t / 2), pitch 0.21 sin(2 pi t / 3); bobbin-robot: the route's
// turns and the head's sway.
INSTANTIATE_TEST_SUITE_P(SyntheticImu, ScenarioGyro,
                         ::testing::Values(GyroCase{"lab-turn", 1.885 * (kPi / 2) * (kPi / 2) + 0.21 * 4.4 + 0.5},
                                           GyroCase{"bobbin-robot", 1.0}, GyroCase{"lab-walk", 0.5}),
                         [](const auto& param_info) {
                           std::string name = param_info.param.scenario;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

// The accelerometer against nothing but the 30 Hz ground truth and imu_T_depth, as a user
// of the sequence folder would check it: the second difference of the IMU's positions at
// frames j - 1, j, j + 1 is the acceleration weighted by a triangle of +-1/30 s, and the
// samples weighted by the same triangle must give it.
TEST(SyntheticImu, AccelerometerAgreesWithTheFramesGroundTruth) {
  const Scenario scenario = make_scenario("lab-turn", VKLOCO_ASSETS_DIR "/models");
  const auto w_T_c = [&](double t) { return scenario.poses_at(t).w_T_c; };
  const Eigen::Isometry3d imu_T_depth = azure_kinect_imu_T_depth();
  const Eigen::Isometry3d c_T_i = imu_T_depth.inverse();
  const ImuOptions options{.seed = 5};
  const std::vector<io::ImuSample> samples = synthesize_imu(w_T_c, imu_T_depth, 10.0, options);
  const Eigen::Vector3d bias = imu_bias(options).accel_mps2;
  const Eigen::Vector3d gravity_w = options.gravity_w;
  const auto imu_position_w = [&](int frame) -> Eigen::Vector3d { return (w_T_c(frame / 30.0) * c_T_i).translation(); };
  double worst = 0.0, worst_upside_down = INFINITY, worst_without_lever = 0.0;
  for (int j = 1; j < 299; ++j) {
    const double t = j / 30.0;
    const Eigen::Vector3d from_frames_w =
        (imu_position_w(j + 1) - 2.0 * imu_position_w(j) + imu_position_w(j - 1)) * 900.0;
    const Eigen::Vector3d camera_from_frames_w =
        (w_T_c((j + 1) / 30.0).translation() - 2.0 * w_T_c(t).translation() + w_T_c((j - 1) / 30.0).translation()) * 900.0;
    Eigen::Vector3d from_imu_w = Eigen::Vector3d::Zero(), upside_down_w = Eigen::Vector3d::Zero();
    double weights = 0.0;
    for (const io::ImuSample& s : samples) {
      const double weight = 1.0 - std::abs(s.timestamp_s - t) * 30.0;
      if (weight <= 0.0) continue;
      const Eigen::Matrix3d w_R_i = (w_T_c(s.timestamp_s) * c_T_i).linear();
      from_imu_w += weight * (w_R_i * (s.accel_mps2 - bias) + gravity_w);
      upside_down_w += weight * (w_R_i * (s.accel_mps2 - bias) - gravity_w);
      weights += weight;
    }
    from_imu_w /= weights;
    upside_down_w /= weights;
    worst = std::max(worst, (from_imu_w - from_frames_w).norm());
    worst_upside_down = std::min(worst_upside_down, (upside_down_w - from_frames_w).norm());
    worst_without_lever = std::max(worst_without_lever, (from_imu_w - camera_from_frames_w).norm());
  }
  // Noise: 0.0125 m/s^2 / sqrt(about 9 effective samples) per axis; the two triangles'
  // shapes differ by the IMU's own +-5 ms, which the 3rd derivative of the motion makes
  // about 2e-3 m/s^2 at the fastest turn.
  const double tolerance = 5.0 * std::sqrt(3.0) * accel_sigma() / 3.0 + 5e-3;
  EXPECT_LT(worst, tolerance);
  EXPECT_GT(worst_upside_down, 19.0);
  // lab-turn turns the head at up to 3 rad/s: the IMU, 51 mm behind the depth camera, feels
  // far more than the tolerance that the camera does not.
  EXPECT_GT(worst_without_lever, 10.0 * tolerance);
}

// Every scenario's motion is smooth enough to differentiate: from sample to sample the
// specific force changes by at most what the scenarios' jerk and turn rates give (the
// gravity vector turning at 3 rad/s: 0.15 m/s^2 per sample), and the angular velocity by
// their angular acceleration (5 rad/s^2: 0.025 rad/s). bobbin-robot's and robot-route's
// route switches its speed between 0 and 3 cm/s every 4 s: an accelerometer feels that jump
// once, in the few samples around it.
class EveryScenarioImu : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryScenarioImu, ChangesSmoothlyFromSampleToSample) {
  const Scenario scenario = make_scenario(GetParam(), VKLOCO_ASSETS_DIR "/models");
  const bool route = GetParam() == "bobbin-robot" || GetParam() == "robot-route";
  const std::vector<io::ImuSample> samples =
      synthesize_imu([&](double t) { return scenario.poses_at(t).w_T_c; }, azure_kinect_imu_T_depth(), 20.0,
                     {.noise = imu_noise_free()});
  double worst_accel = 0.0, worst_gyro = 0.0;
  int speed_jumps_felt = 0;
  // From the second interval on: before t = 0 a rolled bobbin stands still.
  for (std::size_t k = 3; k < samples.size(); ++k) {
    const double accel_change = (samples[k].accel_mps2 - samples[k - 1].accel_mps2).norm();
    const double gyro_change = (samples[k].gyro_radps - samples[k - 1].gyro_radps).norm();
    const double t = samples[k].timestamp_s;
    if (route && std::abs(t - 4.0 * std::round(t / 4.0)) < 0.011) {
      speed_jumps_felt += accel_change > 0.5 ? 1 : 0;
      continue;
    }
    worst_accel = std::max(worst_accel, accel_change);
    worst_gyro = std::max(worst_gyro, gyro_change);
  }
  EXPECT_LT(worst_accel, 0.2) << "a jittering pose shows as spikes of several m/s^2";
  EXPECT_LT(worst_gyro, 0.03);
  if (route) {
    EXPECT_GT(speed_jumps_felt, 0) << "the 3 cm/s jumps of the route";
  }
}

INSTANTIATE_TEST_SUITE_P(SyntheticImu, EveryScenarioImu, ::testing::ValuesIn(scenario_names()),
                         [](const auto& param_info) {
                           std::string name = param_info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

TEST(SyntheticImu, TheSeedDecidesTheNoiseAndTheBias) {
  const NoddingHead head;
  const auto w_T_c = [&](double t) { return head.w_T_c(t); };
  const Eigen::Isometry3d imu_T_depth = azure_kinect_imu_T_depth();
  const std::vector<io::ImuSample> a = synthesize_imu(w_T_c, imu_T_depth, 1.0, {.seed = 1});
  const std::vector<io::ImuSample> again = synthesize_imu(w_T_c, imu_T_depth, 1.0, {.seed = 1});
  const std::vector<io::ImuSample> other = synthesize_imu(w_T_c, imu_T_depth, 1.0, {.seed = 2});
  ASSERT_EQ(a.size(), again.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].accel_mps2, again[k].accel_mps2);
    EXPECT_EQ(a[k].gyro_radps, again[k].gyro_radps);
    EXPECT_NE(a[k].accel_mps2, other[k].accel_mps2);
  }
  EXPECT_NE(imu_bias({.seed = 1}).gyro_radps, imu_bias({.seed = 2}).gyro_radps);
  EXPECT_EQ(imu_bias({.noise = imu_noise_free(), .seed = 1}).accel_mps2, Eigen::Vector3d::Zero());
  // A shorter run is the start of a longer one.
  const std::vector<io::ImuSample> longer = synthesize_imu(w_T_c, imu_T_depth, 2.0, {.seed = 1});
  EXPECT_EQ(longer[100].accel_mps2, a[100].accel_mps2);
}

TEST(SyntheticImu, CoversTheFramesAndRejectsBadOptions) {
  const auto still = [](double) { return Eigen::Isometry3d::Identity(); };
  // Frames at 0 .. 2/30 s: samples at 0 .. 0.07 s, the last at or after the last frame.
  const std::vector<io::ImuSample> samples = synthesize_imu(still, Eigen::Isometry3d::Identity(), 2.0 / 30.0);
  ASSERT_EQ(samples.size(), 15u);
  EXPECT_NEAR(samples.back().timestamp_s, 0.07, 1e-12);
  EXPECT_EQ(synthesize_imu(still, Eigen::Isometry3d::Identity(), 0.1).size(), 21u);
  EXPECT_EQ(synthesize_imu(still, Eigen::Isometry3d::Identity(), 0.0).size(), 1u);
  try {
    synthesize_imu(still, Eigen::Isometry3d::Identity(), 1.0, {.rate_hz = 0.0});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("the IMU rate must be > 0 Hz, got 0"));
  }
}

}  // namespace
}  // namespace vkloco::sensor
