// `vkloco-prof run`: the real per-frame pipeline (tracker: upload, captured pyramid,
// render, model pyramids, association + reduction per level and step; then the object
// mask and the depth's rectification to the colour camera) on frames of a sequence or of
// a scenario of the synthetic Kinect, with the context profiling every submission. The
// regions are those the engine's stages name (CommandStream::begin_region): a new kernel
// shows up here without a change to this file.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "../vkloco/assets.hpp"
#include "../vkloco/progress.hpp"
#include "prof_commands.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/camera/ray_table.hpp"
#include "vkloco/error.hpp"
#include "vkloco/files/files.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/io/sequence.hpp"
#include "vkloco/mask/gpu_depth_rectifier.hpp"
#include "vkloco/mask/gpu_object_mask.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/prof/report.hpp"
#include "vkloco/prof/trace.hpp"
#include "vkloco/sensor/scenario.hpp"
#include "vkloco/sensor/synthetic_kinect.hpp"
#include "vkloco/track/tracker.hpp"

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
  std::string json, csv, trace;
  std::string timing = "auto";
  std::string calibration = cli::default_calibration();
  std::string models_dir = (cli::assets_dir() / "models").string();
  int mask_margin_px = 8;
};

struct TrackedObject {
  std::string name;
  mesh::Mesh mesh;
  Eigen::Isometry3d c_T_o;  // at the first frame
};

struct Input {
  camera::Calibration calibration;
  std::vector<io::DepthImage> depth;
  std::vector<TrackedObject> objects;
};

constexpr double kScenarioRateHz = 30.0;

// The scenario's frames from the synthetic Kinect (depth only, GPU render), before
// profiling starts; its objects with ground truth are tracked from their true first pose.
Input scenario_input(const gpu::Context& context, const RunOptions& o) {
  const sensor::Scenario scenario = sensor::make_scenario(o.scenario, o.models_dir);
  Input in{.calibration = camera::read_calibration(o.calibration)};
  sensor::SyntheticKinect kinect = sensor::SyntheticKinect::create(context, in.calibration, {.color = false});
  std::vector<std::uint32_t> ids;
  for (const sensor::ScenarioModel& m : scenario.models) ids.push_back(kinect.add_model(m.model, m.original));
  const int total = o.warmup + o.frames;
  const cli::Progress progress("render " + o.scenario, total);
  const auto start = Clock::now();
  for (int f = 0; f < total; ++f) {
    const sensor::ScenarioPoses poses = scenario.poses_at(f / kScenarioRateHz);
    std::vector<sensor::Placement> scene;
    for (std::size_t i = 0; i < scenario.models.size(); ++i) {
      const sensor::ScenarioModel& m = scenario.models[i];
      scene.push_back({.model = ids[i], .w_T_o = poses.w_T_o[i], .name = m.ground_truth ? m.name : ""});
    }
    sensor::SensorFrame frame = kinect.capture(std::uint64_t(f), poses.w_T_c, scene);
    if (f == 0) {
      for (const sensor::ObjectTruth& truth : frame.objects) {
        const auto model = std::find_if(scenario.models.begin(), scenario.models.end(),
                                        [&](const sensor::ScenarioModel& m) { return m.name == truth.name; });
        in.objects.push_back({.name = truth.name, .mesh = track::tracked_mesh(model->original, in.calibration.depth),
                              .c_T_o = truth.c_T_o});
      }
    }
    in.depth.push_back(std::move(frame.depth));
    progress.frame_done(f + 1, ms_between(start, Clock::now()) * 1e-3);
  }
  if (in.objects.empty()) throw Error("scenario '" + o.scenario + "' has no object with ground truth to track");
  return in;
}

// The sequence's first frames, its objects (--model) from objects.txt's first poses.
Input sequence_input(const RunOptions& o) {
  if (o.models.empty()) throw Error("--sequence needs at least one --model to track");
  const io::Sequence sequence = io::read_sequence(o.sequence);
  const auto needed = std::size_t(o.warmup + o.frames);
  if (sequence.depth.size() < needed) {
    throw Error(o.sequence + ": " + std::to_string(sequence.depth.size()) + " depth frames, --warmup + --frames need " +
                std::to_string(needed));
  }
  Input in{.calibration = sequence.calibration};
  const double t0 = sequence.depth.front().timestamp_s;
  for (const std::string& path : o.models) {
    const std::string name = std::filesystem::path(path).stem().string();
    const auto pose = std::find_if(sequence.objects.begin(), sequence.objects.end(), [&](const io::StampedObjectPose& p) {
      return p.name == name && std::abs(p.timestamp_s - t0) < 1e-6;
    });
    if (pose == sequence.objects.end()) {
      throw Error((sequence.folder / "objects.txt").string() + ": no pose of '" + name +
                  "' at the first depth frame, needed to start tracking it");
    }
    in.objects.push_back({.name = name, .mesh = track::tracked_mesh(mesh::load_model(path), in.calibration.depth),
                          .c_T_o = pose->c_T_o});
  }
  for (std::size_t f = 0; f < needed; ++f) in.depth.push_back(io::read_depth(sequence, f));
  return in;
}

gpu::ProfileTiming parse_timing(const std::string& name, const gpu::DeviceInfo& device) {
  if (name == "auto") return gpu::default_profile_timing(device);
  if (name == "timestamps") return gpu::ProfileTiming::timestamps;
  if (name == "submissions") return gpu::ProfileTiming::submissions;
  if (name == "off") return gpu::ProfileTiming::off;
  throw Error("--timing must be auto, timestamps, submissions or off, got '" + name + "'");
}

// The rectified pinhole's default size, as the SLAM's input uses it: the colour image
// halved until it is at most 1.25 times as wide as the depth (Azure Kinect: 640x360).
std::pair<int, int> rectified_size(const camera::Calibration& c) {
  int width = c.color->width, height = c.color->height;
  while (width > 1.25 * c.depth.width && width % 2 == 0 && height % 2 == 0) width /= 2, height /= 2;
  return {width, height};
}

// The mask and rectification stages after the tracker, as the SLAM's input makes them.
struct MaskStages {
  mask::GpuObjectMask mask;
  std::optional<camera::RayTable> rays;
  std::optional<mask::GpuDepthRectifier> rectifier;
};

MaskStages mask_stages(const gpu::Context& context, const camera::Calibration& c, std::vector<std::string>& notes) {
  MaskStages stages{.mask = mask::GpuObjectMask::create(context, c.depth.width, c.depth.height)};
  if (!c.color || !c.color_T_depth) {
    notes.push_back("the calibration has no colour camera: no rectification");
  } else if (!context.device().shader_float64) {
    notes.push_back("the device has no shaderFloat64: no GPU rectification");
  } else {
    stages.rays.emplace(c.depth);
    const auto [width, height] = rectified_size(c);
    stages.rectifier.emplace(mask::GpuDepthRectifier::create(context, *stages.rays, *c.color, *c.color_T_depth, width, height));
  }
  return stages;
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

void write_outputs(const RunOptions& o, const Report& report, const std::vector<FrameRecord>& frames) {
  if (!o.json.empty()) files::write_file_atomically(o.json, to_json(report).dump(1) + "\n");
  if (!o.csv.empty()) files::write_file_atomically(o.csv, to_csv(report));
  if (!o.trace.empty()) files::write_file_atomically(o.trace, chrome_trace(report.device, frames).dump() + "\n");
}

int run_profile(const cli::GlobalOptions& global, const RunOptions& o) {
  if (o.sequence.empty() == o.scenario.empty()) throw Error("give one of --sequence DIR or --scenario NAME");
  if (o.frames < 1 || o.warmup < 0) throw Error("--frames must be >= 1 and --warmup >= 0");
  const gpu::Context context = gpu::Context::create({.device_selector = global.device});
  const gpu::ProfileTiming wanted = parse_timing(o.timing, context.device());
  const Input in = o.scenario.empty() ? sequence_input(o) : scenario_input(context, o);
  // Before the stages are made: the tracker's ICP steps and the rectification are recorded
  // once, and their regions are those of the profiling in force then.
  const gpu::ProfileTiming timing = wanted == gpu::ProfileTiming::off ? wanted : context.start_profiling(wanted);
  // The clock of the submissions' begin_ms (from start_profiling()), for the frames' too.
  const auto profile_start = Clock::now();
  std::vector<std::string> notes = timing_notes(context.device(), timing);
  track::Tracker tracker = track::Tracker::create(context, in.calibration.depth);
  for (const TrackedObject& object : in.objects) tracker.initialize(tracker.add_object(object.mesh, object.name), object.c_T_o);
  MaskStages stages = mask_stages(context, in.calibration, notes);

  std::vector<FrameRecord> frames;
  const int total = o.warmup + o.frames;
  const cli::Progress progress("profile", total);
  const auto start = Clock::now();
  std::vector<float> depth_m;
  for (int f = 0; f < total; ++f) {
    if (f == o.warmup) context.take_profile();
    const auto frame_start = Clock::now();
    const io::DepthImage& depth = in.depth[std::size_t(f)];
    tracker.track(depth.pixels, in.calibration.depth_scale);
    const std::vector<std::uint32_t> ids = tracker.rendered_ids();
    depth_m.resize(depth.pixels.size());
    std::transform(depth.pixels.begin(), depth.pixels.end(), depth_m.begin(),
                   [&](std::uint16_t d) { return float(double(d) * in.calibration.depth_scale); });
    stages.mask.apply(ids, o.mask_margin_px, {}, depth_m);
    if (stages.rectifier) stages.rectifier->rectify(depth_m);
    const auto frame_end = Clock::now();
    if (f >= o.warmup) {
      frames.push_back({.begin_ms = ms_between(profile_start, frame_start), .wall_ms = ms_between(frame_start, frame_end),
                        .profile = context.take_profile()});
      frames.back().profile.timing = timing;
    }
    progress.frame_done(f + 1, ms_between(start, Clock::now()) * 1e-3);
  }
  context.stop_profiling();
  const Report report = summarize(context.device().name, notes, o.warmup, frames);
  write_outputs(o, report, frames);
  std::fputs(to_table(report).c_str(), stdout);
  return 0;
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
  sub->add_option("--timing", o->timing,
                  "auto (timestamps on a GPU, per submission on a CPU device or without timestamps), "
                  "timestamps, submissions or off (frame times only)")
      ->capture_default_str();
  sub->add_option("--calibration", o->calibration, "--scenario: the camera to render through")->capture_default_str();
  sub->add_option("--models-dir", o->models_dir, "--scenario: the folder of the scenario's models")->capture_default_str();
  sub->add_option("--mask-margin", o->mask_margin_px, "dilation of the object mask, pixels")->capture_default_str();
  sub->callback([&global, &run, o] { run = [&global, o] { return run_profile(global, *o); }; });
}

}  // namespace vkloco::prof
