#include <cmath>
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "camera/test_calibrations.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/camera/camera_model.hpp"
#include "vkloco/error.hpp"

namespace vkloco::camera {
namespace {

using testing::HasSubstr;
using test::calibration_file;

// The normalized depth intrinsics of the SDK's test unit, as stored in
// tests/data/calibrations/azure_kinect_sdk_test_unit.json (shared/reference/azure_kinect.md).
constexpr double kCx = 0.50218582153320313, kCy = 0.50179535150527954;
constexpr double kFx = 0.49281969666481018, kFy = 0.49292713403701782;

Calibration import_sdk_unit(DepthMode mode,
                            std::optional<ColorResolution> color = std::nullopt) {
  return import_azure_kinect_calibration(calibration_file("azure_kinect_sdk_test_unit.json"),
                                         mode, color);
}

TEST(AzureKinectImport, WfovBinnedGivesTheSdkTestUnitsPixelIntrinsics) {
  const Calibration calibration = import_sdk_unit(DepthMode::wfov_2x2_binned);
  // shared/reference/azure_kinect.md: fx 252.324, fy 252.379, cx 256.619, cy 256.419.
  EXPECT_NEAR(calibration.depth.fx, 252.324, 1e-3);
  EXPECT_NEAR(calibration.depth.fy, 252.379, 1e-3);
  EXPECT_NEAR(calibration.depth.cx, 256.619, 1e-3);
  EXPECT_NEAR(calibration.depth.cy, 256.419, 1e-3);
  EXPECT_EQ(calibration.depth_scale, 0.001);
  EXPECT_EQ(calibration.depth, test::real_wfov_unit("sdk_test_unit"));
  EXPECT_FALSE(calibration.color);
  EXPECT_FALSE(calibration.color_T_depth);
}

TEST(AzureKinectImport, ReadsTheSdkParameterOrderWithP2BeforeP1) {
  const Intrinsics depth = import_sdk_unit(DepthMode::wfov_2x2_binned).depth;
  EXPECT_EQ(depth.k[0], 0.58251643180847168);
  EXPECT_EQ(depth.k[5], -0.0065302476286888123);
  EXPECT_EQ(depth.p1, -0.00012877916742581874);
  EXPECT_EQ(depth.p2, -0.000020833556845900603);
  EXPECT_EQ(depth.metric_radius, 1.737323045730591);
}

struct ModeCase {
  DepthMode mode;
  int width, height;  // output image
  int binned;         // calibration image is binned x binned
  int crop_x, crop_y;
};

class EveryDepthMode : public testing::TestWithParam<ModeCase> {};

// The SDK's mode-specific calibration: fx = fx_norm * binned width,
// cx = cx_norm * binned width - crop x - 0.5.
TEST_P(EveryDepthMode, ScalesAndCropsTheNormalizedIntrinsicsAsTheSdk) {
  const ModeCase mode = GetParam();
  const Intrinsics depth = import_sdk_unit(mode.mode).depth;
  EXPECT_EQ(depth.width, mode.width);
  EXPECT_EQ(depth.height, mode.height);
  EXPECT_DOUBLE_EQ(depth.fx, kFx * mode.binned);
  EXPECT_DOUBLE_EQ(depth.fy, kFy * mode.binned);
  EXPECT_DOUBLE_EQ(depth.cx, kCx * mode.binned - mode.crop_x - 0.5);
  EXPECT_DOUBLE_EQ(depth.cy, kCy * mode.binned - mode.crop_y - 0.5);
  EXPECT_EQ(depth.k, test::real_wfov_unit("sdk_test_unit").k);
}

INSTANTIATE_TEST_SUITE_P(
    AzureKinectImport, EveryDepthMode,
    testing::Values(ModeCase{DepthMode::nfov_2x2_binned, 320, 288, 512, 96, 90},
                    ModeCase{DepthMode::nfov_unbinned, 640, 576, 1024, 192, 180},
                    ModeCase{DepthMode::wfov_2x2_binned, 512, 512, 512, 0, 0},
                    ModeCase{DepthMode::wfov_unbinned, 1024, 1024, 1024, 0, 0},
                    ModeCase{DepthMode::passive_ir, 1024, 1024, 1024, 0, 0}),
    [](const auto& mode) {
      std::string name(to_string(mode.param.mode));
      for (char& c : name) c = c == '-' ? '_' : c;
      return name;
    });

struct ColorCase {
  ColorResolution resolution;
  int width, height;
  int binned_width, binned_height;
  int crop_y;
};

class EveryColorResolution : public testing::TestWithParam<ColorCase> {};

TEST_P(EveryColorResolution, ScalesAndCropsTheColourCamera) {
  const ColorCase color = GetParam();
  const Calibration calibration = import_sdk_unit(DepthMode::wfov_2x2_binned, color.resolution);
  ASSERT_TRUE(calibration.color);
  const Intrinsics& intrinsics = *calibration.color;
  EXPECT_EQ(intrinsics.width, color.width);
  EXPECT_EQ(intrinsics.height, color.height);
  // PV0's normalized cx, cy, fx, fy in azure_kinect_sdk_test_unit.json.
  EXPECT_DOUBLE_EQ(intrinsics.fx, double(0.47265625f) * color.binned_width);
  EXPECT_DOUBLE_EQ(intrinsics.fy, double(0.63020830154418945f) * color.binned_height);
  EXPECT_DOUBLE_EQ(intrinsics.cx, double(0.50120162963867188f) * color.binned_width - 0.5);
  EXPECT_DOUBLE_EQ(intrinsics.cy,
                   double(0.50364959239959717f) * color.binned_height - color.crop_y - 0.5);
  // The file's MetricRadius is 0 ("PV0_max_radius_invalid"): the SDK uses 1.7.
  EXPECT_EQ(intrinsics.metric_radius, 1.7);
}

INSTANTIATE_TEST_SUITE_P(
    AzureKinectImport, EveryColorResolution,
    testing::Values(ColorCase{ColorResolution::res_720p, 1280, 720, 1280, 960, 120},
                    ColorCase{ColorResolution::res_1080p, 1920, 1080, 1920, 1440, 180},
                    ColorCase{ColorResolution::res_1440p, 2560, 1440, 2560, 1920, 240},
                    ColorCase{ColorResolution::res_1536p, 2048, 1536, 2048, 1536, 0},
                    ColorCase{ColorResolution::res_2160p, 3840, 2160, 3840, 2880, 360},
                    ColorCase{ColorResolution::res_3072p, 4096, 3072, 4096, 3072, 0}),
    [](const auto& color) { return "res_" + std::string(to_string(color.param.resolution)); });

TEST(AzureKinectImport, ColourCameraRoundTripsOverItsImage) {
  const Calibration calibration =
      import_sdk_unit(DepthMode::wfov_2x2_binned, ColorResolution::res_720p);
  const CameraModel<double> color(*calibration.color);
  for (int v = 0; v < 720; v += 40) {
    for (int u = 0; u < 1280; u += 40) {
      const auto xy = color.unproject(Eigen::Vector2d(u, v));
      ASSERT_TRUE(xy) << "pixel " << u << ", " << v;
      EXPECT_LE((*color.project_normalized(*xy) - Eigen::Vector2d(u, v)).norm(), 1e-6);
    }
  }
}

TEST(AzureKinectImport, ColourExtrinsicIsAbout32MillimetresFromTheDepthCamera) {
  const Calibration calibration =
      import_sdk_unit(DepthMode::wfov_2x2_binned, ColorResolution::res_720p);
  ASSERT_TRUE(calibration.color_T_depth);
  // shared/reference/azure_kinect.md: about 32 mm baseline, slightly tilted.
  EXPECT_NEAR(calibration.color_T_depth->translation().norm(), 0.032, 0.002);
  const double tilt_deg =
      Eigen::AngleAxisd(calibration.color_T_depth->rotation()).angle() * 180.0 / M_PI;
  EXPECT_GT(tilt_deg, 3.0);
  EXPECT_LT(tilt_deg, 10.0);
}

// Each Rt maps reference-frame points into its camera, so color_T_depth =
// Rt_PV0 * Rt_D0^-1. In this file the reference frame is rotated and moved away from D0;
// the colour camera relative to the depth camera is that of azure_kinect_sdk_test_unit.json.
TEST(AzureKinectImport, ComposesTheExtrinsicsThroughTheReferenceFrame) {
  const Calibration reference =
      import_sdk_unit(DepthMode::wfov_2x2_binned, ColorResolution::res_720p);
  const Calibration rotated = import_azure_kinect_calibration(
      calibration_file("azure_kinect_rotated_reference_frame.json"), DepthMode::wfov_2x2_binned,
      ColorResolution::res_720p);
  ASSERT_TRUE(rotated.color_T_depth && reference.color_T_depth);
  EXPECT_LE((rotated.color_T_depth->matrix() - reference.color_T_depth->matrix()).norm(), 1e-9);
  ASSERT_TRUE(rotated.imu_T_depth && reference.imu_T_depth);
  EXPECT_LE((rotated.imu_T_depth->matrix() - reference.imu_T_depth->matrix()).norm(), 1e-9);
}

// The SDK test unit's accelerometer Rt (azure_kinect_sdk_test_unit.json, to four decimals):
// x back, y left, z down along the depth camera's y, which is tilted about 6 deg from it
// (the depth camera looks 6 deg down in the housing), and the IMU 51 mm behind the depth
// camera.
TEST(AzureKinectImport, ImuFrameIsTheAccelerometersMadeARotation) {
  const Calibration calibration = import_sdk_unit(DepthMode::wfov_2x2_binned);
  ASSERT_TRUE(calibration.imu_T_depth);
  const Eigen::Isometry3d& imu_T_depth = *calibration.imu_T_depth;
  EXPECT_LE((imu_T_depth.translation() - Eigen::Vector3d(-0.0511, 0.0035, 0.0014)).norm(), 1e-9);
  Eigen::Matrix3d file_rotation;
  file_rotation << 0.0018, 0.1098, -0.9940, -0.9999, -0.0016, -0.0020, -0.0018, 0.9940, 0.1098;
  const Eigen::Matrix3d& rotation = imu_T_depth.linear();
  EXPECT_LE((rotation - file_rotation).cwiseAbs().maxCoeff(), 2e-4);
  EXPECT_LE((rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(rotation.determinant(), 1.0, 1e-12);
  const double tilt_deg = std::acos(rotation(2, 1)) * 180.0 / M_PI;  // IMU z against the depth camera's y
  EXPECT_NEAR(tilt_deg, 6.3, 0.2);
  const Eigen::Vector3d imu_in_depth = imu_T_depth.inverse().translation();
  EXPECT_NEAR(imu_in_depth.z(), -0.051, 0.001);
  EXPECT_LT(imu_in_depth.head<2>().norm(), 0.006);
  // A calibration.json takes it as it is.
  const std::filesystem::path path = std::filesystem::path(testing::TempDir()) / "vkloco_imported_imu.json";
  write_calibration(calibration, path);
  ASSERT_TRUE(read_calibration(path).imu_T_depth);
  EXPECT_EQ(read_calibration(path).imu_T_depth->matrix(), imu_T_depth.matrix());
  std::filesystem::remove(path);
}


TEST(AzureKinectImport, DepthOnlyNeedsNoColourCamera) {
  const std::filesystem::path path = calibration_file("azure_kinect_depth_camera_only.json");
  EXPECT_EQ(import_azure_kinect_calibration(path, DepthMode::wfov_2x2_binned).depth,
            test::real_wfov_unit("sdk_test_unit"));
  try {
    import_azure_kinect_calibration(path, DepthMode::wfov_2x2_binned, ColorResolution::res_720p);
    FAIL() << "no error";
  } catch (const Error& error) {
    EXPECT_EQ(std::string(error.what()),
              path.string() +
                  ": CalibrationInformation.Cameras has no camera with Location "
                  "\"CALIBRATION_CameraLocationPV0\"");
  }
}

std::string import_error(const std::string& file) {
  try {
    import_azure_kinect_calibration(calibration_file("invalid") / file,
                                    DepthMode::wfov_2x2_binned, ColorResolution::res_720p);
  } catch (const Error& error) {
    return error.what();
  }
  return "no error";
}

TEST(AzureKinectImport, GyroscopeTurnedFromTheAccelerometerIsAnError) {
  EXPECT_THAT(import_error("azure_gyro_axes_not_the_accelerometers.json"),
              HasSubstr("azure_gyro_axes_not_the_accelerometers.json: CalibrationInformation.InertialSensors[0]"
                        ".Rt.Rotation must be the accelerometer's (one IMU frame), got one 2"));
}

TEST(AzureKinectImport, ErrorsNameTheFileAndTheField) {
  const std::string invalid = calibration_file("invalid").string() + "/";
  EXPECT_EQ(import_error("azure_model_parameters_13.json"),
            invalid + "azure_model_parameters_13.json: CalibrationInformation.Cameras[0]."
                      "Intrinsics.ModelParameters must have 14 numbers, got 13");
  EXPECT_EQ(import_error("azure_fx_is_null.json"),
            invalid + "azure_fx_is_null.json: CalibrationInformation.Cameras[0].Intrinsics."
                      "ModelParameters[2] must be a number, got null");
  EXPECT_EQ(import_error("azure_no_depth_camera.json"),
            invalid + "azure_no_depth_camera.json: CalibrationInformation.Cameras has no camera "
                      "with Location \"CALIBRATION_CameraLocationD0\"");
  EXPECT_EQ(import_error("azure_rational_6kt.json"),
            invalid + "azure_rational_6kt.json: CalibrationInformation.Cameras[0].Intrinsics."
                      "ModelType must be \"CALIBRATION_LensDistortionModelBrownConrady\", got the "
                      "string \"CALIBRATION_LensDistortionModelRational6KT\"");
  EXPECT_THAT(import_error("azure_color_rotation_not_orthonormal.json"),
              HasSubstr("azure_color_rotation_not_orthonormal.json: CalibrationInformation."
                        "Cameras[1].Rt must have an orthonormal rotation"));
  EXPECT_THAT(import_error("no_such_file.json"), HasSubstr("no_such_file.json: no such file"));
}

TEST(AzureKinectImport, RejectsAFileFromAnotherCamera) {
  // Our own calibration.json is not an Azure Kinect calibration.
  try {
    import_azure_kinect_calibration(calibration_file("sdk_test_unit_wfov_2x2_binned.json"),
                                    DepthMode::wfov_2x2_binned);
    FAIL() << "no error";
  } catch (const Error& error) {
    EXPECT_THAT(error.what(), HasSubstr("CalibrationInformation is missing"));
  }
}

TEST(DepthModeNames, RoundTripAndListTheValidNamesOnError) {
  for (const char* name :
       {"nfov-2x2-binned", "nfov-unbinned", "wfov-2x2-binned", "wfov-unbinned", "passive-ir"})
    EXPECT_EQ(to_string(parse_depth_mode(name)), name);
  try {
    parse_depth_mode("wfov");
    FAIL() << "no error";
  } catch (const Error& error) {
    EXPECT_EQ(std::string(error.what()),
              "unknown depth mode \"wfov\", expected one of: nfov-2x2-binned, nfov-unbinned, "
              "wfov-2x2-binned, wfov-unbinned, passive-ir");
  }
}

TEST(ColorResolutionNames, RoundTripAndListTheValidNamesOnError) {
  for (const char* name : {"720p", "1080p", "1440p", "1536p", "2160p", "3072p"})
    EXPECT_EQ(to_string(parse_color_resolution(name)), name);
  try {
    parse_color_resolution("4k");
    FAIL() << "no error";
  } catch (const Error& error) {
    EXPECT_EQ(std::string(error.what()),
              "unknown colour resolution \"4k\", expected one of: 720p, 1080p, 1440p, 1536p, "
              "2160p, 3072p");
  }
}

}  // namespace
}  // namespace vkloco::camera
