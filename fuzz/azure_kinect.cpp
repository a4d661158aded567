// Fuzz target: import_azure_kinect_calibration() on the Azure Kinect's own calibration
// JSON (as k4arecorder stores it): once for a binned WFOV depth mode with a colour camera,
// once for the cropped unbinned NFOV mode without one, so that both the crop arithmetic
// and the colour camera's extrinsics are reached.

#include <cstddef>
#include <cstdint>

#include "checks.hpp"
#include "fuzz_support.hpp"
#include "vkloco/camera/calibration.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using vkloco::camera::ColorResolution;
  using vkloco::camera::DepthMode;
  const auto path = vkloco::fuzz::write_input("azure_kinect_calibration.json", data, size);
  using vkloco::fuzz::require;
  vkloco::fuzz::returns_or_throws_error([&] {
    const auto calibration = vkloco::camera::import_azure_kinect_calibration(
        path, DepthMode::wfov_2x2_binned, ColorResolution::res_720p);
    vkloco::fuzz::require_valid(calibration);
    require(calibration.depth.width == 512 && calibration.depth.height == 512,
            "a WFOV 2x2 binned depth camera that is not 512x512");
    require(calibration.color && calibration.color_T_depth, "720p asked for, no colour camera");
    require(calibration.color->width == 1280 && calibration.color->height == 720,
            "a 720p colour camera that is not 1280x720");
  });
  vkloco::fuzz::returns_or_throws_error([&] {
    const auto calibration =
        vkloco::camera::import_azure_kinect_calibration(path, DepthMode::nfov_unbinned);
    vkloco::fuzz::require_valid(calibration);
    require(calibration.depth.width == 640 && calibration.depth.height == 576,
            "an NFOV unbinned depth camera that is not 640x576");
    require(!calibration.color, "a colour camera that was not asked for");
  });
  return 0;
}
