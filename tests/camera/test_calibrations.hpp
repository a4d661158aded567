#pragma once
// The calibrations the camera tests run on: the four real WFOV 2x2 binned units of
// shared/reference/azure_kinect.md, stored in tests/data/calibrations.

#include <filesystem>
#include <string>
#include <string_view>

#include "vkloco/camera/calibration.hpp"

namespace vkloco::camera::test {

inline std::filesystem::path calibration_file(std::string_view name) {
  return std::filesystem::path(VKLOCO_TEST_DATA_DIR) / "calibrations" / std::string(name);
}

// "sdk_test_unit", "device_a", "device_b" or "device_c".
inline Intrinsics real_wfov_unit(std::string_view unit) {
  return read_calibration(calibration_file(std::string(unit) + "_wfov_2x2_binned.json")).depth;
}

inline constexpr const char* kRealWfovUnits[] = {"sdk_test_unit", "device_a", "device_b",
                                                 "device_c"};

// The 640x480 pinhole of the TUM/ICL data sets.
inline Intrinsics vga_pinhole() {
  Intrinsics pinhole;
  pinhole.model = LensModel::pinhole;
  pinhole.width = 640;
  pinhole.height = 480;
  pinhole.fx = 525.0;
  pinhole.fy = 524.0;
  pinhole.cx = 319.5;
  pinhole.cy = 239.5;
  return pinhole;
}

}  // namespace vkloco::camera::test
