// `vkloco-prof run`: the real per-frame pipeline (profiled_pipeline.hpp) on frames of a
// sequence or of a scenario of the synthetic Kinect, with the context profiling every
// submission. The regions are those the engine's stages name (CommandStream::
// begin_region): a new kernel shows up here without a change to this file.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

#include "../vkloco/assets.hpp"
#include "../vkloco/progress.hpp"
#include "prof_commands.hpp"
#include "profiled_input.hpp"
#include "profiled_pipeline.hpp"
#include "sweep_points.hpp"
#include "vkloco/camera/intrinsics.hpp"
#include "vkloco/error.hpp"
#include "vkloco/files/files.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/prof/report.hpp"
#include "vkloco/prof/sweep_summary.hpp"
#include "vkloco/prof/trace.hpp"

namespace vkloco::prof {
namespace {

using Clock = std::chrono::steady_clock;

double ms_between(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}

struct RunOptions {
  std::string sequence;
  std::string scenario;
  std::vector<std::string> models;  // --sequence: the tracked objects, named by file stem
  int frames = 30;
  int warmup = 3;
  std::string json, csv, trace, svg;
  std::string timing = "auto";
  bool overhead = false;
  std::string sweep;
  std::string calibration = cli::default_calibration();
  std::string models_dir = (cli::assets_dir() / "models").string();
  int mask_margin_px = 8;
  std::string submission = "per-step";
};

// The tracker as the options ask, on top of `base` (a sweep point's).
track::TrackerOptions tracker_options(const RunOptions& o, track::TrackerOptions base = {}) {
  base.submission = *track::frame_submission_from(o.submission);
  return base;
}

gpu::ProfileTiming parse_timing(const std::string& name, const gpu::DeviceInfo& device) {
  if (name == "auto") return gpu::default_profile_timing(device);
  if (name == "timestamps") return gpu::ProfileTiming::timestamps;
  if (name == "submissions") return gpu::ProfileTiming::submissions;
  if (name == "off") return gpu::ProfileTiming::off;
  throw Error("--timing must be auto, timestamps, submissions or off, got '" + name + "'");
}

// What the report must say about how its figures were taken.
std::vector<std::string> timing_notes(const gpu::DeviceInfo& device, gpu::ProfileTiming timing) {
  const std::vector<std::string> warnings = gpu::timing_warnings(device);
  switch (timing) {
    case gpu::ProfileTiming::off: return {"--timing off: frame wall times only, no regions"};
    case gpu::ProfileTiming::submissions: return warnings;
    case gpu::ProfileTiming::timestamps:
      if (warnings.empty()) return {};
      return {"--timing timestamps on " + device.name + ", a CPU device: its timestamps measure serialized work, "
              "so the regions' times add up to the waits instead of overlapping as on a GPU"};
  }
  return {};
}

// Profiling as `timing` says from now on (off: none); returns the timing in force.
gpu::ProfileTiming set_profiling(const gpu::Context& context, gpu::ProfileTiming timing) {
  if (timing != gpu::ProfileTiming::off) return context.start_profiling(timing);
  context.stop_profiling();
  return timing;
}

ProfiledInput read_input(const gpu::Context& context, const RunOptions& o) {
  if (o.sequence.empty() == o.scenario.empty()) throw Error("give one of --sequence DIR or --scenario NAME");
  if (o.frames < 1 || o.warmup < 0) throw Error("--frames must be >= 1 and --warmup >= 0");
  const int total = o.warmup + o.frames;
  return o.scenario.empty() ? sequence_input(o.sequence, o.models, total)
                            : scenario_input(context, o.scenario, o.models_dir, camera::read_calibration(o.calibration),
                                             total);
}

// Runs --warmup and --frames frames through `pipeline`, profiled from `profile_start` on;
// the profiled ones' records.
std::vector<FrameRecord> profile_frames(const gpu::Context& context, ProfiledPipeline& pipeline, const RunOptions& o,
                                        gpu::ProfileTiming timing, Clock::time_point profile_start,
                                        const std::string& label) {
  std::vector<FrameRecord> frames;
  const int total = o.warmup + o.frames;
  const cli::Progress progress(label, total);
  for (int f = 0; f < total; ++f) {
    if (f == o.warmup) context.take_profile();
    const auto frame_start = Clock::now();
    pipeline.run_frame(std::size_t(f));
    const auto frame_end = Clock::now();
    if (f >= o.warmup) {
      frames.push_back({.begin_ms = ms_between(profile_start, frame_start), .wall_ms = ms_between(frame_start, frame_end),
                        .profile = context.take_profile()});
      frames.back().profile.timing = timing;
    }
    progress.frame_done(f + 1, ms_between(profile_start, Clock::now()) * 1e-3);
  }
  context.stop_profiling();
  return frames;
}

int run_profile(const gpu::Context& context, const RunOptions& o) {
  const gpu::ProfileTiming wanted = parse_timing(o.timing, context.device());
  const ProfiledInput in = read_input(context, o);
  // Before the stages are made: some record their commands once.
  const gpu::ProfileTiming timing = set_profiling(context, wanted);
  // The clock of the submissions' begin_ms (from start_profiling()), for the frames' too.
  const auto profile_start = Clock::now();
  std::vector<std::string> notes = timing_notes(context.device(), timing);
  ProfiledPipeline pipeline = ProfiledPipeline::create(context, in, tracker_options(o), o.mask_margin_px, notes);
  const std::vector<FrameRecord> frames = profile_frames(context, pipeline, o, timing, profile_start, "profile");
  const Report report = summarize(context.device().name, notes, o.warmup, frames);
  if (!o.json.empty()) files::write_file_atomically(o.json, to_json(report).dump(1) + "\n");
  if (!o.csv.empty()) files::write_file_atomically(o.csv, to_csv(report));
  if (!o.trace.empty()) files::write_file_atomically(o.trace, chrome_trace(report.device, frames).dump() + "\n");
  std::fputs(to_table(report).c_str(), stdout);
  return 0;
}

// The input of one sweep point: the run's own frames, its objects copied, or frames
// rendered again at another resolution.
ProfiledInput sweep_input(const gpu::Context& context, const RunOptions& o, const ProfiledInput& base,
                          const SweepPoint& point) {
  ProfiledInput in;
  if (point.width_px > 0) {
    camera::Calibration calibration = base.calibration;
    const int height = int(std::lround(double(point.width_px) * calibration.depth.height / calibration.depth.width));
    calibration.depth = camera::resized(calibration.depth, point.width_px, height);
    in = scenario_input(context, o.scenario, o.models_dir, calibration, o.warmup + o.frames);
  }
  const ProfiledInput& source = point.width_px > 0 ? in : base;
  if (point.subdivide_nearest_m) return with_subdivision(source, *point.subdivide_nearest_m);
  return with_object_copies(source, point.object_copies);
}

int run_sweep(const gpu::Context& context, const RunOptions& o) {
  const std::vector<SweepPoint> points = sweep_points(o.sweep);
  const gpu::ProfileTiming wanted = parse_timing(o.timing, context.device());
  const bool renders = std::any_of(points.begin(), points.end(), [](const SweepPoint& p) { return p.width_px > 0; });
  if (renders && o.scenario.empty()) throw Error("--sweep " + o.sweep + " renders its frames: it needs --scenario");
  const ProfiledInput base = read_input(context, o);
  std::vector<SweepRun> runs;
  std::vector<std::string> notes;
  for (const SweepPoint& point : points) {
    const ProfiledInput in = sweep_input(context, o, base, point);
    // A workgroup count is the context's: a context of its own.
    std::optional<gpu::Context> own_context;
    if (point.grid_workgroups > 0) {
      gpu::ContextOptions options = context.options();
      options.grid_workgroups = point.grid_workgroups;
      own_context = gpu::Context::create(options);
    }
    const gpu::Context& point_context = own_context ? *own_context : context;
    const gpu::ProfileTiming timing = set_profiling(point_context, wanted);
    const auto profile_start = Clock::now();
    notes = timing_notes(point_context.device(), timing);
    ProfiledPipeline pipeline =
        ProfiledPipeline::create(point_context, in, tracker_options(o, point.options), o.mask_margin_px, notes);
    char label[64];
    std::snprintf(label, sizeof label, "%s %zu", o.sweep.c_str(), runs.size() + 1);
    const std::vector<FrameRecord> frames = profile_frames(point_context, pipeline, o, timing, profile_start, label);
    const double value = point.subdivide_nearest_m ? double(in.objects.front().mesh.indices.size() / 3) : point.value;
    SweepRun run{.value = value, .report = summarize(context.device().name, notes, o.warmup, frames)};
    for (const TrackedObject& object : in.objects) run.object_names.push_back(object.name);
    runs.push_back(std::move(run));
  }
  const SweepSummary summary = summarize_sweep(o.sweep, runs);
  std::printf("device: %s\n", context.device().name.c_str());
  for (const std::string& note : notes) std::printf("note: %s\n", note.c_str());
  std::fputs(to_table(summary).c_str(), stdout);
  if (!o.json.empty()) files::write_file_atomically(o.json, to_json(summary, runs).dump(1) + "\n");
  if (!o.svg.empty()) files::write_file_atomically(o.svg, plot::svg_line_plot(to_plot(summary, context.device().name)));
  return 0;
}

// What profiling costs: three pipelines, made and run under profiling off, per submission
// and with timestamps, take turns on every frame, so that the machine's load, which moves
// frame times on lavapipe by tens of percent within a minute, hits all three alike; each
// timing's cost is the median of its per-frame differences from off.
int run_overhead(const gpu::Context& context, const RunOptions& o) {
  const ProfiledInput in = read_input(context, o);
  constexpr std::array kTimings{gpu::ProfileTiming::off, gpu::ProfileTiming::submissions, gpu::ProfileTiming::timestamps};
  std::vector<std::string> notes;
  std::vector<ProfiledPipeline> pipelines;
  for (gpu::ProfileTiming timing : kTimings) {
    set_profiling(context, timing);
    pipelines.push_back(ProfiledPipeline::create(context, in, tracker_options(o), o.mask_margin_px, notes));
  }
  std::array<std::vector<double>, kTimings.size()> wall_ms;
  const int total = o.warmup + o.frames;
  const cli::Progress progress("overhead", total);
  const auto start = Clock::now();
  for (int f = 0; f < total; ++f) {
    for (std::size_t t = 0; t < kTimings.size(); ++t) {
      set_profiling(context, kTimings[t]);
      const auto frame_start = Clock::now();
      pipelines[t].run_frame(std::size_t(f));
      if (f >= o.warmup) wall_ms[t].push_back(ms_between(frame_start, Clock::now()));
      context.take_profile();
    }
    progress.frame_done(f + 1, ms_between(start, Clock::now()) * 1e-3);
  }
  context.stop_profiling();
  nlohmann::json rows = nlohmann::json::array();
  std::printf("device: %s\n%d frames after %d warm-up, the three timings in turn on each frame\n",
              context.device().name.c_str(), o.frames, o.warmup);
  std::printf("%-12s %10s %10s %22s\n", "timing", "median ms", "p95 ms", "cost over off (median)");
  for (std::size_t t = 0; t < kTimings.size(); ++t) {
    std::vector<double> differences;
    for (std::size_t f = 0; f < wall_ms[t].size(); ++f) differences.push_back(wall_ms[t][f] - wall_ms[0][f]);
    const Quantiles q = quantiles(wall_ms[t]);
    const double cost_ms = quantiles(differences).median;
    const double relative = q.median > 0.0 ? cost_ms / quantiles(wall_ms[0]).median : 0.0;
    std::printf("%-12s %10.2f %10.2f %12.2f ms (%+.1f %%)\n", std::string(gpu::to_string(kTimings[t])).c_str(),
                q.median, q.p95, cost_ms, 100.0 * relative);
    rows.push_back({{"timing", gpu::to_string(kTimings[t])},
                    {"frame_ms", {{"min", q.min}, {"median", q.median}, {"p95", q.p95}, {"max", q.max}}},
                    {"frame_samples_ms", wall_ms[t]},
                    {"cost_over_off_ms", cost_ms},
                    {"cost_over_off_relative", relative}});
  }
  if (!o.json.empty()) {
    const nlohmann::json out = {{"device", context.device().name}, {"frames", o.frames}, {"warmup", o.warmup},
                                {"overhead", rows}};
    files::write_file_atomically(o.json, out.dump(1) + "\n");
  }
  return 0;
}

int run_command(const cli::GlobalOptions& global, const RunOptions& o) {
  if (o.overhead && (!o.csv.empty() || !o.trace.empty() || !o.svg.empty() || o.timing != "auto" || !o.sweep.empty())) {
    throw Error("--overhead runs every timing itself and writes only --json");
  }
  if (!o.sweep.empty() && (!o.csv.empty() || !o.trace.empty())) throw Error("--sweep writes only --json and --svg");
  if (o.sweep.empty() && !o.svg.empty()) throw Error("--svg plots a sweep: give --sweep too");
  const gpu::Context context = gpu::Context::create({.device_selector = global.device});
  if (o.overhead) return run_overhead(context, o);
  return o.sweep.empty() ? run_profile(context, o) : run_sweep(context, o);
}

}  // namespace

void add_run_command(CLI::App& app, const cli::GlobalOptions& global, cli::Run& run) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* sub = app.add_subcommand("run", "profile the per-frame pipeline: GPU time per named region, CPU time "
                                            "of recording, submit and wait, submissions per frame");
  sub->add_option("--sequence", o->sequence, "sequence folder to track (with --model)");
  sub->add_option("--model", o->models, "--sequence: a model to track, named by its file stem in objects.txt");
  sub->add_option("--scenario", o->scenario, "scenario of the synthetic Kinect to render and track");
  sub->add_option("--frames", o->frames, "profiled frames")->capture_default_str();
  sub->add_option("--warmup", o->warmup, "frames run first and left out")->capture_default_str();
  sub->add_option("--json", o->json, "write the report as JSON (kept per-frame samples: for compare)");
  sub->add_option("--csv", o->csv, "write the regions as CSV");
  sub->add_option("--trace", o->trace, "write a Chrome trace / Perfetto JSON of the profiled frames");
  sub->add_option("--svg", o->svg, "--sweep: write the plot of each stage's median against the swept value (SVG)");
  sub->add_option("--timing", o->timing,
                  "auto (timestamps on a GPU, per submission on a CPU device or without timestamps), "
                  "timestamps, submissions or off (frame times only)")
      ->capture_default_str();
  sub->add_flag("--overhead", o->overhead,
               "measure what profiling costs: pipelines under each timing take turns on every frame");
  sub->add_option("--sweep", o->sweep,
                  "levels, iterations, objects, resolution, triangles or workgroup: each stage's median at each value "
                  "(table, --json)");
  sub->add_option("--calibration", o->calibration, "--scenario: the camera to render through")->capture_default_str();
  sub->add_option("--models-dir", o->models_dir, "--scenario: the folder of the scenario's models")->capture_default_str();
  sub->add_option("--mask-margin", o->mask_margin_px, "dilation of the object mask, pixels")->capture_default_str();
  sub->add_option("--submission", o->submission,
                  "the tracker's frame: per-step (a submission per ICP step, solved on the host) or one (one "
                  "submission, solved on the GPU)")
      ->check(CLI::IsMember({"per-step", "one"}))
      ->capture_default_str();
  sub->callback([&global, &run, o] { run = [&global, o] { return run_command(global, *o); }; });
}

}  // namespace vkloco::prof
