#include "vkloco/camera/camera_model.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "camera/test_calibrations.hpp"
#include "vkloco/error.hpp"

namespace vkloco::camera {
namespace {

using test::kRealWfovUnits;
using test::real_wfov_unit;

// shared/reference/azure_kinect.md, "Golden values": the k4a SDK's transformation test
// unprojects pixel (256, 256) of its test unit at 1000 mm to this point (mm).
const Eigen::Vector3d kGoldenPoint_mm(-2.45376134, -1.66107690, 1000.0);

TEST(CameraModel, UnprojectMatchesAzureKinectGoldenPixel) {
  const Intrinsics sdk_unit = real_wfov_unit("sdk_test_unit");
  const auto xy = CameraModel<double>(sdk_unit).unproject(Eigen::Vector2d(256, 256));
  ASSERT_TRUE(xy);
  EXPECT_NEAR(xy->x() * 1000.0, kGoldenPoint_mm.x(), 1e-3);
  EXPECT_NEAR(xy->y() * 1000.0, kGoldenPoint_mm.y(), 1e-3);
}

TEST(CameraModel, FloatUnprojectMatchesAzureKinectGoldenPixel) {
  const Intrinsics sdk_unit = real_wfov_unit("sdk_test_unit");
  const auto xy = CameraModel<float>(sdk_unit).unproject(Eigen::Vector2f(256, 256));
  ASSERT_TRUE(xy);
  EXPECT_NEAR(xy->x() * 1000.0, kGoldenPoint_mm.x(), 1e-3);
  EXPECT_NEAR(xy->y() * 1000.0, kGoldenPoint_mm.y(), 1e-3);
}

// Distance from the principal point of the pixels at normalized radius r, the largest
// deviation over eight directions from `expected_px`.
double radius_error_px(const Intrinsics& intrinsics, double r, double expected_px) {
  const CameraModel<double> model(intrinsics);
  const Eigen::Vector2d centre(intrinsics.cx, intrinsics.cy);
  double worst_px = 0.0;
  for (int i = 0; i < 8; ++i) {
    const double angle = i * M_PI / 4.0;
    // Just inside, so the metric radius itself rounds to a valid projection.
    const double radius = std::min(r, effective_metric_radius(intrinsics) * (1.0 - 1e-12));
    const Eigen::Vector2d direction(std::cos(angle), std::sin(angle));
    const auto uv = model.project_normalized(radius * direction);
    if (!uv) return INFINITY;
    worst_px = std::max(worst_px, std::abs((*uv - centre).norm() - expected_px));
  }
  return worst_px;
}

// shared/reference/azure_kinect.md, "Real WFOV 2x2 binned calibrations": every unit maps
// normalized radius 0.5 to about 116.7 px, 1.0 to about 196 px and its metric radius to
// about 256 px. Measured on all four units: within 0.07, 0.2 and 0.5 px. Dropping k4..k6
// misses by 28 px or more, reading the coefficients in OpenCV's order by 12 px or more.
// Swapping p1 and p2 moves these radii by < 0.06 px: the golden point-cloud mean catches
// that instead (ray_table_test.cpp).
constexpr double kRadius05Px = 116.7, kRadius05TolerancePx = 0.2;
constexpr double kRadius10Px = 196.0, kRadius10TolerancePx = 0.5;
constexpr double kMetricRadiusPx = 256.0, kMetricRadiusTolerancePx = 1.0;

bool matches_published_radii(const Intrinsics& intrinsics) {
  return radius_error_px(intrinsics, 0.5, kRadius05Px) <= kRadius05TolerancePx &&
         radius_error_px(intrinsics, 1.0, kRadius10Px) <= kRadius10TolerancePx &&
         radius_error_px(intrinsics, 10.0, kMetricRadiusPx) <= kMetricRadiusTolerancePx;
}

class RealWfovUnit : public testing::TestWithParam<const char*> {
 protected:
  Intrinsics intrinsics_ = real_wfov_unit(GetParam());
};

TEST_P(RealWfovUnit, RadiiMatchThePublishedFieldOfView) {
  EXPECT_LE(radius_error_px(intrinsics_, 0.5, kRadius05Px), kRadius05TolerancePx);
  EXPECT_LE(radius_error_px(intrinsics_, 1.0, kRadius10Px), kRadius10TolerancePx);
  EXPECT_LE(radius_error_px(intrinsics_, 10.0, kMetricRadiusPx), kMetricRadiusTolerancePx);
}

TEST_P(RealWfovUnit, RadiiCatchADroppedRationalTerm) {
  Intrinsics no_denominator = intrinsics_;
  no_denominator.k[3] = no_denominator.k[4] = no_denominator.k[5] = 0.0;
  EXPECT_FALSE(matches_published_radii(no_denominator));
}

TEST_P(RealWfovUnit, RadiiCatchTheOpenCvParameterOrder) {
  // OpenCV's rational order k1 k2 p1 p2 k3 k4 k5 k6 read as if it were k1..k6.
  Intrinsics shifted = intrinsics_;
  shifted.k = {intrinsics_.k[0], intrinsics_.k[1], intrinsics_.p1, intrinsics_.p2,
               intrinsics_.k[2], intrinsics_.k[3]};
  EXPECT_FALSE(matches_published_radii(shifted));
}

TEST_P(RealWfovUnit, ProjectInvertsUnprojectOverTheWholeValidDisc) {
  const CameraModel<double> model(intrinsics_);
  int valid_pixels = 0;
  double worst_px = 0.0;
  for (int v = 0; v < intrinsics_.height; ++v) {
    for (int u = 0; u < intrinsics_.width; ++u) {
      const Eigen::Vector2d uv(u, v);
      const auto xy = model.unproject(uv);
      if (!xy) continue;
      ++valid_pixels;
      const auto reprojected = model.project_normalized(*xy);
      ASSERT_TRUE(reprojected) << "pixel " << u << ", " << v;
      worst_px = std::max(worst_px, (*reprojected - uv).norm());
    }
  }
  EXPECT_LE(worst_px, 1e-6);
  // The valid disc has a radius of about 256 px: pi 256^2 = 205887 pixels.
  EXPECT_NEAR(valid_pixels, 205887, 3000);
}

TEST_P(RealWfovUnit, ProjectRejectsPointsBeyondTheMetricRadius) {
  const CameraModel<double> model(intrinsics_);
  const double radius = effective_metric_radius(intrinsics_);
  EXPECT_TRUE(model.project_normalized(Eigen::Vector2d(0.0, radius * 0.999)));
  EXPECT_FALSE(model.project_normalized(Eigen::Vector2d(0.0, radius * 1.001)));
  // 65 deg off axis along the diagonal, the polynomial alone would put the point into an
  // image corner, where no real ray arrives; it must be rejected, not drawn there.
  const double diagonal = std::tan(65.0 * M_PI / 180.0) / std::sqrt(2.0);
  const Eigen::Vector3d beyond(diagonal, diagonal, 1.0);
  Intrinsics unlimited = intrinsics_;
  unlimited.metric_radius = 100.0;
  const auto unclipped = CameraModel<double>(unlimited).project(beyond);
  ASSERT_TRUE(unclipped);
  EXPECT_LT(unclipped->x(), intrinsics_.width - 1);
  EXPECT_LT(unclipped->y(), intrinsics_.height - 1);
  EXPECT_FALSE(model.project(beyond));
  EXPECT_FALSE(model.project(Eigen::Vector3d(0.1, 0.1, 0.0)));
  EXPECT_FALSE(model.project(Eigen::Vector3d(0.1, 0.1, -1.0)));
}

TEST_P(RealWfovUnit, UnprojectRejectsPixelsOutsideTheDisc) {
  const CameraModel<double> model(intrinsics_);
  const Eigen::Vector2d centre(intrinsics_.cx, intrinsics_.cy);
  for (int i = 0; i < 16; ++i) {
    const double angle = i * M_PI / 8.0;
    const Eigen::Vector2d direction(std::cos(angle), std::sin(angle));
    EXPECT_TRUE(model.unproject(centre + 240.0 * direction)) << "angle " << angle;
    EXPECT_FALSE(model.unproject(centre + 275.0 * direction)) << "angle " << angle;
  }
  EXPECT_FALSE(model.unproject(Eigen::Vector2d(0, 0)));
  EXPECT_FALSE(model.unproject(Eigen::Vector2d(511, 511)));
}

TEST_P(RealWfovUnit, FloatPathAgreesWithDoublePath) {
  const CameraModel<double> exact(intrinsics_);
  const CameraModel<float> fast(intrinsics_);
  for (int v = 8; v < intrinsics_.height; v += 16) {
    for (int u = 8; u < intrinsics_.width; u += 16) {
      const auto xy = exact.unproject(Eigen::Vector2d(u, v));
      const auto xy_float = fast.unproject(Eigen::Vector2f(u, v));
      ASSERT_EQ(xy.has_value(), xy_float.has_value()) << "pixel " << u << ", " << v;
      if (!xy) continue;
      EXPECT_LE((xy->cast<float>() - *xy_float).norm(), 1e-5f);
      const auto uv_float = fast.project_normalized(xy->cast<float>());
      ASSERT_TRUE(uv_float);
      EXPECT_LE((uv_float->cast<double>() - Eigen::Vector2d(u, v)).norm(), 1e-3);
    }
  }
}

// Central differences of project_normalized() and project() on a grid inside the disc.
TEST_P(RealWfovUnit, JacobiansMatchCentralDifferences) {
  const CameraModel<double> model(intrinsics_);
  const double step = 1e-6;
  for (double x = -1.1; x <= 1.1; x += 0.25) {
    for (double y = -1.1; y <= 1.1; y += 0.25) {
      const Eigen::Vector2d xy(x, y);
      const auto projected = model.project_normalized_with_jacobian(xy);
      ASSERT_TRUE(projected);
      for (int i = 0; i < 2; ++i) {
        const Eigen::Vector2d delta = step * Eigen::Vector2d::Unit(i);
        const Eigen::Vector2d numeric =
            (*model.project_normalized(xy + delta) - *model.project_normalized(xy - delta)) /
            (2 * step);
        EXPECT_LE((projected->d_uv.col(i) - numeric).norm(), 1e-5 * projected->d_uv.norm())
            << "d/d" << "xy"[i] << " at " << x << ", " << y;
      }
      const Eigen::Vector3d p_c = 1.7 * Eigen::Vector3d(x, y, 1.0);
      const auto projected_3d = model.project_with_jacobian(p_c);
      ASSERT_TRUE(projected_3d);
      EXPECT_LE((projected_3d->uv_px - projected->uv_px).norm(), 1e-9);
      for (int i = 0; i < 3; ++i) {
        const Eigen::Vector3d delta = step * Eigen::Vector3d::Unit(i);
        const Eigen::Vector2d numeric =
            (*model.project(p_c + delta) - *model.project(p_c - delta)) / (2 * step);
        EXPECT_LE((projected_3d->d_uv.col(i) - numeric).norm(), 1e-5 * projected_3d->d_uv.norm())
            << "d/d" << "XYZ"[i] << " at " << x << ", " << y;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AzureKinect, RealWfovUnit, testing::ValuesIn(kRealWfovUnits),
                         [](const auto& unit) { return std::string(unit.param); });

TEST(CameraModel, PinholeUsesTheClosedForms) {
  const Intrinsics pinhole = test::vga_pinhole();
  const CameraModel<double> model(pinhole);
  const auto uv = model.project(Eigen::Vector3d(0.2, -0.1, 2.0));
  ASSERT_TRUE(uv);
  EXPECT_DOUBLE_EQ(uv->x(), 525.0 * 0.1 + 319.5);
  EXPECT_DOUBLE_EQ(uv->y(), 524.0 * -0.05 + 239.5);
  const auto xy = model.unproject(Eigen::Vector2d(0.0, 479.0));
  ASSERT_TRUE(xy);
  EXPECT_DOUBLE_EQ(xy->x(), -319.5 / 525.0);
  EXPECT_DOUBLE_EQ(xy->y(), 239.5 / 524.0);
  const auto with_jacobian = model.project_with_jacobian(Eigen::Vector3d(0.2, -0.1, 2.0));
  ASSERT_TRUE(with_jacobian);
  Eigen::Matrix<double, 2, 3> expected;
  expected << 525.0 / 2.0, 0.0, -525.0 * 0.2 / 4.0, 0.0, 524.0 / 2.0, -524.0 * -0.1 / 4.0;
  EXPECT_LE((with_jacobian->d_uv - expected).norm(), 1e-12);
  EXPECT_FALSE(model.project(Eigen::Vector3d(0.2, -0.1, 0.0)));
}

TEST(CameraModel, PinholeRoundTripsEveryPixel) {
  const Intrinsics pinhole = test::vga_pinhole();
  const CameraModel<double> model(pinhole);
  for (int v = 0; v < pinhole.height; v += 7) {
    for (int u = 0; u < pinhole.width; u += 7) {
      const auto xy = model.unproject(Eigen::Vector2d(u, v));
      ASSERT_TRUE(xy);
      const auto uv = model.project(Eigen::Vector3d(xy->x(), xy->y(), 1.0) * 3.0);
      ASSERT_TRUE(uv);
      EXPECT_LE((*uv - Eigen::Vector2d(u, v)).norm(), 1e-9);
    }
  }
}

TEST(CameraModel, RejectsInvalidIntrinsics) {
  Intrinsics bad = test::vga_pinhole();
  bad.fy = -1.0;
  EXPECT_THROW(CameraModel<double>{bad}, Error);
  EXPECT_THROW(CameraModel<float>{bad}, Error);
}

}  // namespace
}  // namespace vkloco::camera
