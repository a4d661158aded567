// vkloco-bench-mask-reuse: the mask S at the tracked objects' final poses (DESIGN.md,
// tracker step 7) from the tracker's own id render (Tracker::rendered_ids, dilated by the
// margin plus mask::RenderReuse's bound on the silhouette's motion) against a second
// render at the final poses (render::DepthRenderer, as tools/slam_input's ObjectMasker
// does, dilated by the margin), side by side in one run, on frames of the synthetic
// Azure Kinect (WFOV 2x2 binned, noisy) in which the bobbin is rolled:
//   scenario/<name>/<depth source>: over --frames frames of the scenario (depth rendered on
//     the GPU or ray-cast on the CPU), how often the tracker's render can be reused with
//     the default margin (counters: reused, not_drawn, too_far, the corners' motion and
//     the extra dilation, median and largest, the pixels the reused mask adds to the second render's, and
//     `uncovered`, pixels of the second render's mask that the reused one misses, which
//     must be 0);
//   time/both_paths/<dilation>: wall clock of each path's mask once the tracker has run a
//     frame (the reuse path: decision, ids, dilation; the other: render, download,
//     dilation), the two in turn, with the CPU dilation the tools use (mask::object_mask)
//     or the GPU one (GpuObjectMask); time/part/*: the decision, the tracker's ids and the
//     second render alone.
// Each GPU step waits for its results, as the tools' frames do. On lavapipe the wall
// clock is the measure (shared/reference/lavapipe.md, pitfall 6).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vkloco/camera/calibration.hpp"
#include "vkloco/camera/ray_table.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/gpu/driver_memory.hpp"
#include "vkloco/mask/gpu_object_mask.hpp"
#include "vkloco/mask/object_mask.hpp"
#include "vkloco/mask/render_reuse.hpp"
#include "vkloco/render/depth_renderer.hpp"
#include "vkloco/sensor/scenario.hpp"
#include "vkloco/sensor/synthetic_kinect.hpp"
#include "vkloco/track/tracker.hpp"

namespace vkloco {
namespace {

constexpr int kMarginPx = 8;  // ObjectMaskerOptions::margin_px, `vkloco slam --mask-margin-px`
constexpr double kFrameRateHz = 30.0;
constexpr const char* kObject = "bobbin";  // the object being rolled, tracked and masked
int frames_option = 150;

camera::Calibration calibration() {
  return camera::read_calibration(VKLOCO_ASSETS_DIR "/calibrations/azure_kinect_wfov_2x2binned.json");
}

const gpu::Context& context() {
  static const gpu::Context instance = gpu::Context::create();
  return instance;
}

// A scenario's frames through the tracker, with both ways to the mask set up.
class Run {
 public:
  explicit Run(const std::string& scenario_name, sensor::DepthSource depth_source = sensor::DepthSource::gpu_render)
      : calibration_(calibration()),
        scenario_(sensor::make_scenario(scenario_name, VKLOCO_ASSETS_DIR "/models")),
        kinect_(sensor::SyntheticKinect::create(context(), calibration_,
                                                {.depth_source = depth_source, .color = false})),
        tracker_(track::Tracker::create(context(), calibration_.depth)),
        renderer_(render::DepthRenderer::create(context(), calibration_.depth, camera::RayTable(calibration_.depth),
                                                {.near_m = track::TrackerOptions{}.sensor_min_m,
                                                 .far_m = track::TrackerOptions{}.sensor_max_m})),
        reuse_(mask::RenderReuse::create(calibration_.depth,
                                         {.margin_px = kMarginPx,
                                          .near_m = track::TrackerOptions{}.sensor_min_m,
                                          .far_m = track::TrackerOptions{}.sensor_max_m})) {
    for (const sensor::ScenarioModel& m : scenario_.models) handles_.push_back(kinect_.add_model(m.model, m.original));
    for (const sensor::ScenarioModel& m : scenario_.models) {
      if (m.name != kObject) continue;
      // As `vkloco track` loads it: the file's surface, subdivided for the lens from 0.5 m.
      const mesh::Mesh tracked = track::tracked_mesh(m.original, calibration_.depth, 0.5);
      object_ = tracker_.add_object(tracked, m.name);
      renderer_.add_mesh(tracked.positions, tracked.indices);
      model_ = reuse_.add_model(tracked.positions, tracked.indices);
    }
  }

  int width() const { return calibration_.depth.width; }
  int height() const { return calibration_.depth.height; }
  const track::Tracker& tracker() const { return tracker_; }

  // Captures frame `index` and tracks it (from the ground truth on the first).
  void track_frame(int index) {
    const sensor::ScenarioPoses poses = scenario_.poses_at(index / kFrameRateHz);
    std::vector<sensor::Placement> scene;
    for (std::size_t m = 0; m < scenario_.models.size(); ++m) {
      scene.push_back({.model = handles_[m], .w_T_o = poses.w_T_o[m], .name = scenario_.models[m].name});
    }
    const sensor::SensorFrame frame = kinect_.capture(std::uint64_t(index), poses.w_T_c, scene);
    if (index == 0) {
      for (const sensor::ObjectTruth& o : frame.objects) {
        if (o.name == kObject) tracker_.initialize(object_, o.c_T_o);
      }
    }
    tracker_.track(frame.depth.pixels, calibration_.depth_scale);
  }

  mask::ReuseDecision decide() const {
    const std::vector<mask::ObjectMotion> objects{{.model = model_,
                                                   .rendered_c_T_o = tracker_.rendered_pose(object_),
                                                   .final_c_T_o = tracker_.estimate(object_).c_T_o}};
    return reuse_.decide(objects);
  }
  // The second render's ids, at the final pose.
  std::vector<std::uint32_t> second_render() const {
    const std::vector<render::MeshInstance> instances{
        {.mesh = 0, .c_T_o = tracker_.estimate(object_).c_T_o, .object_id = object_ + 1}};
    return renderer_.render(instances).object_id;
  }

 private:
  camera::Calibration calibration_;
  sensor::Scenario scenario_;
  sensor::SyntheticKinect kinect_;
  std::vector<std::uint32_t> handles_;
  track::Tracker tracker_;
  track::ObjectId object_ = 0;
  render::DepthRenderer renderer_;
  mask::RenderReuse reuse_;
  std::uint32_t model_ = 0;
};

int count(const mask::Mask& m) { return int(std::count(m.pixels.begin(), m.pixels.end(), std::uint8_t(1))); }

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void scenario(benchmark::State& state, const std::string& name, sensor::DepthSource depth_source) {
  for (auto _ : state) {
    Run run(name, depth_source);
    int reused = 0, not_drawn = 0, too_far = 0, uncovered = 0;
    std::vector<double> corners_px, extra_px, added_px;
    for (int f = 0; f < frames_option; ++f) {
      run.track_frame(f);
      const mask::ReuseDecision d = run.decide();
      const mask::Mask second = mask::object_mask(run.second_render(), run.width(), run.height(), kMarginPx);
      if (d.objects[0].drawn) corners_px.push_back(d.objects[0].max_corner_px);
      if (!d.reuse) {
        (d.objects[0].drawn ? too_far : not_drawn) += 1;
        continue;
      }
      ++reused;
      extra_px.push_back(d.extra_px);
      const mask::Mask m = mask::object_mask(run.tracker().rendered_ids(), run.width(), run.height(), d.dilation_px);
      for (std::size_t i = 0; i < m.pixels.size(); ++i) uncovered += (second.pixels[i] != 0 && m.pixels[i] == 0) ? 1 : 0;
      added_px.push_back(count(m) - count(second));
    }
    state.counters["frames"] = frames_option;
    state.counters["reused"] = reused;
    state.counters["not_drawn"] = not_drawn;
    state.counters["too_far"] = too_far;
    state.counters["corners_px_median"] = median(corners_px);
    state.counters["corners_px_max"] = corners_px.empty() ? 0.0 : *std::max_element(corners_px.begin(), corners_px.end());
    state.counters["extra_px_median"] = median(extra_px);
    state.counters["extra_px_max"] = extra_px.empty() ? 0.0 : *std::max_element(extra_px.begin(), extra_px.end());
    state.counters["added_px_median"] = median(added_px);
    state.counters["uncovered"] = uncovered;
  }
}

// The tracker after frame 60 of the insertion (2 s: the bobbin rolling towards the slot).
Run& timed_run() {
  static Run* run = [] {
    auto* r = new Run("bobbin-insertion");
    for (int f = 0; f <= 60; ++f) r->track_frame(f);
    return r;
  }();
  return *run;
}

enum class Dilation { cpu, gpu };

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// Both paths in turn, so that the load of a shared machine weighs on both alike; the
// counters are each path's median.
void both_paths(benchmark::State& state, Dilation dilation) {
  Run& run = timed_run();
  std::optional<mask::GpuObjectMask> gpu;
  if (dilation == Dilation::gpu) gpu.emplace(mask::GpuObjectMask::create(context(), run.width(), run.height()));
  const auto dilate = [&](const std::vector<std::uint32_t>& ids, int margin_px) {
    return gpu ? gpu->compute(ids, margin_px) : mask::object_mask(ids, run.width(), run.height(), margin_px);
  };
  std::vector<double> reuse_ms, second_ms;
  int dilation_px = 0;
  for (auto _ : state) {
    auto start = std::chrono::steady_clock::now();
    const mask::ReuseDecision d = run.decide();
    if (!d.reuse) {
      state.SkipWithError("the tracker's render is not reusable in the timed frame");
      break;
    }
    const mask::Mask reused = dilate(run.tracker().rendered_ids(), d.dilation_px);
    reuse_ms.push_back(ms_since(start));
    dilation_px = d.dilation_px;
    start = std::chrono::steady_clock::now();
    const mask::Mask second = dilate(run.second_render(), kMarginPx);
    second_ms.push_back(ms_since(start));
    benchmark::DoNotOptimize(reused.pixels.data());
    benchmark::DoNotOptimize(second.pixels.data());
  }
  state.counters["reuse_ms"] = median(reuse_ms);
  state.counters["second_render_ms"] = median(second_ms);
  state.counters["reuse_dilation_px"] = dilation_px;
}

// The parts: the decision alone, the tracker's ids alone, the second render alone.
void decide_only(benchmark::State& state) {
  Run& run = timed_run();
  for (auto _ : state) benchmark::DoNotOptimize(run.decide().extra_px);
}
void tracker_ids_only(benchmark::State& state) {
  Run& run = timed_run();
  for (auto _ : state) benchmark::DoNotOptimize(run.tracker().rendered_ids().data());
}
void second_render_only(benchmark::State& state) {
  Run& run = timed_run();
  for (auto _ : state) benchmark::DoNotOptimize(run.second_render().data());
}

}  // namespace
}  // namespace vkloco

int main(int argc, char** argv) {
  vkloco::gpu::keep_driver_memory_mapped();
  // --frames N (before Google Benchmark's own flags): frames per scenario, default 150.
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--frames") {
      vkloco::frames_option = std::max(1, std::atoi(argv[i + 1]));
      for (int j = i; j + 2 <= argc; ++j) argv[j] = argv[j + 2];
      argc -= 2;
      break;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("device", vkloco::context().device().name);
  using vkloco::Dilation;
  const auto once = [](benchmark::internal::Benchmark* b) {
    b->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
  };
  const auto timed = [](benchmark::internal::Benchmark* b) {
    b->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0)->Repetitions(3)->ReportAggregatesOnly(true);
  };
  // Depth from the tracker's own renderer, and ray-cast from the models as in their files
  // (sensor::DepthSource): ICP corrects more on data it did not render itself.
  for (const char* name : {"bobbin-insertion", "bobbin-robot"}) {
    for (const auto& [source, label] : {std::pair{vkloco::sensor::DepthSource::gpu_render, "render"},
                                        std::pair{vkloco::sensor::DepthSource::ray_cast, "raycast"}}) {
      once(benchmark::RegisterBenchmark((std::string("scenario/") + name + "/" + label).c_str(),
                                        [name, source](benchmark::State& s) { vkloco::scenario(s, name, source); }));
    }
  }
  const auto alternating = [](benchmark::internal::Benchmark* b) {
    b->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(60);
  };
  alternating(benchmark::RegisterBenchmark("time/both_paths/cpu_dilation",
                                           [](benchmark::State& s) { vkloco::both_paths(s, Dilation::cpu); }));
  alternating(benchmark::RegisterBenchmark("time/both_paths/gpu_dilation",
                                           [](benchmark::State& s) { vkloco::both_paths(s, Dilation::gpu); }));
  timed(benchmark::RegisterBenchmark("time/part/decide", vkloco::decide_only));
  timed(benchmark::RegisterBenchmark("time/part/tracker_ids", vkloco::tracker_ids_only));
  timed(benchmark::RegisterBenchmark("time/part/second_render", vkloco::second_render_only));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
