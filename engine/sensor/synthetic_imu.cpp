#include "vkloco/sensor/synthetic_imu.hpp"

#include <cmath>
#include <string>

#include "counter_random.hpp"
#include "vkloco/error.hpp"
#include "vkloco/number_text.hpp"

namespace vkloco::sensor {
namespace {

// Streams of the IMU's own, so that its draws never repeat the depth noise that the same
// seed gives a frame's pixels (CounterRandom(seed, frame)).
constexpr std::uint64_t kImuNoiseStream = 0x494d552d6e6f6973ull;  // "IMU-nois"
constexpr std::uint64_t kImuBiasStream = 0x494d552d62696173ull;   // "IMU-bias"

// A normal draw per axis: three Box-Muller pairs of `pixel`.
Eigen::Vector3d normal3(const CounterRandom& random, std::uint64_t pixel) {
  return {random.normal(pixel, 0), random.normal(pixel, 2), random.normal(pixel, 4)};
}

// The mean angular velocity that turns `from` into `to` in dt: log(from^T to) / dt, in
// `from`'s frame (the same as `to`'s to first order).
Eigen::Vector3d mean_angular_velocity(const Eigen::Matrix3d& from, const Eigen::Matrix3d& to, double dt) {
  Eigen::Quaterniond q(from.transpose() * to);
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double sin_half = q.vec().norm();
  if (sin_half < 1e-12) return 2.0 * q.vec() / dt;
  return q.vec() * (2.0 * std::atan2(sin_half, q.w()) / (sin_half * dt));
}

}  // namespace

ImuNoiseOptions imu_noise_free() {
  return {.gyro_noise_density_radps_per_sqrt_hz = 0.0,
          .accel_noise_density_mps2_per_sqrt_hz = 0.0,
          .gyro_bias_sigma_radps = 0.0,
          .accel_bias_sigma_mps2 = 0.0};
}

ImuBias imu_bias(const ImuOptions& options) {
  const CounterRandom random(mix64(options.seed ^ kImuBiasStream), 0);
  return {.gyro_radps = options.noise.gyro_bias_sigma_radps * normal3(random, 0),
          .accel_mps2 = options.noise.accel_bias_sigma_mps2 * normal3(random, 1)};
}

std::vector<io::ImuSample> synthesize_imu(const CameraTrajectory& w_T_c, const Eigen::Isometry3d& imu_T_depth,
                                          double end_s, const ImuOptions& options) {
  if (!(options.rate_hz > 0.0 && std::isfinite(options.rate_hz))) {
    throw Error("the IMU rate must be > 0 Hz, got " + number_text(options.rate_hz));
  }
  if (!(end_s >= 0.0 && std::isfinite(end_s))) {
    throw Error("the IMU's samples must end at a time >= 0 s, got " + number_text(end_s));
  }
  const double period_s = 1.0 / options.rate_hz;
  // The last sample is the first at or after end_s (the 1e-9 keeps a rounding of
  // end_s * rate_hz from adding one).
  const long last = static_cast<long>(std::ceil(end_s * options.rate_hz - 1e-9));
  // The IMU's pose every half period, from t_0 - T to t_last + T: sample k uses entries
  // 2k .. 2k + 4, and neighbours share them.
  const Eigen::Isometry3d c_T_i = imu_T_depth.inverse();
  std::vector<Eigen::Isometry3d> w_T_i;
  for (long m = -2; m <= 2 * last + 2; ++m) w_T_i.push_back(w_T_c(0.5 * double(m) * period_s) * c_T_i);

  const ImuBias bias = imu_bias(options);
  const double gyro_sigma = options.noise.gyro_noise_density_radps_per_sqrt_hz * std::sqrt(options.rate_hz);
  const double accel_sigma = options.noise.accel_noise_density_mps2_per_sqrt_hz * std::sqrt(options.rate_hz);
  const std::uint64_t noise_seed = mix64(options.seed ^ kImuNoiseStream);
  std::vector<io::ImuSample> samples;
  samples.reserve(std::size_t(last + 1));
  for (long k = 0; k <= last; ++k) {
    const Eigen::Isometry3d& before = w_T_i[std::size_t(2 * k)];      // t_k - T
    const Eigen::Isometry3d& half_before = w_T_i[std::size_t(2 * k + 1)];
    const Eigen::Isometry3d& now = w_T_i[std::size_t(2 * k + 2)];
    const Eigen::Isometry3d& half_after = w_T_i[std::size_t(2 * k + 3)];
    const Eigen::Isometry3d& after = w_T_i[std::size_t(2 * k + 4)];  // t_k + T
    const Eigen::Vector3d a_w =
        (after.translation() - 2.0 * now.translation() + before.translation()) / (period_s * period_s);
    // The discrete white noise of a continuous density N sampled at f is N sqrt(f) (as
    // Kalibr's IMU model has it).
    const CounterRandom random(noise_seed, std::uint64_t(k));
    samples.push_back(
        {.timestamp_s = double(k) / options.rate_hz,
         .accel_mps2 = now.rotation().transpose() * (a_w - options.gravity_w) + bias.accel_mps2 +
                       accel_sigma * normal3(random, 1),
         .gyro_radps = mean_angular_velocity(half_before.rotation(), half_after.rotation(), period_s) +
                       bias.gyro_radps + gyro_sigma * normal3(random, 0)});
  }
  return samples;
}

}  // namespace vkloco::sensor
