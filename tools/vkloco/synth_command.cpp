// `vkloco synth`: writes a sequence folder of synthetic Azure Kinect frames with ground
// truth for one of the scripted scenarios (engine/sensor/scenario.hpp), at 30 Hz, and the
// samples of its IMU (engine/sensor/synthetic_imu.hpp) at 200 Hz.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <memory>
#include <optional>
#include <vector>

#include "assets.hpp"
#include "commands.hpp"
#include "progress.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/error.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/io/sequence.hpp"
#include "vkloco/sensor/scenario.hpp"
#include "vkloco/sensor/synthetic_imu.hpp"
#include "vkloco/sensor/synthetic_kinect.hpp"

namespace vkloco::cli {
namespace {

constexpr double kFrameRateHz = 30.0;

struct SynthOptions {
  std::string scenario;
  int frames = 0;
  std::string out;
  std::uint64_t seed = 0;
  std::string calibration = default_calibration();
  std::string models = (assets_dir() / "models").string();
  double noise_at_1m_mm = 1.5;
  std::vector<double> depth_range_m;  // min, max; empty: the Azure Kinect WFOV's
  bool noise_free = false;
  std::string depth_source = "render";
  std::optional<double> depth_scale;
  bool depth_only = false;
  double color_delay_ms = 0.0;
  double color_exposure_ms = 0.0;
  bool overwrite = false;
};

// Instants per millisecond of a colour exposure: at 170 deg/s, a turn moves the image of a
// 525 px focal length about 1.6 px per millisecond, so the blur is drawn without gaps.
constexpr double kExposureInstantsPerMs = 1.0;


camera::Calibration read_synth_calibration(const SynthOptions& o) {
  camera::Calibration calibration = camera::read_calibration(o.calibration);
  // The synthetic sensor is an Azure Kinect, whose IMU sits in its body: where a calibration
  // places none (a pinhole's, TUM's), it is where the default calibration, the Azure Kinect
  // SDK test unit's, places it.
  if (!calibration.imu_T_depth) {
    calibration.imu_T_depth = camera::read_calibration(default_calibration()).imu_T_depth;
    if (!calibration.imu_T_depth) {
      throw Error(default_calibration() + ": the default calibration has no imu_T_depth");
    }
  }
  if (o.depth_scale) {
    if (!(std::isfinite(*o.depth_scale) && *o.depth_scale > 0.0)) {
      char got[32];
      std::snprintf(got, sizeof got, "%g", *o.depth_scale);
      throw Error(std::string("--depth-scale must be > 0 metres per unit, got ") + got);
    }
    calibration.depth_scale = *o.depth_scale;
  }
  return calibration;
}

sensor::ImuOptions imu_options(const SynthOptions& o) {
  return {.noise = o.noise_free ? sensor::imu_noise_free() : sensor::ImuNoiseOptions{}, .seed = o.seed};
}

sensor::SensorOptions sensor_options(const SynthOptions& o) {
  sensor::DepthNoiseOptions noisy{.sigma_at_1m_m = o.noise_at_1m_mm / 1000.0};
  if (!o.depth_range_m.empty()) {
    if (!(o.depth_range_m[0] > 0.0 && o.depth_range_m[1] > o.depth_range_m[0])) {
      char got[64];
      std::snprintf(got, sizeof got, "%g %g", o.depth_range_m[0], o.depth_range_m[1]);
      throw Error(std::string("--depth-range must be MIN MAX metres with 0 < MIN < MAX, got ") + got);
    }
    noisy.min_depth_m = o.depth_range_m[0];
    noisy.max_depth_m = o.depth_range_m[1];
  }
  return {.noise = o.noise_free ? sensor::noise_free(noisy) : noisy,
          .seed = o.seed,
          .depth_source = parse_depth_source(o.depth_source),
          .color = !o.depth_only};
}

void check_output_folder(const SynthOptions& o) {
  std::error_code error;
  if (!o.overwrite && std::filesystem::is_directory(o.out, error) && !std::filesystem::is_empty(o.out, error)) {
    throw Error(o.out + ": the output folder is not empty; choose another --out or pass --overwrite to replace "
                "the sequence in it (other files are kept)");
  }
}

void check_color_timing(const SynthOptions& o) {
  const double period_ms = 1000.0 / kFrameRateHz;
  // Pairs more than half a period apart would pair with the neighbouring frame instead.
  const double max_delay_ms = 0.5 * period_ms;
  char message[160];
  if (o.depth_only && (o.color_delay_ms != 0.0 || o.color_exposure_ms != 0.0)) {
    throw Error("--color-delay-ms and --color-exposure-ms need colour images; drop --depth-only");
  }
  if (!(std::abs(o.color_delay_ms) <= max_delay_ms)) {
    std::snprintf(message, sizeof message, "--color-delay-ms must be within +-%.1f ms (half a frame at 30 Hz), got %g",
                  max_delay_ms, o.color_delay_ms);
    throw Error(message);
  }
  if (!(o.color_exposure_ms >= 0.0 && o.color_exposure_ms <= period_ms)) {
    std::snprintf(message, sizeof message,
                  "--color-exposure-ms must be in [0, %.1f] ms (a 30 Hz camera exposes at most one frame period), "
                  "got %g",
                  period_ms, o.color_exposure_ms);
    throw Error(message);
  }
}

// The ground truth of a frame is at the depth's instant and, when the colour is delayed,
// at the colour's too (in time order), as TUM's 100 Hz motion capture has a pose near
// every image: an estimate stamped with either instant then has its own truth.
struct FrameTimes {
  double depth_s = 0.0;
  double color_s = 0.0;
  Eigen::Isometry3d color_w_T_c = Eigen::Isometry3d::Identity();
};

void write_frame(io::SequenceWriter& writer, const sensor::SensorFrame& frame, const FrameTimes& times) {
  writer.add_depth(times.depth_s, frame.depth);
  if (frame.rgb) writer.add_rgb(times.color_s, *frame.rgb);
  if (times.color_s < times.depth_s) writer.add_groundtruth(times.color_s, times.color_w_T_c);
  writer.add_groundtruth(times.depth_s, frame.w_T_c);
  if (times.color_s > times.depth_s) writer.add_groundtruth(times.color_s, times.color_w_T_c);
  for (const sensor::ObjectTruth& object : frame.objects) writer.add_object(times.depth_s, object.name, object.c_T_o);
}

std::vector<sensor::Placement> placements(const sensor::Scenario& scenario, const std::vector<std::uint32_t>& handles,
                                          const sensor::ScenarioPoses& poses) {
  std::vector<sensor::Placement> scene;
  for (std::size_t m = 0; m < scenario.models.size(); ++m) {
    const sensor::ScenarioModel& model = scenario.models[m];
    scene.push_back({.model = handles[m], .w_T_o = poses.w_T_o[m], .name = model.ground_truth ? model.name : ""});
  }
  return scene;
}

// The colour camera's exposure centred on time `t_s`, or nothing when it is an instant
// taken with the depth (no delay, no exposure).
std::vector<sensor::ColorInstant> color_exposure(const SynthOptions& o, const sensor::Scenario& scenario,
                                                 const std::vector<std::uint32_t>& handles, double t_s) {
  if (o.color_delay_ms == 0.0 && o.color_exposure_ms == 0.0) return {};
  const int instants = std::max(1, int(std::ceil(o.color_exposure_ms * kExposureInstantsPerMs)));
  std::vector<sensor::ColorInstant> exposure;
  for (int k = 0; k < instants; ++k) {
    // Instants at the middles of equal parts of the exposure.
    const double t = t_s + 1e-3 * o.color_exposure_ms * ((k + 0.5) / instants - 0.5);
    const sensor::ScenarioPoses poses = scenario.poses_at(t);
    exposure.push_back({.w_T_c = poses.w_T_c, .scene = placements(scenario, handles, poses)});
  }
  return exposure;
}

void print_summary(const SynthOptions& o, const GlobalOptions& global, double depth_scale, std::size_t imu_samples,
                   double seconds, std::uintmax_t bytes) {
  const double fps = o.frames / seconds;
  if (global.json) {
    const nlohmann::json summary{{"scenario", o.scenario}, {"frames", o.frames},       {"out", o.out},
                                 {"seed", o.seed},         {"seconds", seconds},       {"fps", fps},
                                 {"bytes", bytes},         {"depth_source", o.depth_source},
                                 {"noise_free", o.noise_free}, {"depth_scale", depth_scale},
                                 {"imu_samples", imu_samples}, {"imu_rate_hz", sensor::kAzureKinectImuRateHz}};
    std::printf("%s\n", summary.dump(2).c_str());
  } else {
    std::printf("synth %s: %d frames in %.2f s (%.1f frames/s), %.1f MB in %s; depth by %s, %s; %zu IMU samples at %g Hz\n",
                o.scenario.c_str(), o.frames, seconds, fps, double(bytes) / 1e6, o.out.c_str(),
                o.depth_source == "raycast" ? "CPU ray-cast" : "GPU render", o.noise_free ? "noise-free" : "noisy",
                imu_samples, sensor::kAzureKinectImuRateHz);
  }
}

int run_synth(const SynthOptions& o, const GlobalOptions& global) {
  if (o.frames < 1) throw Error("--frames must be at least 1, got " + std::to_string(o.frames));
  check_color_timing(o);
  const sensor::SensorOptions options = sensor_options(o);
  const sensor::Scenario scenario = sensor::make_scenario(o.scenario, o.models);
  const camera::Calibration calibration = read_synth_calibration(o);
  check_output_folder(o);
  const gpu::Context context = gpu::Context::create({.device_selector = global.device});
  sensor::SyntheticKinect kinect = sensor::SyntheticKinect::create(context, calibration, options);
  std::vector<std::uint32_t> handles;
  for (const sensor::ScenarioModel& model : scenario.models) {
    handles.push_back(kinect.add_model(model.model, model.original));
  }
  io::SequenceWriter writer = io::SequenceWriter::create(o.out, calibration, {.overwrite = o.overwrite});
  // Beside the frames: a rolled bobbin's pose is integrated from t = 0 at every call, so a
  // minute of robot-route takes the IMU about 10 s.
  std::future<std::vector<io::ImuSample>> imu = std::async(std::launch::async, [&] {
    return sensor::synthesize_imu([&scenario](double t) { return scenario.poses_at(t).w_T_c; },
                                  *calibration.imu_T_depth, (o.frames - 1) / kFrameRateHz, imu_options(o));
  });

  const Progress progress("synth", o.frames);
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed_s = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  // Frame i is encoded and written while frame i + 1 renders: PNG compression would
  // otherwise leave the device idle for as long as it renders.
  std::future<void> writing;
  for (int i = 0; i < o.frames; ++i) {
    const double t = i / kFrameRateHz;
    const sensor::ScenarioPoses poses = scenario.poses_at(t);
    const double color_t = t + 1e-3 * o.color_delay_ms;
    // The scenarios' poses can be costly (a rolled bobbin's path is integrated from t = 0).
    const FrameTimes times{.depth_s = t,
                           .color_s = color_t,
                           .color_w_T_c = color_t == t ? poses.w_T_c : scenario.poses_at(color_t).w_T_c};
    auto frame = std::make_shared<sensor::SensorFrame>(kinect.capture(std::uint64_t(i), poses.w_T_c,
                                                                      placements(scenario, handles, poses),
                                                                      color_exposure(o, scenario, handles, times.color_s)));
    if (writing.valid()) {
      writing.get();
      progress.frame_done(i, elapsed_s());
    }
    writing = std::async(std::launch::async, [&writer, frame, times] { write_frame(writer, *frame, times); });
  }
  writing.get();
  progress.frame_done(o.frames, elapsed_s());
  const std::vector<io::ImuSample> imu_samples = imu.get();
  for (const io::ImuSample& sample : imu_samples) writer.add_imu(sample);
  writer.finish();
  print_summary(o, global, calibration.depth_scale, imu_samples.size(), elapsed_s(), writer.bytes_written());
  return 0;
}

}  // namespace

sensor::DepthSource parse_depth_source(const std::string& name) {
  if (name == "render") return sensor::DepthSource::gpu_render;
  if (name == "raycast") return sensor::DepthSource::ray_cast;
  throw Error("--depth-source must be render (the GPU depth renderer) or raycast (CPU rays on the unsubdivided "
              "models), got '" + name + "'");
}

void add_synth_command(CLI::App& app, const GlobalOptions& global, Run& run) {
  CLI::App* cmd = app.add_subcommand(
      "synth",
      "Write a synthetic Azure Kinect sequence folder (depth, RGB, ground truth, IMU) for a scripted scenario");
  auto o = std::make_shared<SynthOptions>();
  std::string names;
  for (const std::string& n : sensor::scenario_names()) names += (names.empty() ? "" : ", ") + n;
  cmd->add_option("--scenario", o->scenario, "scene and motion: " + names)->required();
  cmd->add_option("--frames", o->frames, "number of frames at 30 Hz (>= 1)")->required();
  cmd->add_option("--out", o->out, "sequence folder to write")->required();
  cmd->add_option("--seed", o->seed, "noise seed (depth, colour and IMU): the same seed gives the same files")
      ->capture_default_str();
  cmd->add_option("--calibration", o->calibration,
                  "calibration.json of the depth (and colour) camera; without an imu_T_depth, the IMU is placed as "
                  "in the default")
      ->capture_default_str();
  cmd->add_option("--models", o->models, "folder of the scenarios' models")->capture_default_str();
  CLI::Option* noise = cmd->add_option("--noise-at-1m-mm", o->noise_at_1m_mm,
                                       "depth noise std at 1 m in mm; it grows with depth squared (0 removes only "
                                       "this noise: dropouts and mixed edge pixels stay)")
                           ->capture_default_str();
  cmd->add_flag("--noise-free", o->noise_free,
                "the exact depth in the sensor's range: no noise, dropouts or mixed edge pixels (only the "
                "quantization to depth_scale remains), and an IMU without noise or bias")
      ->excludes(noise);
  cmd->add_option("--depth-range", o->depth_range_m,
                  "MIN MAX: the sensor's working range in metres, no depth outside it (default: the Azure Kinect "
                  "WFOV 2x2 binned's 0.25 2.88; e.g. 0.5 4.5 for a Kinect v1 as in TUM RGB-D)")
      ->expected(2);
  cmd->add_option("--depth-source", o->depth_source,
                  "render: the GPU depth renderer on the models subdivided for the lens (fast); raycast: CPU rays "
                  "through the exact camera model on the models as in their files, independent of the tracker's "
                  "renderer (colour stays a GPU render)")
      ->capture_default_str();
  cmd->add_option("--depth-scale", o->depth_scale,
                  "metres per depth unit in the written PNGs and calibration.json (default: the calibration's; "
                  "e.g. 0.0001 for 0.1 mm units up to 6.5 m)");
  cmd->add_flag("--depth-only", o->depth_only, "render no colour images (no rgb.txt)");
  cmd->add_option("--color-delay-ms", o->color_delay_ms,
                  "the colour camera's mid-exposure after the depth's, in ms (rgb.txt's stamps move with it): a Kinect "
                  "v1's streams are not synchronized, and TUM RGB-D pairs them up to 20 ms apart")
      ->capture_default_str();
  cmd->add_option("--color-exposure-ms", o->color_exposure_ms,
                  "the colour camera's exposure in ms: each image is the mean in linear light of renders over it, "
                  "the motion blur of fast turns (0: an instant)")
      ->capture_default_str();
  cmd->add_flag("--overwrite", o->overwrite, "replace the sequence in a non-empty output folder");
  cmd->callback([&global, &run, o] { run = [&global, o] { return run_synth(*o, global); }; });
}

}  // namespace vkloco::cli
