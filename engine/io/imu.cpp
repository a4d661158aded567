#include "vkloco/io/imu.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "text_lines.hpp"
#include "vkloco/error.hpp"
#include "vkloco/files/files.hpp"

namespace vkloco::io {
namespace {

constexpr const char* kImuFormat = "timestamp ax ay az gx gy gz";

bool is_finite(const ImuSample& s) {
  return std::isfinite(s.timestamp_s) && s.accel_mps2.allFinite() && s.gyro_radps.allFinite();
}

}  // namespace

std::vector<ImuSample> read_imu_samples(const std::filesystem::path& path) {
  const TextFile file = TextFile::read(path);
  std::vector<ImuSample> samples;
  for (const TextLine& line : file.lines()) {
    file.require_fields(line, 7, kImuFormat);
    ImuSample sample{.timestamp_s = file.number(line, 0)};
    if (!samples.empty() && !(sample.timestamp_s > samples.back().timestamp_s)) {
      file.fail(line, "timestamp " + line.fields[0] + " does not increase");
    }
    for (int axis = 0; axis < 3; ++axis) {
      sample.accel_mps2[axis] = file.number(line, 1 + std::size_t(axis));
      sample.gyro_radps[axis] = file.number(line, 4 + std::size_t(axis));
    }
    samples.push_back(sample);
  }
  return samples;
}

void write_imu_samples(const std::filesystem::path& path, std::span<const ImuSample> samples) {
  std::string text = std::string("# IMU samples in the IMU frame (calibration.json: imu_T_depth): specific force "
                                 "in m/s^2, angular velocity in rad/s\n# ") + kImuFormat + "\n";
  double previous_written_s = -INFINITY;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const ImuSample& s = samples[i];
    if (!is_finite(s)) throw Error(path.string() + ": IMU sample " + std::to_string(i) + " has a value that is not finite");
    const std::string timestamp = timestamp_text(s.timestamp_s);
    // What a reader will see: samples closer than the file's microsecond would not increase.
    const double written_s = std::strtod(timestamp.c_str(), nullptr);
    if (!(written_s > previous_written_s)) {
      throw Error(path.string() + ": IMU sample " + std::to_string(i) + " at " + timestamp +
                  " s does not come after the one before (timestamps must increase, to the microsecond)");
    }
    previous_written_s = written_s;
    char values[256];
    std::snprintf(values, sizeof values, " %.9g %.9g %.9g %.9g %.9g %.9g\n", s.accel_mps2.x(), s.accel_mps2.y(),
                  s.accel_mps2.z(), s.gyro_radps.x(), s.gyro_radps.y(), s.gyro_radps.z());
    text += timestamp + values;
  }
  files::write_file_atomically(path, text);
}

}  // namespace vkloco::io
