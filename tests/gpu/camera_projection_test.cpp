// shaders/include/camera.glsl against engine/camera on every pixel of real calibrations.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "support/gpu_fixture.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/camera/camera_model.hpp"
#include "vkloco/camera/ray_table.hpp"
#include "vkloco/gpu/buffer.hpp"
#include "vkloco/gpu/command_stream.hpp"
#include "vkloco/gpu/pipeline.hpp"

namespace vkloco::camera {
namespace {

using CameraOnGpu = test::GpuTest;

struct Projected {
  std::vector<Eigen::Vector4f> pixels;  // u, v, valid, 0
};

Projected project_on_gpu(const gpu::Context& context, const Intrinsics& intrinsics,
                         const std::vector<Eigen::Vector4f>& points) {
  const gpu::Pipeline pipeline = gpu::Pipeline::create_compute(
      context, {.shader = "camera/project_points.comp",
                .bindings = {gpu::BindingType::uniform_buffer, gpu::BindingType::storage_buffer,
                             gpu::BindingType::storage_buffer},
                .push_constant_bytes = sizeof(std::uint32_t)});
  const auto params = to_gpu_params(intrinsics);
  gpu::Buffer camera = gpu::Buffer::create(context, sizeof params, gpu::BufferKind::device);
  camera.upload(std::as_bytes(std::span(&params, 1)));
  gpu::Buffer input = gpu::Buffer::create(context, points.size() * 16, gpu::BufferKind::device);
  input.upload_span(std::span<const Eigen::Vector4f>(points));
  gpu::Buffer output = gpu::Buffer::create(context, points.size() * 16, gpu::BufferKind::readback);
  gpu::DescriptorSet set = gpu::DescriptorSet::create(context, pipeline);
  set.bind(0, camera).bind(1, input).bind(2, output);
  gpu::CommandStream stream = gpu::CommandStream::create(context);
  stream.begin();
  const auto count = static_cast<std::uint32_t>(points.size());
  stream.dispatch(pipeline, set, count, (count + 63) / 64);
  stream.submit_and_wait();
  Projected out{std::vector<Eigen::Vector4f>(points.size())};
  output.download_span(std::span(out.pixels));
  return out;
}

bool on_the_rim(const Intrinsics& intrinsics, const Eigen::Vector4f& p) {
  if (intrinsics.model != LensModel::brown_conrady || !(p.z() > 0.0f)) return false;
  const double x = double(p.x()) / p.z() - intrinsics.codx, y = double(p.y()) / p.z() - intrinsics.cody;
  const double r2 = std::pow(effective_metric_radius(intrinsics), 2);
  return std::abs(x * x + y * y - r2) <= 1e-5 * r2;
}

// Every pixel's ray at a depth, plus points beyond the metric radius and behind the camera.
void expect_gpu_matches_cpu(const gpu::Context& context, const Intrinsics& intrinsics) {
  const RayTable rays(intrinsics);
  const CameraModel<double> model(intrinsics);
  std::vector<Eigen::Vector4f> points;
  for (int v = 0; v < rays.height(); ++v) {
    for (int u = 0; u < rays.width(); ++u) {
      if (const auto ray = rays.ray(u, v)) {
        const float depth_m = 0.5f + 2.0f * float((u + v) % 7) / 7.0f;
        points.emplace_back(ray->x() * depth_m, ray->y() * depth_m, depth_m, 0.0f);
      }
    }
  }
  const std::size_t on_pixels = points.size();
  points.emplace_back(3.0f, 0.0f, 1.0f, 0.0f);    // normalized radius 3: beyond any metric radius
  points.emplace_back(0.0f, -2.5f, 1.0f, 0.0f);
  points.emplace_back(0.1f, 0.1f, -1.0f, 0.0f);   // behind the camera
  const Projected gpu = project_on_gpu(context, intrinsics, points);
  double worst_px = 0.0;
  std::size_t disagreements = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto cpu = model.project(points[i].head<3>().cast<double>());
    const bool gpu_valid = gpu.pixels[i].z() != 0.0f;
    if (cpu.has_value() != gpu_valid) {
      // GPU division may round a few ulps differently (Vulkan allows 2.5 ulp); only a
      // point that close to the metric radius may come out on the other side.
      if (!on_the_rim(intrinsics, points[i])) ++disagreements;
      continue;
    }
    if (cpu) worst_px = std::max(worst_px, (cpu->cast<float>() - gpu.pixels[i].head<2>()).cast<double>().norm());
  }
  EXPECT_EQ(disagreements, 0u);
  EXPECT_LE(worst_px, 1e-3) << "worst GPU-CPU difference over " << on_pixels << " pixels";
  // Beyond the metric radius (Brown-Conrady only) and behind the camera: rejected.
  const bool has_radius = intrinsics.model == LensModel::brown_conrady;
  EXPECT_EQ(gpu.pixels[on_pixels].z() != 0.0f, !has_radius);
  EXPECT_EQ(gpu.pixels[on_pixels + 1].z() != 0.0f, !has_radius);
  EXPECT_EQ(gpu.pixels[on_pixels + 2].z(), 0.0f);
}

TEST_F(CameraOnGpu, GlslProjectionMatchesCpuOnEveryPixelOfTheRealCalibrations) {
  const std::filesystem::path dir = VKLOCO_TEST_DATA_DIR "/calibrations";
  int units = 0;
  for (const char* unit : {"sdk_test_unit_wfov_2x2_binned.json", "device_a_wfov_2x2_binned.json",
                           "device_b_wfov_2x2_binned.json", "device_c_wfov_2x2_binned.json"}) {
    SCOPED_TRACE(unit);
    expect_gpu_matches_cpu(context(), read_calibration(dir / unit).depth);
    ++units;
  }
  EXPECT_EQ(units, 4);
}

TEST_F(CameraOnGpu, GlslPinholeMatchesCpu) {
  const Intrinsics pinhole{.model = LensModel::pinhole, .width = 64, .height = 48,
                           .fx = 60.0, .fy = 61.0, .cx = 31.5, .cy = 23.5};
  expect_gpu_matches_cpu(context(), pinhole);
}

}  // namespace
}  // namespace vkloco::camera
