#include <gtest/gtest.h>

#include "camera/test_calibrations.hpp"
#include "camera_params.h"
#include "vkloco/camera/camera_model.hpp"
#include "vkloco/error.hpp"

namespace vkloco::camera {
namespace {

TEST(GpuParams, CarryEveryParameterOfBrownConradyAsFloat) {
  const Intrinsics intrinsics = test::real_wfov_unit("device_a");
  const shader_layout::CameraParams params = to_gpu_params(intrinsics);
  EXPECT_FLOAT_EQ(params.focal_principal.x, 252.304f);
  EXPECT_FLOAT_EQ(params.focal_principal.y, 252.366f);
  EXPECT_FLOAT_EQ(params.focal_principal.z, 262.141f);
  EXPECT_FLOAT_EQ(params.focal_principal.w, 264.165f);
  EXPECT_FLOAT_EQ(params.radial_k1234.x, 0.5479f);
  EXPECT_FLOAT_EQ(params.radial_k1234.y, -0.0210f);
  EXPECT_FLOAT_EQ(params.radial_k1234.z, -0.0027f);
  EXPECT_FLOAT_EQ(params.radial_k1234.w, 0.8897f);
  EXPECT_FLOAT_EQ(params.radial_k56_tangent.x, 0.0861f);
  EXPECT_FLOAT_EQ(params.radial_k56_tangent.y, -0.0139f);
  EXPECT_FLOAT_EQ(params.radial_k56_tangent.z, 2.06e-5f);   // p1
  EXPECT_FLOAT_EQ(params.radial_k56_tangent.w, -7.21e-5f);  // p2
  EXPECT_FLOAT_EQ(params.cod_radius.x, 0.0f);
  EXPECT_FLOAT_EQ(params.cod_radius.y, 0.0f);
  EXPECT_FLOAT_EQ(params.cod_radius.z, 1.74f);
  EXPECT_EQ(params.size_model.x, 512);
  EXPECT_EQ(params.size_model.y, 512);
  EXPECT_EQ(params.size_model.z, VKLOCO_CAMERA_MODEL_BROWN_CONRADY);
}

TEST(GpuParams, ResolveAnUnsetMetricRadiusAsTheSdkDoes) {
  Intrinsics intrinsics = test::real_wfov_unit("device_a");
  intrinsics.metric_radius = 0.0;
  EXPECT_FLOAT_EQ(to_gpu_params(intrinsics).cod_radius.z, 1.7f);
}

TEST(GpuParams, MarkAPinhole) {
  const shader_layout::CameraParams params = to_gpu_params(test::vga_pinhole());
  EXPECT_EQ(params.size_model.z, VKLOCO_CAMERA_MODEL_PINHOLE);
  EXPECT_FLOAT_EQ(params.focal_principal.z, 319.5f);
}

TEST(GpuParams, RejectInvalidIntrinsics) {
  Intrinsics intrinsics = test::vga_pinhole();
  intrinsics.width = 0;
  EXPECT_THROW(to_gpu_params(intrinsics), Error);
}

}  // namespace
}  // namespace vkloco::camera
