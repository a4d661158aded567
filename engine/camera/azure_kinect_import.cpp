// Import of the Azure Kinect's factory calibration (the JSON that k4arecorder stores in
// its MKV files), converted per depth mode and colour resolution as the k4a SDK's
// transformation_get_mode_specific_camera_calibration() does.

#include <algorithm>
#include <array>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "json_fields.hpp"
#include "vkloco/number_text.hpp"
#include "rigid_transform.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/error.hpp"

namespace vkloco::camera {
namespace {

// How a mode maps the normalized calibration to its image: the calibration image is the
// sensor binned to binned_width x binned_height, then cropped at (crop_x, crop_y) to
// width x height (the SDK's calibration_image_binned_resolution and crop_offset).
struct ModeGeometry {
  int binned_width, binned_height;
  int crop_x, crop_y;
  int width, height;
};

ModeGeometry geometry_of(DepthMode mode) {
  switch (mode) {
    case DepthMode::nfov_2x2_binned: return {512, 512, 96, 90, 320, 288};
    case DepthMode::nfov_unbinned: return {1024, 1024, 192, 180, 640, 576};
    case DepthMode::wfov_2x2_binned: return {512, 512, 0, 0, 512, 512};
    case DepthMode::wfov_unbinned: return {1024, 1024, 0, 0, 1024, 1024};
    case DepthMode::passive_ir: return {1024, 1024, 0, 0, 1024, 1024};
  }
  throw Error("unknown depth mode");
}

ModeGeometry geometry_of(ColorResolution resolution) {
  switch (resolution) {
    case ColorResolution::res_720p: return {1280, 960, 0, 120, 1280, 720};
    case ColorResolution::res_1080p: return {1920, 1440, 0, 180, 1920, 1080};
    case ColorResolution::res_1440p: return {2560, 1920, 0, 240, 2560, 1440};
    case ColorResolution::res_1536p: return {2048, 1536, 0, 0, 2048, 1536};
    case ColorResolution::res_2160p: return {3840, 2880, 0, 360, 3840, 2160};
    case ColorResolution::res_3072p: return {4096, 3072, 0, 0, 4096, 3072};
  }
  throw Error("unknown colour resolution");
}

constexpr std::array kDepthModeNames{"nfov-2x2-binned", "nfov-unbinned", "wfov-2x2-binned",
                                     "wfov-unbinned", "passive-ir"};
constexpr std::array kColorResolutionNames{"720p", "1080p", "1440p", "1536p", "2160p", "3072p"};

template <typename Enum, std::size_t N>
Enum parse_name(std::string_view name, const std::array<const char*, N>& names,
                std::string_view what) {
  std::string list;
  for (std::size_t i = 0; i < N; ++i) {
    if (name == names[i]) return static_cast<Enum>(i);
    list += (i ? ", " : "") + std::string(names[i]);
  }
  throw Error("unknown " + std::string(what) + " \"" + std::string(name) +
              "\", expected one of: " + list);
}

// The SDK's intrinsic array: cx cy fx fy k1..k6 codx cody p2 p1, normalized by the
// calibration image size (p2 before p1).
constexpr std::size_t kModelParameterCount = 14;

struct FactoryCamera {
  std::string path;  // JSON path, for errors found after parsing
  std::vector<double> parameters;
  double metric_radius;
  Eigen::Isometry3d camera_T_reference;  // the file's Rt
  int sensor_width, sensor_height;
};

void require_string(const JsonField& field, std::string_view expected) {
  if (field.string() != expected) field.fail("\"" + std::string(expected) + "\"");
}

std::vector<double> read_model_parameters(const JsonField& intrinsics) {
  // Rational6KT has different tangential terms and was only on early internal devices.
  require_string(intrinsics.member("ModelType"), "CALIBRATION_LensDistortionModelBrownConrady");
  const JsonField count = intrinsics.member("ModelParameterCount");
  if (count.integer() != static_cast<int>(kModelParameterCount)) count.fail("14");
  const JsonField parameters = intrinsics.member("ModelParameters");
  const std::vector<double> values = parameters.numbers(kModelParameterCount);
  const std::vector<JsonField> elements = parameters.elements();
  if (!(values[2] > 0.0)) elements[2].fail("> 0 (it is fx)");
  if (!(values[3] > 0.0)) elements[3].fail("> 0 (it is fy)");
  return values;
}

Eigen::Isometry3d read_rt(const JsonField& rt) {
  const std::vector<double> r = rt.member("Rotation").numbers(9);
  const std::vector<double> t = rt.member("Translation").numbers(3);  // metres
  Eigen::Matrix3d rotation;
  rotation << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
  return checked_rigid_transform(rotation, Eigen::Vector3d(t[0], t[1], t[2]), rt.path());
}

int read_positive_integer(const JsonField& field) {
  const int value = field.integer();
  if (value <= 0) field.fail("> 0");
  return value;
}

FactoryCamera read_camera(const JsonField& camera, std::string_view purpose) {
  require_string(camera.member("Purpose"), purpose);
  FactoryCamera result;
  result.path = camera.path();
  result.parameters = read_model_parameters(camera.member("Intrinsics"));
  const JsonField radius = camera.member("MetricRadius");
  result.metric_radius = radius.number();
  if (result.metric_radius < 0.0) radius.fail(">= 0");
  result.camera_T_reference = read_rt(camera.member("Rt"));
  result.sensor_width = read_positive_integer(camera.member("SensorWidth"));
  result.sensor_height = read_positive_integer(camera.member("SensorHeight"));
  return result;
}

FactoryCamera find_camera(const JsonField& cameras, std::string_view location,
                          std::string_view purpose) {
  for (const JsonField& camera : cameras.elements())
    if (camera.member("Location").string() == location) return read_camera(camera, purpose);
  throw Error(cameras.path() + " has no camera with Location \"" + std::string(location) + "\"");
}

Intrinsics intrinsics_in_mode(const FactoryCamera& camera, const ModeGeometry& mode,
                              std::string_view mode_name) {
  // Binning and cropping keep the sensor's aspect ratio; a mismatch means the file is for
  // another camera than the one asked for.
  if (static_cast<long>(mode.binned_width) * camera.sensor_height !=
      static_cast<long>(mode.binned_height) * camera.sensor_width) {
    throw Error(camera.path + ": a " + std::to_string(camera.sensor_width) + "x" +
                std::to_string(camera.sensor_height) + " sensor cannot give " +
                std::string(mode_name) + ", whose calibration image is " +
                std::to_string(mode.binned_width) + "x" + std::to_string(mode.binned_height));
  }
  const std::vector<double>& p = camera.parameters;
  Intrinsics intrinsics;
  intrinsics.model = LensModel::brown_conrady;
  intrinsics.width = mode.width;
  intrinsics.height = mode.height;
  intrinsics.cx = p[0] * mode.binned_width - mode.crop_x - 0.5;
  intrinsics.cy = p[1] * mode.binned_height - mode.crop_y - 0.5;
  intrinsics.fx = p[2] * mode.binned_width;
  intrinsics.fy = p[3] * mode.binned_height;
  std::copy(p.begin() + 4, p.begin() + 10, intrinsics.k.begin());
  intrinsics.codx = p[10];
  intrinsics.cody = p[11];
  intrinsics.p2 = p[12];
  intrinsics.p1 = p[13];
  // Resolved here (the SDK's 1.7 for an unestimated radius, common for PV0) so that the
  // calibration can be written to calibration.json, which states its radius.
  intrinsics.metric_radius = camera.metric_radius;
  intrinsics.metric_radius = effective_metric_radius(intrinsics);
  validate(intrinsics, camera.path + " in " + std::string(mode_name));
  return intrinsics;
}

// Factory files store the IMU's rotations to four decimals (|R^T R - I| about 2e-4), far
// more coarsely than the cameras'.
constexpr double kImuRotationTolerance = 1e-3;
// The gyroscope and the accelerometer are one LSM6DSM package (the hardware
// specification's "LSM6DSMUS"), and factory files give both the same axes; imu.txt has one
// IMU frame, so a gyroscope turned further from the accelerometer than this is refused.
constexpr double kGyroAxesToleranceRad = 1e-3;

std::optional<JsonField> find_inertial_sensor(const JsonField& sensors, std::string_view type) {
  for (const JsonField& sensor : sensors.elements())
    if (sensor.member("SensorType").string() == type) return sensor;
  return std::nullopt;
}

// An IMU's Rt as the file stores it, its rotation checked to kImuRotationTolerance.
Eigen::Affine3d read_imu_rt(const JsonField& rt) {
  const std::vector<double> r = rt.member("Rotation").numbers(9);
  const std::vector<double> t = rt.member("Translation").numbers(3);  // metres
  Eigen::Affine3d transform = Eigen::Affine3d::Identity();
  transform.linear() << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
  transform.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  checked_rigid_transform(transform.linear(), transform.translation(), rt.path(), kImuRotationTolerance);
  return transform;
}

// The accelerometer's Rt (reference-frame points into the IMU frame), if the file has an
// IMU. The gyroscope's translation does not matter: angular velocity is the same all over a
// rigid body.
std::optional<Eigen::Affine3d> read_imu_T_reference(const JsonField& information) {
  const std::optional<JsonField> sensors = information.optional_member("InertialSensors");
  if (!sensors) return std::nullopt;
  const std::optional<JsonField> accelerometer =
      find_inertial_sensor(*sensors, "CALIBRATION_InertialSensorType_Accelerometer");
  if (!accelerometer) {
    throw Error(sensors->path() +
                " has no sensor with SensorType \"CALIBRATION_InertialSensorType_Accelerometer\"");
  }
  const Eigen::Affine3d imu_T_reference = read_imu_rt(accelerometer->member("Rt"));
  if (const auto gyroscope = find_inertial_sensor(*sensors, "CALIBRATION_InertialSensorType_Gyro")) {
    const JsonField rt = gyroscope->member("Rt");
    const Eigen::Matrix3d gyro_R_imu =
        nearest_rotation(read_imu_rt(rt).linear()) * nearest_rotation(imu_T_reference.linear()).transpose();
    const double angle_rad = Eigen::AngleAxisd(gyro_R_imu).angle();
    if (angle_rad > kGyroAxesToleranceRad) {
      throw Error(rt.path() + ".Rotation must be the accelerometer's (one IMU frame), got one " +
                  number_text(angle_rad * 180.0 / std::numbers::pi) + " deg from it");
    }
  }
  return imu_T_reference;
}

Calibration read_factory_calibration(const JsonField& root, DepthMode depth_mode,
                                     std::optional<ColorResolution> color_resolution) {
  const JsonField information = root.member("CalibrationInformation");
  const JsonField cameras = information.member("Cameras");
  const FactoryCamera depth =
      find_camera(cameras, "CALIBRATION_CameraLocationD0", "CALIBRATION_CameraPurposeDepth");
  Calibration calibration;
  calibration.depth_scale = 0.001;  // the Azure Kinect's depth is in millimetres
  calibration.depth = intrinsics_in_mode(depth, geometry_of(depth_mode), to_string(depth_mode));
  // Every Rt, the IMU's too, maps points of the device's reference frame into its sensor.
  // Composed as stored, then made a rotation once, so that the result does not depend on
  // the reference frame.
  if (const auto imu_T_reference = read_imu_T_reference(information)) {
    const Eigen::Affine3d imu_T_depth = *imu_T_reference * depth.camera_T_reference.inverse();
    calibration.imu_T_depth = checked_rigid_transform(nearest_rotation(imu_T_depth.linear()),
                                                      imu_T_depth.translation(), "the IMU's Rt");
  }
  if (!color_resolution) return calibration;

  const FactoryCamera color = find_camera(cameras, "CALIBRATION_CameraLocationPV0",
                                          "CALIBRATION_CameraPurposePhotoVideo");
  calibration.color = intrinsics_in_mode(color, geometry_of(*color_resolution),
                                         to_string(*color_resolution));
  // Each Rt maps points of the device's reference frame into that camera.
  calibration.color_T_depth = color.camera_T_reference * depth.camera_T_reference.inverse();
  return calibration;
}

}  // namespace

std::string_view to_string(DepthMode mode) {
  return kDepthModeNames[static_cast<std::size_t>(mode)];
}

std::string_view to_string(ColorResolution resolution) {
  return kColorResolutionNames[static_cast<std::size_t>(resolution)];
}

DepthMode parse_depth_mode(std::string_view name) {
  return parse_name<DepthMode>(name, kDepthModeNames, "depth mode");
}

ColorResolution parse_color_resolution(std::string_view name) {
  return parse_name<ColorResolution>(name, kColorResolutionNames, "colour resolution");
}

Calibration import_azure_kinect_calibration(const std::filesystem::path& path,
                                            DepthMode depth_mode,
                                            std::optional<ColorResolution> color_resolution) {
  const nlohmann::json document = read_json_file(path);
  return with_file_name(path, [&] {
    return read_factory_calibration(JsonField(document, ""), depth_mode, color_resolution);
  });
}

}  // namespace vkloco::camera
