// vkloco-soak: a long run of tracking and SLAM (issue 12, item 6). A short synthetic
// sequence (e.g. `vkloco synth --scenario bobbin-handheld`) is played forwards and
// backwards, again and again, for --frames frames: each frame through the tracker, as
// `vkloco track` runs it, and through the CPU SLAM, as `vkloco slam` runs it. Every
// --sample-every frames it samples resident memory (VmRSS, VmHWM), GPU memory (the
// driver's VK_EXT_memory_budget usage) and the median per-frame times of the window;
// after the run it writes OUT/samples.csv and OUT/summary.json and exits 1 when resident
// or GPU memory grew by more than --max-growth-percent after the warm-up.
//
// The SLAM localizes in a map it built of the sequence's frames first (mapping, then a
// bundle adjustment), read-only: a map-localize or mapping run over the same frames again
// and again would add keyframes to a temporary layer or to the map, memory that grows by
// design, and hide a leak in it. A robot's long run is a localization in a prior map.
//
// With --validation the Khronos validation layer is on (with its object lifetime
// tracking, on by default in the layer): any message it reports, during the run or as the
// device is destroyed (a Vulkan object never destroyed), makes the exit status 1.
#include <CLI/CLI.hpp>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "../vkloco/progress.hpp"
#include "vkloco/error.hpp"
#include "vkloco/files/files.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/gpu/driver_memory.hpp"
#include "vkloco/gpu/memory_usage.hpp"
#include "vkloco/io/sequence.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/reliability/process_memory.hpp"
#include "vkloco/reliability/soak_report.hpp"
#include "vkloco/slam/slam.hpp"
#include "vkloco/slam_input/slam_input.hpp"
#include "vkloco/track/tracker.hpp"

namespace {

namespace fs = std::filesystem;
using namespace vkloco;
using Clock = std::chrono::steady_clock;

// The SLAM frames' poses the soak keeps (slam::SlamOptions::trajectory_frames): every
// frame's would grow by 280 bytes a frame (8 MB over 30,000 frames, 2.5 % of the RSS).
constexpr std::size_t kTrajectoryFrames = 300;

struct Options {
  std::string sequence;
  std::string model;
  int frames = 30000;
  int sequence_frames = 100;
  int sample_every = 500;
  int warmup_frames = -1;  // -1: a tenth of the frames
  double max_growth_percent = 1.0;
  bool validation = false;
  std::string out;
};

// Counts the validation layer's messages that engine/gpu logs ("validation: ..."),
// including those of the device's destruction, after which the context's own list is gone.
class ValidationCounter : public spdlog::sinks::base_sink<std::mutex> {
 public:
  int count() const { return count_; }

 protected:
  void sink_it_(const spdlog::details::log_msg& message) override {
    const std::string_view text(message.payload.data(), message.payload.size());
    if (text.rfind("validation", 0) == 0) ++count_;
  }
  void flush_() override {}

 private:
  std::atomic<int> count_ = 0;
};

// The frame of pass position `f` when the sequence's `n` frames are played forwards then
// backwards without repeating the ends: 0 1 .. n-1 n-2 .. 1 0 1 ..; the motion never jumps.
std::size_t ping_pong(int f, std::size_t n) {
  if (n == 1) return 0;
  const std::size_t period = 2 * (n - 1);
  const std::size_t k = std::size_t(f) % period;
  return k < n ? k : period - k;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(values.size() / 2), values.end());
  return values[values.size() / 2];
}

double ms_since(Clock::time_point start) { return std::chrono::duration<double, std::milli>(Clock::now() - start).count(); }

Eigen::Isometry3d groundtruth_pose(const io::Sequence& sequence, const std::string& name, double timestamp_s) {
  for (const io::StampedObjectPose& p : sequence.objects) {
    if (p.name == name && std::abs(p.timestamp_s - timestamp_s) < 1e-6) return p.c_T_o;
  }
  throw Error((sequence.folder / "objects.txt").string() + ": no pose of '" + name + "' at " +
              std::to_string(timestamp_s) + " s; the model file's name must name the object");
}

// The first `count` frames of the sequence (0: all), read and made once, as `vkloco track`
// and `vkloco slam` read and make each frame: the tracker's depth image and the SLAM's
// RgbdFrame (the colour PNG decoded, the depth rectified into the colour pinhole). They are
// held in memory, so that the soak's frames cost what tracking and SLAM cost, not PNG
// decoding and rectification (100-140 ms a frame here, three times the tracker's).
// Frames are stamped by the soak's own clock (the sequence's frame period), so that time
// runs forwards over every pass.
class SoakFrames {
 public:
  SoakFrames(const std::string& folder, std::size_t count)
      : sequence_(io::read_sequence(folder)),
        input_((slam_input::require_color(sequence_), slam_input::SlamInput::create(sequence_.calibration))) {
    const std::vector<io::FramePair> pairs = slam_input::slam_frames(sequence_, count).pairs;
    if (pairs.size() < 2) throw Error(folder + ": the soak needs at least 2 depth frames with a colour frame");
    const auto rgb_time_s = [&](const io::FramePair& p) { return sequence_.rgb[*p.rgb].timestamp_s; };
    period_s_ = (rgb_time_s(pairs.back()) - rgb_time_s(pairs.front())) / double(pairs.size() - 1);
    for (const io::FramePair& p : pairs) {
      Frame& frame = frames_.emplace_back();
      frame.depth_time_s = sequence_.depth[p.depth].timestamp_s;
      frame.depth = io::read_depth(sequence_, p.depth);
      frame.slam = input_.make_frame(frame.depth_time_s, frame.depth, rgb_time_s(p), io::read_rgb(sequence_, *p.rgb));
    }
  }

  const io::Sequence& sequence() const { return sequence_; }
  const slam_input::SlamInput& input() const { return input_; }
  std::size_t size() const { return frames_.size(); }
  double depth_time_s(std::size_t i) const { return frames_[i].depth_time_s; }
  const io::DepthImage& depth(std::size_t i) const { return frames_[i].depth; }

  // Frame `i` as the SLAM reads it, at soak frame `f`'s time (its images shared, not copied).
  slam::RgbdFrame slam_frame(std::size_t i, int f) const {
    slam::RgbdFrame frame = frames_[i].slam;
    frame.timestamp_s = double(f) * period_s_;
    return frame;
  }

 private:
  struct Frame {
    double depth_time_s = 0.0;
    io::DepthImage depth;
    slam::RgbdFrame slam;
  };
  io::Sequence sequence_;
  slam_input::SlamInput input_;
  std::vector<Frame> frames_;
  double period_s_ = 0.0;
};

// The prior map: the sequence's frames once, forwards, in mapping mode, then a bundle
// adjustment of it.
slam::Map build_map(const SoakFrames& frames) {
  slam::Slam mapping = slam::Slam::create(frames.input().camera(), {.mode = slam::Mode::mapping});
  for (std::size_t i = 0; i < frames.size(); ++i) mapping.track(frames.slam_frame(i, int(i)));
  mapping.optimize();
  return mapping.map();
}

struct Tracked {
  track::Tracker tracker;
  track::ObjectId object = 0;
  std::string name;
};

Tracked make_tracker(const gpu::Context& context, const SoakFrames& frames, const std::string& model) {
  const camera::Intrinsics& depth_camera = frames.sequence().calibration.depth;
  Tracked t{.tracker = track::Tracker::create(context, depth_camera), .object = 0,
            .name = fs::path(model).stem().string()};
  t.object = t.tracker.add_object(track::tracked_mesh(mesh::load_model(model), depth_camera), t.name);
  t.tracker.initialize(t.object, groundtruth_pose(frames.sequence(), t.name, frames.depth_time_s(0)));
  return t;
}

struct Window {
  std::vector<double> track_ms, slam_ms;
  int track_lost = 0, slam_lost = 0;
};

reliability::SoakSample take_sample(int frame, Window& window, const gpu::Context& context) {
  const reliability::ProcessMemory memory = reliability::read_process_memory();
  const gpu::DeviceMemoryUsage gpu_memory = gpu::device_memory_usage(context);
  reliability::SoakSample sample{.frame = frame, .rss_kib = memory.rss_kib, .hwm_kib = memory.hwm_kib,
                                 .gpu_engine_bytes = gpu_memory.engine_bytes,
                                 .gpu_driver_bytes = gpu_memory.driver_used_bytes,
                                 .track_ms_median = median(window.track_ms),
                                 .slam_ms_median = median(window.slam_ms), .track_lost_frames = window.track_lost,
                                 .slam_lost_frames = window.slam_lost};
  window = Window{};
  return sample;
}

struct SoakRun {
  std::vector<reliability::SoakSample> samples;
  std::string device;
  std::size_t sequence_frames = 0;
  std::size_t map_keyframes = 0;
  int reinitializations = 0;  // frames the object was lost, then started again from its ground truth
  double seconds = 0.0;
};

// Everything GPU lives in here, so that the device is destroyed (and the validation layer
// reports what was not) before the caller counts the layer's messages.
SoakRun run_soak(const Options& o) {
  SoakFrames frames(o.sequence, std::size_t(o.sequence_frames));
  const gpu::Context context = gpu::Context::create({.validation = o.validation ? std::optional(true) : std::nullopt});
  Tracked tracked = make_tracker(context, frames, o.model);
  slam::Map map = build_map(frames);
  SoakRun run{.samples = {}, .device = context.device().name, .sequence_frames = frames.size(),
              .map_keyframes = map.keyframes.size()};
  // As a robot's localization runs for hours: the soak never asks for the trajectory.
  slam::Slam slam = slam::Slam::create(frames.input().camera(),
                                       {.mode = slam::Mode::localization, .trajectory_frames = kTrajectoryFrames},
                                       std::move(map));
  const double depth_scale = frames.sequence().calibration.depth_scale;
  Window window;
  run.samples.push_back(take_sample(0, window, context));
  const cli::Progress progress("soak", o.frames);
  const Clock::time_point start = Clock::now();
  for (int f = 0; f < o.frames; ++f) {
    const std::size_t i = ping_pong(f, frames.size());
    const io::DepthImage& depth = frames.depth(i);
    const Clock::time_point track_start = Clock::now();
    tracked.tracker.track(depth.pixels, depth_scale);
    window.track_ms.push_back(ms_since(track_start));
    if (tracked.tracker.estimate(tracked.object).state == track::TrackingState::lost) {
      ++window.track_lost;
      ++run.reinitializations;
      const std::size_t next = ping_pong(f + 1, frames.size());
      tracked.tracker.initialize(tracked.object, groundtruth_pose(frames.sequence(), tracked.name, frames.depth_time_s(next)));
    }
    const Clock::time_point slam_start = Clock::now();
    const slam::TrackResult result = slam.track(frames.slam_frame(i, f));
    window.slam_ms.push_back(ms_since(slam_start));
    if (result.state == slam::TrackingState::lost) ++window.slam_lost;
    if ((f + 1) % o.sample_every == 0 || f + 1 == o.frames) run.samples.push_back(take_sample(f + 1, window, context));
    progress.frame_done(f + 1, ms_since(start) / 1000.0);
  }
  run.seconds = ms_since(start) / 1000.0;
  return run;
}

void check_options(Options& o) {
  if (o.frames < 2) throw Error("--frames must be >= 2, got " + std::to_string(o.frames));
  if (o.sequence_frames < 0) throw Error("--sequence-frames must be >= 0, got " + std::to_string(o.sequence_frames));
  if (o.sample_every < 1) throw Error("--sample-every must be >= 1, got " + std::to_string(o.sample_every));
  if (o.warmup_frames < 0) o.warmup_frames = o.frames / 10;
  if (o.warmup_frames >= o.frames) {
    throw Error("--warmup must be below --frames (" + std::to_string(o.frames) + "), got " + std::to_string(o.warmup_frames));
  }
  if (!(o.max_growth_percent >= 0.0)) throw Error("--max-growth-percent must be >= 0");
  std::error_code error;
  fs::create_directories(o.out, error);
  if (error) throw Error(o.out + ": cannot create the output folder: " + error.message());
}

nlohmann::json summary_json(const Options& o, const SoakRun& run, const reliability::SoakSummary& summary,
                            int validation_messages, bool passed) {
  nlohmann::json j = reliability::soak_summary_json(summary);
  j["sequence"] = o.sequence;
  j["sequence_frames"] = run.sequence_frames;
  j["map_keyframes"] = run.map_keyframes;
  j["slam_mode"] = "localization";
  j["device"] = run.device;
  j["frames"] = o.frames;
  j["sample_every"] = o.sample_every;
  j["seconds"] = run.seconds;
  j["reinitializations"] = run.reinitializations;
  j["gpu_memory"] = "gpu_engine_bytes: the engine's live Buffer and Image allocations; gpu_driver_bytes: "
                    "VK_EXT_memory_budget's heapUsage summed over the heaps (null: the device lacks it)";
  j["max_growth_percent"] = o.max_growth_percent;
  j["validation"] = o.validation;
  j["validation_messages"] = o.validation ? nlohmann::json(validation_messages) : nlohmann::json(nullptr);
  j["passed"] = passed;
  return j;
}

int run(Options o, const std::shared_ptr<ValidationCounter>& validation) {
  check_options(o);
  const SoakRun run = run_soak(o);
  const reliability::SoakSummary summary = reliability::summarize_soak(run.samples, o.warmup_frames);
  const bool memory_flat = summary.rss_growth_percent <= o.max_growth_percent &&
                           summary.gpu_engine_growth_percent <= o.max_growth_percent &&
                           summary.gpu_driver_growth_percent.value_or(0.0) <= o.max_growth_percent;
  const bool passed = memory_flat && validation->count() == 0;
  const fs::path out(o.out);
  files::write_file_atomically(out / "samples.csv", reliability::soak_samples_csv(run.samples));
  files::write_file_atomically(out / "summary.json",
                               summary_json(o, run, summary, validation->count(), passed).dump(2) + "\n");
  const auto mib = [](std::uint64_t kib) { return double(kib) / 1024.0; };
  const std::string driver =
      summary.gpu_driver_growth_percent
          ? ", the driver's " + std::to_string(*summary.gpu_driver_growth_percent) + " %"
          : "";
  std::printf("soak %d frames (%zu-frame sequence, forwards and backwards) on %s in %.0f s: RSS %.1f -> %.1f MiB "
              "after %d frames of warm-up (%+.2f %%, peak %+.2f %%), GPU memory %.1f -> %.1f MiB (%+.2f %%%s), "
              "track %.2f -> %.2f ms (x%.3f), slam %.2f -> %.2f ms (x%.3f), %d re-initializations%s: %s\n",
              o.frames, run.sequence_frames, run.device.c_str(), run.seconds, mib(summary.baseline.rss_kib),
              mib(summary.last.rss_kib), o.warmup_frames, summary.rss_growth_percent, summary.rss_peak_growth_percent,
              mib(summary.baseline.gpu_engine_bytes / 1024), mib(summary.last.gpu_engine_bytes / 1024),
              summary.gpu_engine_growth_percent, driver.c_str(), summary.baseline.track_ms_median, summary.last.track_ms_median, summary.track_ms_ratio,
              summary.baseline.slam_ms_median, summary.last.slam_ms_median, summary.slam_ms_ratio,
              run.reinitializations,
              o.validation ? (", " + std::to_string(validation->count()) + " validation messages").c_str() : "",
              passed ? "passed" : "FAILED");
  return passed ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  vkloco::gpu::keep_driver_memory_mapped();
  CLI::App app{"vkloco-soak: tracking and SLAM over a looping sequence; resident and GPU memory must stay flat"};
  Options o;
  app.add_option("--sequence", o.sequence, "sequence folder with colour and objects.txt (vkloco synth)")->required();
  app.add_option("--model", o.model, "the tracked object's model; its file's stem names it in objects.txt")->required();
  app.add_option("--frames", o.frames, "frames to run, the sequence played forwards and backwards")->capture_default_str();
  app.add_option("--sequence-frames", o.sequence_frames,
                 "use the sequence's first N frames (0: all), held in memory (about 1.7 MB each)")
      ->capture_default_str();
  app.add_option("--sample-every", o.sample_every, "frames per sample (memory, median times)")->capture_default_str();
  app.add_option("--warmup", o.warmup_frames, "frames before the baseline sample (default: a tenth of --frames)");
  app.add_option("--max-growth-percent", o.max_growth_percent,
                 "exit 1 when RSS or GPU memory grew by more than this after the warm-up")
      ->capture_default_str();
  app.add_flag("--validation", o.validation,
               "Khronos validation layer on (object lifetimes included): any message it reports fails the run");
  app.add_option("--out", o.out, "output folder: samples.csv, summary.json")->required();
  CLI11_PARSE(app, argc, argv);
  auto validation = std::make_shared<ValidationCounter>();
  auto logger = spdlog::stderr_color_mt("vkloco-soak");
  logger->sinks().push_back(validation);
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%^%l%$] %v");
  spdlog::set_level(spdlog::level::warn);
  try {
    return run(o, validation);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
