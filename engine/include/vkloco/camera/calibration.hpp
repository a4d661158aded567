#pragma once
// A depth camera's calibration (plus an optional colour camera and the rigid transform
// between them, and the optional pose of an IMU): our calibration.json (DESIGN.md, "Data
// formats") and the import of the Azure Kinect's own calibration JSON, as k4arecorder
// stores it in its MKV files.

#include <filesystem>
#include <optional>
#include <string_view>

#include <Eigen/Geometry>

#include "vkloco/camera/intrinsics.hpp"

namespace vkloco::camera {

// A depth camera, optionally its colour camera and IMU, as calibration.json holds them.
struct Calibration {
  double depth_scale = 0.001;  // metres per depth unit (Azure Kinect: millimetres)
  Intrinsics depth;
  std::optional<Intrinsics> color;
  std::optional<Eigen::Isometry3d> color_T_depth;  // depth-camera points into colour, metres
  // Depth-camera points into the frame of imu.txt's samples (io/imu.hpp), metres.
  std::optional<Eigen::Isometry3d> imu_T_depth;
};

// Reads calibration.json. Throws vkloco::Error naming the file, the JSON path of the
// field and what was expected (e.g. "calibration.json: depth.fx must be > 0, got -3.2"),
// also for unknown fields, a missing file and malformed JSON.
Calibration read_calibration(const std::filesystem::path& path);

// Writes calibration.json atomically (a temporary file in the same folder, then a
// rename), so readers never see a partial file. Validates first; vkloco::Error on failure.
void write_calibration(const Calibration& calibration, const std::filesystem::path& path);

// The Azure Kinect's depth modes; each crops and bins the 1024x1024 sensor differently.
enum class DepthMode { nfov_2x2_binned, nfov_unbinned, wfov_2x2_binned, wfov_unbinned, passive_ir };

// The colour camera's resolutions, named by image height.
enum class ColorResolution { res_720p, res_1080p, res_1440p, res_1536p, res_2160p, res_3072p };

// The command-line names: "nfov-2x2-binned", "nfov-unbinned", "wfov-2x2-binned",
// "wfov-unbinned", "passive-ir"; and "720p", "1080p", "1440p", "1536p", "2160p", "3072p".
std::string_view to_string(DepthMode mode);
// The command-line name of a colour resolution, as listed above.
std::string_view to_string(ColorResolution resolution);

// The mode or resolution called `name`; throws vkloco::Error listing the valid names.
DepthMode parse_depth_mode(std::string_view name);
// The resolution called `name`; throws vkloco::Error listing the valid names.
ColorResolution parse_color_resolution(std::string_view name);

// Imports an Azure Kinect calibration JSON (CalibrationInformation with cameras D0 and,
// when `color_resolution` is given, PV0) for one depth mode and colour resolution, as the
// SDK's mode-specific calibration does: fx = fx_norm * binned width,
// cx = cx_norm * binned width - crop x - 0.5 (same for y). depth_scale is 0.001. When the
// file has InertialSensors, imu_T_depth is the accelerometer's extrinsic (the gyroscope,
// in the same LSM6DSM package, must share its axes). Throws vkloco::Error naming the file
// and the field.
Calibration import_azure_kinect_calibration(
    const std::filesystem::path& path, DepthMode depth_mode,
    std::optional<ColorResolution> color_resolution = std::nullopt);

}  // namespace vkloco::camera
