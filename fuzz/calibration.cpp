// Fuzz target: read_calibration() on a calibration.json (DESIGN.md, "Data formats"):
// nlohmann's parser, the field checks, the lens models, the optional colour camera and
// the 4x4 extrinsics.

#include <cstddef>
#include <cstdint>

#include "checks.hpp"
#include "fuzz_support.hpp"
#include "vkloco/camera/calibration.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = vkloco::fuzz::write_input("calibration.json", data, size);
  vkloco::fuzz::returns_or_throws_error(
      [&] { vkloco::fuzz::require_valid(vkloco::camera::read_calibration(path)); });
  return 0;
}
