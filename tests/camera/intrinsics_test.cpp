#include "vkloco/camera/intrinsics.hpp"

#include <cmath>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "camera/test_calibrations.hpp"
#include "vkloco/camera/camera_model.hpp"
#include "vkloco/error.hpp"

namespace vkloco::camera {
namespace {

using testing::HasSubstr;

std::string validation_error(const Intrinsics& intrinsics) {
  try {
    validate(intrinsics, "depth");
  } catch (const Error& error) {
    return error.what();
  }
  return "no error";
}

TEST(Intrinsics, ValidationNamesTheFieldAndTheValue) {
  const Intrinsics good = test::real_wfov_unit("sdk_test_unit");
  EXPECT_NO_THROW(validate(good));

  Intrinsics bad = good;
  bad.fx = -3.2;
  EXPECT_EQ(validation_error(bad), "depth.fx must be > 0, got -3.2");
  bad = good;
  bad.fy = 0.0;
  EXPECT_EQ(validation_error(bad), "depth.fy must be > 0, got 0");
  bad = good;
  bad.cx = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(validation_error(bad), "depth.cx must be finite, got nan");
  bad = good;
  bad.k[4] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(validation_error(bad), "depth.k[4] must be finite, got inf");
  bad = good;
  bad.p2 = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(validation_error(bad), "depth.p[1] must be finite, got nan");
  bad = good;
  bad.width = 0;
  EXPECT_EQ(validation_error(bad), "depth.width must be > 0, got 0");
  bad = good;
  bad.height = -512;
  EXPECT_EQ(validation_error(bad), "depth.height must be > 0, got -512");
  bad = good;
  bad.metric_radius = -1.7;
  EXPECT_EQ(validation_error(bad), "depth.metric_radius must be >= 0, got -1.7");
}

TEST(Intrinsics, DefaultIntrinsicsAreIncompleteAndRejected) {
  EXPECT_EQ(validation_error(Intrinsics{}), "depth.width must be > 0, got 0");
}

TEST(Intrinsics, PinholeMustNotCarryDistortion) {
  Intrinsics pinhole = test::vga_pinhole();
  EXPECT_NO_THROW(validate(pinhole));
  pinhole.k[0] = 0.1;
  EXPECT_EQ(validation_error(pinhole), "depth.k[0] must be 0 for a pinhole camera, got 0.1");
  pinhole = test::vga_pinhole();
  pinhole.metric_radius = 1.7;
  EXPECT_THAT(validation_error(pinhole), HasSubstr("depth.metric_radius must be 0 for a pinhole"));
}

// The SDK's rule: a metric radius that was not estimated (<= 1e-4) means 1.7.
TEST(Intrinsics, UnsetMetricRadiusMeansTheSdkDefault) {
  Intrinsics intrinsics = test::real_wfov_unit("device_a");
  EXPECT_DOUBLE_EQ(effective_metric_radius(intrinsics), 1.74);
  intrinsics.metric_radius = 0.0;
  EXPECT_DOUBLE_EQ(effective_metric_radius(intrinsics), 1.7);
  intrinsics.metric_radius = 1e-4;
  EXPECT_DOUBLE_EQ(effective_metric_radius(intrinsics), 1.7);
  EXPECT_NO_THROW(validate(intrinsics));
}

TEST(Intrinsics, LensModelNamesRoundTrip) {
  EXPECT_EQ(parse_lens_model(to_string(LensModel::pinhole)), LensModel::pinhole);
  EXPECT_EQ(parse_lens_model(to_string(LensModel::brown_conrady)), LensModel::brown_conrady);
  EXPECT_THROW(parse_lens_model("rational_6kt"), Error);
}

TEST(PyramidLevel, HalvesSizeAndFocalLengthAndMovesThePrincipalPointWithPixelCentres) {
  const Intrinsics level0 = test::real_wfov_unit("sdk_test_unit");
  const Intrinsics level2 = intrinsics_at_level(level0, 2);
  EXPECT_EQ(level2.width, 128);
  EXPECT_EQ(level2.height, 128);
  EXPECT_DOUBLE_EQ(level2.fx, level0.fx / 4.0);
  EXPECT_DOUBLE_EQ(level2.fy, level0.fy / 4.0);
  EXPECT_DOUBLE_EQ(level2.cx, (level0.cx + 0.5) / 4.0 - 0.5);
  EXPECT_DOUBLE_EQ(level2.cy, (level0.cy + 0.5) / 4.0 - 0.5);
  EXPECT_EQ(level2.k, level0.k);
  EXPECT_EQ(level2.p1, level0.p1);
  EXPECT_EQ(level2.p2, level0.p2);
  EXPECT_EQ(level2.metric_radius, level0.metric_radius);
  EXPECT_EQ(intrinsics_at_level(level0, 0), level0);
}

// A level-l pixel covers 2^l x 2^l level-0 pixels, so a point seen at level-0 pixel u is
// seen at level-l pixel (u + 0.5) / 2^l - 0.5.
TEST(PyramidLevel, ProjectsEveryPointToTheMatchingCoarsePixel) {
  const Intrinsics level0 = test::real_wfov_unit("device_b");
  const CameraModel<double> fine(level0);
  for (int level = 1; level <= 3; ++level) {
    const CameraModel<double> coarse(intrinsics_at_level(level0, level));
    const double scale = std::ldexp(1.0, -level);
    for (const Eigen::Vector3d& p_c :
         {Eigen::Vector3d(0.3, -0.2, 1.1), Eigen::Vector3d(-0.9, 0.7, 0.8)}) {
      const auto uv_fine = fine.project(p_c);
      const auto uv_coarse = coarse.project(p_c);
      ASSERT_TRUE(uv_fine && uv_coarse);
      EXPECT_LE((((uv_fine->array() + 0.5) * scale - 0.5).matrix() - *uv_coarse).norm(), 1e-9);
    }
  }
}

TEST(PyramidLevel, RejectsSizesThatDoNotHalve) {
  Intrinsics nfov = test::real_wfov_unit("sdk_test_unit");
  nfov.width = 320;
  nfov.height = 288;
  EXPECT_EQ(intrinsics_at_level(nfov, 5).height, 9);
  try {
    intrinsics_at_level(nfov, 6);
    FAIL() << "no error";
  } catch (const Error& error) {
    EXPECT_THAT(error.what(), HasSubstr("a 320x288 image cannot be halved 6 times"));
  }
  EXPECT_THROW(intrinsics_at_level(nfov, -1), Error);
}

}  // namespace
}  // namespace vkloco::camera
