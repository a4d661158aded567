// Fuzz target: read_imu_samples() on a sequence's imu.txt.

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "checks.hpp"
#include "fuzz_support.hpp"
#include "vkloco/io/imu.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using vkloco::fuzz::require;
  const auto path = vkloco::fuzz::write_input("imu.txt", data, size);
  vkloco::fuzz::returns_or_throws_error([&] {
    double previous = -INFINITY;
    for (const vkloco::io::ImuSample& sample : vkloco::io::read_imu_samples(path)) {
      require(std::isfinite(sample.timestamp_s) && sample.timestamp_s > previous,
              "a timestamp that is not finite or does not increase");
      require(vkloco::fuzz::all_finite(sample.accel_mps2) && vkloco::fuzz::all_finite(sample.gyro_radps),
              "a sample that is not finite");
      previous = sample.timestamp_s;
    }
  });
  return 0;
}
