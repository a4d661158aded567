// `vkloco selfcheck`: the main job until the mission lands. Chooses a device, computes and
// renders on it, and reports what it verified.
#include <nlohmann/json.hpp>

#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

#include "assets.hpp"
#include "commands.hpp"
#include "vkloco/gpu/buffer.hpp"
#include "vkloco/gpu/command_stream.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/gpu/image.hpp"
#include "vkloco/gpu/pipeline.hpp"
#include "vkloco/gpu/sum_reduction.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/camera/ray_table.hpp"
#include "vkloco/render/depth_renderer.hpp"
#include "vkloco/render/ray_caster.hpp"

namespace vkloco::cli {
namespace {

struct Check {
  std::string name;
  bool passed = false;
  std::string detail;
  double ms = 0.0;
};

template <class F>
Check timed(const std::string& name, F&& body) {
  const auto start = std::chrono::steady_clock::now();
  Check check = body();
  check.name = name;
  check.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return check;
}

// The reduction of DESIGN.md against a double CPU sum, and bit-identical on repeat runs.
Check check_reduction(const gpu::Context& context) {
  constexpr std::uint32_t kCount = 512 * 512;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  std::vector<float> values(kCount);
  double expected = 0.0;
  for (float& v : values) {
    v = uniform(rng);
    expected += v;
  }
  gpu::Buffer input = gpu::Buffer::create(context, kCount * sizeof(float), gpu::BufferKind::device);
  input.upload_span(std::span<const float>(values));
  const gpu::SumReduction sum = gpu::SumReduction::create(context, input, kCount);
  gpu::CommandStream stream = gpu::CommandStream::create(context);
  std::vector<std::uint32_t> bits;
  float total = 0.0f;
  for (int run = 0; run < 3; ++run) {
    stream.begin();
    sum.record(stream);
    stream.submit_and_wait();
    total = sum.result();
    bits.push_back(std::bit_cast<std::uint32_t>(total));
  }
  const double relative = std::abs(double(total) - expected) / expected;
  const bool identical = bits[0] == bits[1] && bits[1] == bits[2];
  char detail[160];
  std::snprintf(detail, sizeof detail,
                "sum of %u floats %.6f vs double %.6f (relative %.1e), %s over 3 runs", kCount,
                double(total), expected, relative, identical ? "bit-identical" : "NOT identical");
  return {.passed = relative < 1e-5 && identical, .detail = detail};
}

// A triangle over half of a 64 x 64 target: the covered pixel count is known.
Check check_render(const gpu::Context& context) {
  constexpr std::uint32_t kSize = 64;
  gpu::Image target = gpu::Image::create(context, kSize, kSize, gpu::ImageFormat::r32_float);
  gpu::Image depth = gpu::Image::create(context, kSize, kSize, gpu::ImageFormat::depth32_float);
  const gpu::Pipeline pipeline = gpu::Pipeline::create_graphics(
      context, {.vertex_shader = "gpu/self_check_triangle.vert",
                .fragment_shader = "gpu/self_check_triangle.frag",
                .vertex_stride_bytes = 2 * sizeof(float),
                .vertex_attributes = {{.location = 0, .format = gpu::VertexFormat::float32x2}},
                .color_formats = {gpu::ImageFormat::r32_float},
                .depth_format = gpu::ImageFormat::depth32_float});
  const std::array<float, 6> corners_ndc{-1.0f, -1.0f, 1.0f, -1.0f, -1.0f, 1.0f};
  const std::array<std::uint32_t, 3> indices{0, 1, 2};
  gpu::Buffer vertices = gpu::Buffer::create(context, sizeof corners_ndc, gpu::BufferKind::device);
  vertices.upload_span(std::span<const float>(corners_ndc));
  gpu::Buffer index_buffer = gpu::Buffer::create(context, sizeof indices, gpu::BufferKind::device);
  index_buffer.upload_span(std::span<const std::uint32_t>(indices));
  gpu::CommandStream stream = gpu::CommandStream::create(context);
  stream.begin();
  stream.begin_rendering({.color = {&target}, .clear_color = {{0, 0, 0, 0}}, .depth = &depth});
  stream.draw_indexed(pipeline, nullptr, {}, vertices, index_buffer, 3);
  stream.end_rendering();
  stream.submit_and_wait();
  std::vector<float> pixels(kSize * kSize);
  target.download(std::as_writable_bytes(std::span(pixels)));
  std::size_t covered = 0;
  for (float p : pixels) covered += p == 1.0f ? 1 : 0;
  // Pixel centres strictly inside x + y < 0 (NDC) are covered; the diagonal's are shared.
  const std::size_t inside = kSize * (kSize - 1) / 2;
  const std::size_t on_edge = kSize;
  char detail[128];
  std::snprintf(detail, sizeof detail, "triangle covers %zu of %u pixels (expected %zu..%zu)",
                covered, kSize * kSize, inside, inside + on_edge);
  return {.passed = covered >= inside && covered <= inside + on_edge, .detail = detail};
}

// A tilted, finely tessellated square at 1 m rendered through the depth camera's
// distortion, against the CPU ray-caster: camera.glsl, ray table and raster on the device.
Check check_distorted_render(const gpu::Context& context, const std::string& calibration_file) {
  const camera::Intrinsics intrinsics = camera::read_calibration(calibration_file).depth;
  const camera::RayTable rays(intrinsics);
  constexpr int kCells = 40;
  constexpr float kSize_m = 0.8f;
  std::vector<Eigen::Vector3f> positions;
  std::vector<std::uint32_t> indices;
  for (int j = 0; j <= kCells; ++j) {
    for (int i = 0; i <= kCells; ++i) {
      positions.emplace_back(kSize_m * (float(i) / kCells - 0.5f), kSize_m * (float(j) / kCells - 0.5f), 0.0f);
    }
  }
  for (std::uint32_t j = 0; j < kCells; ++j) {
    for (std::uint32_t i = 0; i < kCells; ++i) {
      const std::uint32_t a = j * (kCells + 1) + i;
      indices.insert(indices.end(), {a, a + 1, a + kCells + 2, a, a + kCells + 2, a + kCells + 1});
    }
  }
  Eigen::Isometry3d c_T_o = Eigen::Isometry3d::Identity();
  c_T_o.translate(Eigen::Vector3d(0.3, -0.1, 1.0)).rotate(Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 1, 0).normalized()));
  const std::vector<render::MeshInstance> instances{{.mesh = 0, .c_T_o = c_T_o}};
  render::DepthRenderer renderer = render::DepthRenderer::create(context, intrinsics, rays);
  renderer.add_mesh(positions, indices);
  const render::DepthFrame gpu = renderer.render(instances);
  const std::vector<render::TriangleMesh> meshes{{positions, indices}};
  const render::DepthFrame cpu = render::ray_cast(rays, meshes, instances);
  std::size_t both = 0, close = 0, object = 0;
  for (std::size_t i = 0; i < cpu.depth_m.size(); ++i) {
    object += cpu.object_id[i] != 0;
    if (gpu.depth_m[i] > 0 && cpu.depth_m[i] > 0) {
      ++both;
      close += std::abs(gpu.depth_m[i] - cpu.depth_m[i]) <= 0.0005f;
    }
  }
  const double share = both > 0 ? double(close) / double(both) : 0.0;
  char detail[200];
  std::snprintf(detail, sizeof detail,
                "%dx%d distorted depth of a tilted square: %.2f %% of %zu pixels within 0.5 mm "
                "of the CPU ray-caster", intrinsics.width, intrinsics.height, 100.0 * share, both);
  return {.passed = object > 1000 && share >= 0.99, .detail = detail};
}

Check check_validation(const gpu::Context& context) {
  if (!context.validation_enabled()) return {.passed = true, .detail = "validation layer off"};
  const auto messages = context.validation_messages();
  std::string detail = std::to_string(messages.size()) + " validation messages";
  if (!messages.empty()) detail += ", first: " + messages.front().text;
  return {.passed = messages.empty(), .detail = detail};
}

int run_selfcheck(const GlobalOptions& global, const std::string& calibration_file) {
  const gpu::Context context = gpu::Context::create({.device_selector = global.device});
  const gpu::DeviceInfo& device = context.device();
  std::vector<Check> checks;
  checks.push_back(timed("compute", [&] { return check_reduction(context); }));
  checks.push_back(timed("render", [&] { return check_render(context); }));
  checks.push_back(timed("distortion", [&] { return check_distorted_render(context, calibration_file); }));
  context.wait_idle();
  checks.push_back(timed("validation", [&] { return check_validation(context); }));
  bool all_passed = true;
  for (const Check& c : checks) all_passed = all_passed && c.passed;
  if (global.json) {
    nlohmann::json out{{"device", device.name},
                       {"device_type", gpu::to_string(device.type)},
                       {"driver", device.driver_name},
                       {"validation", context.validation_enabled()},
                       {"passed", all_passed}};
    for (const Check& c : checks) {
      out["checks"].push_back({{"name", c.name}, {"passed", c.passed}, {"detail", c.detail}, {"ms", c.ms}});
    }
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("vkloco self-check on %s (%s, %s, Vulkan %s, subgroup size %u, validation %s)\n",
                device.name.c_str(), std::string(gpu::to_string(device.type)).c_str(),
                device.driver_name.c_str(), gpu::api_version_string(device.api_version).c_str(),
                device.subgroup_size, context.validation_enabled() ? "on" : "off");
    for (const Check& c : checks) {
      std::printf("  %-4s %-10s %s (%.1f ms)\n", c.passed ? "ok" : "FAIL", c.name.c_str(),
                  c.detail.c_str(), c.ms);
    }
    std::printf("%s\n", all_passed ? "self-check passed" : "self-check FAILED");
  }
  return all_passed ? 0 : 1;
}

}  // namespace

void add_selfcheck_command(CLI::App& app, const GlobalOptions& global, Run& run) {
  CLI::App* cmd = app.add_subcommand(
      "selfcheck", "Compute and render on the chosen device and report what was verified");
  auto calibration = std::make_shared<std::string>(default_calibration());
  cmd->add_option("--calibration", *calibration, "depth camera calibration.json to render through")
      ->capture_default_str();
  cmd->callback([&global, &run, calibration] {
    run = [&global, calibration] { return run_selfcheck(global, *calibration); };
  });
}

}  // namespace vkloco::cli
