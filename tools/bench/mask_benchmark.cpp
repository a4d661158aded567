// vkloco-bench-mask: wall-clock time of the SLAM input's masking and rectification
// (DESIGN.md, tracker step 7) on the CPU references (engine/mask) and on the GPU kernels
// that replace them in the tools, side by side in one run: the Azure Kinect's WFOV
// 512 x 512 depth (assets/calibrations) with an object covering about a quarter of it,
// masked with the tools' default margin of 8 px, rectified into the 640 x 360 pinhole of
// the 1280 x 720 colour camera, and the colour resampled into it. Each GPU iteration
// uploads, submits, waits and downloads, as the tools do per frame. The device is
// VKLOCO_DEVICE's (lavapipe on a machine without a GPU), whose timestamps can be wrong
// (shared/reference/lavapipe.md, pitfall 6), so the wall clock is the measure.
#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "vkloco/camera/calibration.hpp"
#include "vkloco/camera/ray_table.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/gpu/driver_memory.hpp"
#include "vkloco/mask/gpu_color_undistortion.hpp"
#include "vkloco/mask/gpu_depth_rectifier.hpp"
#include "vkloco/mask/gpu_object_mask.hpp"
#include "vkloco/mask/object_mask.hpp"
#include "vkloco/mask/rectify_depth.hpp"
#include "vkloco/mask/undistort_color.hpp"

namespace vkloco {
namespace {

constexpr int kMarginPx = 8;  // ObjectMaskerOptions::margin_px, `vkloco slam --mask-margin-px`
constexpr int kPinholeWidth = 640;
constexpr int kPinholeHeight = 360;

struct Frame {
  std::vector<std::uint32_t> ids;
  std::vector<float> depth_m;
  io::ColorImage rgb;
};

struct Setup {
  gpu::Context context;
  camera::Calibration calibration;
  camera::RayTable rays;
  mask::ColorUndistortion undistortion;
  std::vector<Frame> frames;  // kFrameNames
};

// A clean frame, and one whose noise and scattered missing pixels make the hole fill run
// tens of passes (65 here, the reference's loop as well as the GPU's).
constexpr const char* kFrameNames[] = {"wall", "noisy"};

// A wall at 1.2 m, an object (id 1) a disc of radius 140 px at 0.9 m in front of it,
// random colour; noisy: 1 cm of depth noise and 2 % of the pixels missing.
Frame make_frame(const camera::Calibration& calibration, bool noisy) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> noise(-0.01f, 0.01f);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int w = calibration.depth.width;
  const int h = calibration.depth.height;
  Frame frame;
  frame.ids.assign(std::size_t(w) * std::size_t(h), 0u);
  frame.depth_m.assign(frame.ids.size(), 0.0f);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = std::size_t(v) * std::size_t(w) + std::size_t(u);
      const bool object = (u - 300) * (u - 300) + (v - 280) * (v - 280) <= 140 * 140;
      frame.ids[i] = object ? 1u : 0u;
      const float depth_m = (object ? 0.9f : 1.2f) + (noisy ? noise(rng) : 0.0f);
      frame.depth_m[i] = noisy && unit(rng) < 0.02 ? 0.0f : depth_m;
    }
  }
  const camera::Intrinsics& color = *calibration.color;
  std::uniform_int_distribution<int> byte(0, 255);
  frame.rgb = {color.width, color.height, 3,
               std::vector<std::uint8_t>(std::size_t(color.width) * std::size_t(color.height) * 3)};
  for (std::uint8_t& b : frame.rgb.pixels) b = std::uint8_t(byte(rng));
  return frame;
}

const Setup& setup() {
  static const Setup instance = [] {
    const camera::Calibration calibration =
        camera::read_calibration(VKLOCO_ASSETS_DIR "/calibrations/azure_kinect_wfov_2x2binned.json");
    const camera::Intrinsics pinhole = mask::undistorted_pinhole(*calibration.color, kPinholeWidth, kPinholeHeight);
    return Setup{gpu::Context::create(), calibration, camera::RayTable(calibration.depth),
                 mask::ColorUndistortion(*calibration.color, pinhole),
                 {make_frame(calibration, false), make_frame(calibration, true)}};
  }();
  return instance;
}

const std::uint32_t kObjectId = 1;
const std::span<const std::uint32_t> kOnlyIds(&kObjectId, 1);

void cpu_mask(benchmark::State& state) {
  const Setup& s = setup();
  const Frame& frame = s.frames[std::size_t(state.range(0))];
  for (auto _ : state) {
    std::vector<float> depth_m = frame.depth_m;
    const mask::Mask m = mask::object_mask(frame.ids, s.calibration.depth.width, s.calibration.depth.height,
                                           kMarginPx, kOnlyIds);
    mask::apply_mask(std::span<float>(depth_m), m);
    benchmark::DoNotOptimize(depth_m.data());
  }
}

void gpu_mask(benchmark::State& state) {
  const Setup& s = setup();
  const Frame& frame = s.frames[std::size_t(state.range(0))];
  mask::GpuObjectMask gpu =
      mask::GpuObjectMask::create(s.context, s.calibration.depth.width, s.calibration.depth.height);
  for (auto _ : state) {
    std::vector<float> depth_m = frame.depth_m;
    const mask::Mask m = gpu.apply(frame.ids, kMarginPx, kOnlyIds, depth_m);
    benchmark::DoNotOptimize(m.pixels.data());
  }
}

void cpu_rectify(benchmark::State& state) {
  const Setup& s = setup();
  const Frame& frame = s.frames[std::size_t(state.range(0))];
  for (auto _ : state) {
    const mask::RectifiedDepth r = mask::rectify_depth_to_color(
        frame.depth_m, s.rays, *s.calibration.color, *s.calibration.color_T_depth, kPinholeWidth, kPinholeHeight);
    benchmark::DoNotOptimize(r.depth_m.data());
  }
}

void gpu_rectify(benchmark::State& state) {
  const Setup& s = setup();
  const Frame& frame = s.frames[std::size_t(state.range(0))];
  mask::GpuDepthRectifier gpu = mask::GpuDepthRectifier::create(
      s.context, s.rays, *s.calibration.color, *s.calibration.color_T_depth, kPinholeWidth, kPinholeHeight);
  for (auto _ : state) {
    const mask::RectifiedDepth r = gpu.rectify(frame.depth_m);
    benchmark::DoNotOptimize(r.depth_m.data());
  }
  state.counters["fill_passes"] = gpu.last_fill_passes();
}

void cpu_undistort(benchmark::State& state) {
  const Setup& s = setup();
  const Frame& frame = s.frames[std::size_t(state.range(0))];
  for (auto _ : state) {
    const io::ColorImage out = s.undistortion.apply(frame.rgb);
    benchmark::DoNotOptimize(out.pixels.data());
  }
}

void gpu_undistort(benchmark::State& state) {
  const Setup& s = setup();
  const Frame& frame = s.frames[std::size_t(state.range(0))];
  mask::GpuColorUndistortion gpu = mask::GpuColorUndistortion::create(s.context, s.undistortion);
  for (auto _ : state) {
    const io::ColorImage out = gpu.apply(frame.rgb);
    benchmark::DoNotOptimize(out.pixels.data());
  }
}

// The three steps in sequence, as the tools run them per frame.
void cpu_all(benchmark::State& state) {
  const Setup& s = setup();
  const Frame& frame = s.frames[std::size_t(state.range(0))];
  for (auto _ : state) {
    std::vector<float> depth_m = frame.depth_m;
    mask::apply_mask(std::span<float>(depth_m),
                     mask::object_mask(frame.ids, s.calibration.depth.width, s.calibration.depth.height,
                                       kMarginPx, kOnlyIds));
    const mask::RectifiedDepth r = mask::rectify_depth_to_color(
        depth_m, s.rays, *s.calibration.color, *s.calibration.color_T_depth, kPinholeWidth, kPinholeHeight);
    const io::ColorImage out = s.undistortion.apply(frame.rgb);
    benchmark::DoNotOptimize(r.depth_m.data());
    benchmark::DoNotOptimize(out.pixels.data());
  }
}

void gpu_all(benchmark::State& state) {
  const Setup& s = setup();
  const Frame& frame = s.frames[std::size_t(state.range(0))];
  mask::GpuObjectMask masker =
      mask::GpuObjectMask::create(s.context, s.calibration.depth.width, s.calibration.depth.height);
  mask::GpuDepthRectifier rectifier = mask::GpuDepthRectifier::create(
      s.context, s.rays, *s.calibration.color, *s.calibration.color_T_depth, kPinholeWidth, kPinholeHeight);
  mask::GpuColorUndistortion undistortion = mask::GpuColorUndistortion::create(s.context, s.undistortion);
  for (auto _ : state) {
    std::vector<float> depth_m = frame.depth_m;
    masker.apply(frame.ids, kMarginPx, kOnlyIds, depth_m);
    const mask::RectifiedDepth r = rectifier.rectify(depth_m);
    const io::ColorImage out = undistortion.apply(frame.rgb);
    benchmark::DoNotOptimize(r.depth_m.data());
    benchmark::DoNotOptimize(out.pixels.data());
  }
}

}  // namespace
}  // namespace vkloco

int main(int argc, char** argv) {
  vkloco::gpu::keep_driver_memory_mapped();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("device", vkloco::setup().context.device().name);
  const auto add = [](const std::string& name, void (*run)(benchmark::State&)) {
    for (const int frame : {0, 1}) {
      benchmark::RegisterBenchmark((name + "/" + vkloco::kFrameNames[frame]).c_str(), run)
          ->Arg(frame)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->MinTime(1.0);
    }
  };
  add("mask/cpu", vkloco::cpu_mask);
  add("mask/gpu", vkloco::gpu_mask);
  add("rectify/cpu", vkloco::cpu_rectify);
  add("rectify/gpu", vkloco::gpu_rectify);
  add("undistort/cpu", vkloco::cpu_undistort);
  add("undistort/gpu", vkloco::gpu_undistort);
  add("all/cpu", vkloco::cpu_all);
  add("all/gpu", vkloco::gpu_all);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
