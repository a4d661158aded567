#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "camera/test_calibrations.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/error.hpp"

namespace vkloco::camera {
namespace {

using testing::HasSubstr;
using test::calibration_file;

class CalibrationFile : public testing::Test {
 protected:
  void SetUp() override {
    folder_ = std::filesystem::path(testing::TempDir()) /
              ("vkloco_calibration_" +
               std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(folder_);
    std::filesystem::create_directories(folder_);
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }

  std::filesystem::path folder_;
};

Calibration depth_and_color() {
  Calibration calibration;
  calibration.depth = test::real_wfov_unit("device_b");
  Intrinsics color = test::real_wfov_unit("sdk_test_unit");
  color.width = 1280;
  color.height = 720;
  color.fx = 605.25;
  color.fy = 604.75;
  color.cx = 638.4;
  color.cy = 366.1;
  color.codx = 0.001;
  color.cody = -0.002;
  calibration.color = color;
  Eigen::Isometry3d color_T_depth = Eigen::Isometry3d::Identity();
  color_T_depth.linear() = Eigen::AngleAxisd(-0.1, Eigen::Vector3d(1, 0.02, 0)).toRotationMatrix();
  color_T_depth.translation() = Eigen::Vector3d(-0.032, -0.002, 0.0039);
  calibration.color_T_depth = color_T_depth;
  return calibration;
}

TEST_F(CalibrationFile, WriteThenReadGivesTheSameCalibration) {
  const Calibration written = depth_and_color();
  const std::filesystem::path path = folder_ / "calibration.json";
  write_calibration(written, path);
  const Calibration read = read_calibration(path);
  EXPECT_EQ(read.depth_scale, written.depth_scale);
  EXPECT_EQ(read.depth, written.depth);
  EXPECT_EQ(read.color, written.color);
  ASSERT_TRUE(read.color_T_depth);
  EXPECT_EQ(read.color_T_depth->matrix(), written.color_T_depth->matrix());
  // Only the file itself is left: the temporary was renamed onto it.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(folder_),
                          std::filesystem::directory_iterator()),
            1);
}

TEST_F(CalibrationFile, ImuPoseRoundTripsWithOrWithoutColour) {
  Calibration written = depth_and_color();
  Eigen::Isometry3d imu_T_depth = Eigen::Isometry3d::Identity();
  imu_T_depth.linear() = Eigen::AngleAxisd(2.03, Eigen::Vector3d(-0.58, 0.61, -0.54).normalized()).toRotationMatrix();
  imu_T_depth.translation() = Eigen::Vector3d(-0.0511, 0.0035, 0.0014);
  written.imu_T_depth = imu_T_depth;
  const std::filesystem::path path = folder_ / "calibration.json";
  write_calibration(written, path);
  Calibration read = read_calibration(path);
  ASSERT_TRUE(read.imu_T_depth);
  EXPECT_EQ(read.imu_T_depth->matrix(), imu_T_depth.matrix());
  EXPECT_EQ(read.color_T_depth->matrix(), written.color_T_depth->matrix());
  // An IMU needs no colour camera.
  written.color.reset();
  written.color_T_depth.reset();
  write_calibration(written, path);
  read = read_calibration(path);
  EXPECT_FALSE(read.color);
  ASSERT_TRUE(read.imu_T_depth);
  EXPECT_EQ(read.imu_T_depth->matrix(), imu_T_depth.matrix());
  // Without one, the file has none.
  written.imu_T_depth.reset();
  write_calibration(written, path);
  EXPECT_FALSE(read_calibration(path).imu_T_depth);
}

TEST_F(CalibrationFile, WriteRejectsAMirroredImuFrame) {
  Calibration calibration;
  calibration.depth = test::vga_pinhole();
  Eigen::Isometry3d mirrored = Eigen::Isometry3d::Identity();
  mirrored.linear().diagonal() = Eigen::Vector3d(1, -1, 1);
  calibration.imu_T_depth = mirrored;
  try {
    write_calibration(calibration, folder_ / "calibration.json");
    FAIL() << "no error";
  } catch (const Error& error) {
    EXPECT_THAT(error.what(), HasSubstr("calibration.json: imu_T_depth must have an orthonormal rotation R with "
                                        "det R = +1"));
  }
  EXPECT_TRUE(std::filesystem::is_empty(folder_));
}

TEST_F(CalibrationFile, WriteReplacesAnExistingFile) {
  const std::filesystem::path path = folder_ / "calibration.json";
  write_calibration(depth_and_color(), path);
  Calibration depth_only;
  depth_only.depth = test::vga_pinhole();
  depth_only.depth_scale = 1.0 / 5000.0;
  write_calibration(depth_only, path);
  const Calibration read = read_calibration(path);
  EXPECT_EQ(read.depth, depth_only.depth);
  EXPECT_EQ(read.depth_scale, 1.0 / 5000.0);
  EXPECT_FALSE(read.color);
  EXPECT_FALSE(read.color_T_depth);
}

TEST_F(CalibrationFile, WrittenFileReadsLikeTheDesignExample) {
  Calibration calibration;
  calibration.depth = test::real_wfov_unit("device_a");
  const std::filesystem::path path = folder_ / "calibration.json";
  write_calibration(calibration, path);
  std::ifstream stream(path);
  std::stringstream text;
  text << stream.rdbuf();
  EXPECT_EQ(text.str(),
            "{\n"
            "  \"depth_scale\": 0.001,\n"
            "  \"depth\": {\n"
            "    \"model\": \"brown_conrady\",\n"
            "    \"width\": 512,\n"
            "    \"height\": 512,\n"
            "    \"fx\": 252.304,\n"
            "    \"fy\": 252.366,\n"
            "    \"cx\": 262.141,\n"
            "    \"cy\": 264.165,\n"
            "    \"k\": [0.5479, -0.021, -0.0027, 0.8897, 0.0861, -0.0139],\n"
            "    \"p\": [2.06e-05, -7.21e-05],\n"
            "    \"cod\": [0.0, 0.0],\n"
            "    \"metric_radius\": 1.74\n"
            "  }\n"
            "}\n");
}

TEST_F(CalibrationFile, WriteResolvesAnUnsetMetricRadiusSoTheFileReadsBack) {
  Calibration calibration;
  calibration.depth = test::real_wfov_unit("device_a");
  calibration.depth.metric_radius = 0.0;
  const std::filesystem::path path = folder_ / "calibration.json";
  write_calibration(calibration, path);
  EXPECT_EQ(read_calibration(path).depth.metric_radius, 1.7);
}

TEST_F(CalibrationFile, WriteRejectsAnInvalidCalibrationAndLeavesNoFile) {
  Calibration calibration;
  calibration.depth = test::vga_pinhole();
  calibration.color_T_depth = Eigen::Isometry3d::Identity();
  const std::filesystem::path path = folder_ / "calibration.json";
  try {
    write_calibration(calibration, path);
    FAIL() << "no error";
  } catch (const Error& error) {
    EXPECT_THAT(error.what(),
                HasSubstr("calibration.json: color_T_depth is given but color is not"));
  }
  EXPECT_TRUE(std::filesystem::is_empty(folder_));
}

TEST_F(CalibrationFile, WriteIntoAMissingFolderNamesTheFile) {
  Calibration calibration;
  calibration.depth = test::vga_pinhole();
  const std::filesystem::path path = folder_ / "no_such_folder" / "calibration.json";
  try {
    write_calibration(calibration, path);
    FAIL() << "no error";
  } catch (const Error& error) {
    EXPECT_THAT(error.what(), HasSubstr(path.string() + ": cannot create a file in"));
  }
}

TEST(Calibration, ReadsTheFourRealUnits) {
  for (const char* unit : test::kRealWfovUnits) {
    const Calibration calibration =
        read_calibration(calibration_file(std::string(unit) + "_wfov_2x2_binned.json"));
    EXPECT_EQ(calibration.depth_scale, 0.001) << unit;
    EXPECT_EQ(calibration.depth.width, 512) << unit;
    EXPECT_EQ(calibration.depth.model, LensModel::brown_conrady) << unit;
    EXPECT_FALSE(calibration.color) << unit;
  }
}

TEST(Calibration, DefaultAssetIsTheSdkTestUnitImportedForWfovBinnedAnd720p) {
  const Calibration asset = read_calibration(std::filesystem::path(VKLOCO_ASSETS_DIR) /
                                             "calibrations" / "azure_kinect_wfov_2x2binned.json");
  const Calibration imported =
      import_azure_kinect_calibration(calibration_file("azure_kinect_sdk_test_unit.json"),
                                      DepthMode::wfov_2x2_binned, ColorResolution::res_720p);
  EXPECT_EQ(asset.depth_scale, 0.001);
  EXPECT_EQ(asset.depth, imported.depth);
  EXPECT_EQ(asset.color, imported.color);
  ASSERT_TRUE(asset.color_T_depth && imported.color_T_depth);
  EXPECT_EQ(asset.color_T_depth->matrix(), imported.color_T_depth->matrix());
  ASSERT_TRUE(asset.imu_T_depth && imported.imu_T_depth);
  EXPECT_EQ(asset.imu_T_depth->matrix(), imported.imu_T_depth->matrix());
}

std::string read_error(const std::filesystem::path& path) {
  try {
    read_calibration(path);
  } catch (const Error& error) {
    return error.what();
  }
  return "no error";
}

struct BadFile {
  const char* file;
  const char* message;  // after "<path>: "
};

class BadCalibrationFile : public testing::TestWithParam<BadFile> {};

TEST_P(BadCalibrationFile, IsRejectedWithAMessageNamingFileFieldAndExpectation) {
  const std::filesystem::path path = calibration_file("invalid") / GetParam().file;
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_THAT(read_error(path), HasSubstr(path.string() + ": " + GetParam().message));
}

INSTANTIATE_TEST_SUITE_P(
    Calibration, BadCalibrationFile,
    testing::Values(
        BadFile{"malformed_missing_comma.json",
                "malformed JSON near depth.fy: parse error at line 9, column 8: syntax error "
                "while parsing object - unexpected string literal; expected '}'"},
        BadFile{"fx_is_a_string.json",
                "depth.fx must be a number, got the string \"252.3236846923828\""},
        BadFile{"fy_is_null.json", "depth.fy must be a number, got null"},
        BadFile{"cx_out_of_range.json", "depth.cx must be a finite number, got 1e400"},
        BadFile{"fx_negative.json", "depth.fx must be > 0, got -3.2"},
        BadFile{"metric_radius_zero.json",
                "depth.metric_radius must be > 0.0001 (a normalized radius), got 0"},
        BadFile{"k_has_five_numbers.json", "depth.k must have 6 numbers, got 5"},
        BadFile{"unknown_depth_field.json",
                "depth.skew is not a known field; expected only: model, width, height, fx, fy, "
                "cx, cy, k, p, cod, metric_radius"},
        BadFile{"unknown_top_level_field.json",
                "notes is not a known field; expected only: depth_scale, depth, color, "
                "color_T_depth, imu_T_depth"},
        BadFile{"width_not_integer.json", "depth.width must be an integer, got 512.5"},
        BadFile{"duplicate_field.json", "depth.fx appears twice"},
        BadFile{"depth_scale_zero.json", "depth_scale must be > 0, got 0"},
        BadFile{"pinhole_with_k.json",
                "depth.k is not a known field; expected only: model, width, height, fx, fy, cx, "
                "cy"},
        BadFile{"unknown_model.json",
                "depth.model must be \"pinhole\" or \"brown_conrady\", got the string "
                "\"fisheye\""},
        BadFile{"color_T_depth_bad_last_row.json",
                "color_T_depth[3] must be [0, 0, 0, 1], got [0,0,1,1]"},
        BadFile{"color_T_depth_not_a_rotation.json",
                "color_T_depth must have an orthonormal rotation R with det R = +1"},
        BadFile{"color_T_depth_three_rows.json", "color_T_depth must have 4 rows, got 3"},
        BadFile{"color_T_depth_without_color.json", "color_T_depth is given but color is not"},
        // A mirrored IMU frame (one axis's sign wrong) is not a rigid transform.
        BadFile{"imu_T_depth_not_a_rotation.json",
                "imu_T_depth must have an orthonormal rotation R with det R = +1 (|R^T R - I| <= "
                "1e-05), got |R^T R - I| = 0 and det R = -1"},
        BadFile{"imu_T_depth_bad_last_row.json", "imu_T_depth[3] must be [0, 0, 0, 1], got [0,0,0.5,1]"}),
    [](const auto& bad) {
      const std::string file = bad.param.file;
      return file.substr(0, file.size() - 5);
    });

TEST(Calibration, MissingFileIsNamed) {
  const std::filesystem::path path = calibration_file("no_such_calibration.json");
  EXPECT_EQ(read_error(path), path.string() + ": no such file");
}

TEST(Calibration, FolderIsNotACalibrationFile) {
  const std::filesystem::path path = calibration_file("invalid");
  EXPECT_EQ(read_error(path), path.string() + ": is a folder, expected a JSON file");
}

}  // namespace
}  // namespace vkloco::camera
