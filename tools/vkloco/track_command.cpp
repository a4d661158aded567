// `vkloco track`: tracks the objects of every frame of a sequence folder and writes their
// trajectories, a per-frame quality table and a summary (against ground truth if present).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "progress.hpp"
#include "run_outputs.hpp"
#include "vkloco/error.hpp"
#include "vkloco/files/files.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/io/image.hpp"
#include "vkloco/io/sequence.hpp"
#include "vkloco/io/trajectory.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/render/depth_renderer.hpp"
#include "vkloco/track/tracker.hpp"

namespace vkloco::cli {
namespace {

struct TrackOptions {
  std::string sequence;
  std::vector<std::string> models;
  std::vector<std::string> inits;
  bool init_from_groundtruth = false;
  std::string out;
  bool overlays = false;
  bool overwrite = false;
  std::vector<int> iterations{10, 5, 4};
  std::string robust = "tukey";
  std::string robust_scale = "auto";
  double noise_at_1m_mm = 1.5;
  bool stage_times = false;
  std::string submission = "per-step";
  bool no_prediction = false;
  std::vector<double> range_m{0.25, 2.88};
  double subdivide_nearest_m = 0.5;
};

struct TrackedObject {
  std::string name;  // the model file's stem
  mesh::Mesh model;
  track::ObjectId id = 0;
  std::vector<io::StampedPose> trajectory;
  std::vector<double> error_t_m, error_r_deg;
  int lost_frames = 0;
  int degraded_frames = 0;
};

track::RobustKernel parse_robust(const std::string& name) {
  if (name == "none") return track::RobustKernel::none;
  if (name == "huber") return track::RobustKernel::huber;
  if (name == "tukey") return track::RobustKernel::tukey;
  throw Error("--robust must be none, huber or tukey, got '" + name + "'");
}

// "auto": from the data at every step; otherwise a fixed scale in metres.
std::optional<double> parse_robust_scale(const std::string& text) {
  if (text == "auto") return std::nullopt;
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(value > 0.0) || !std::isfinite(value)) {
    throw Error("--robust-scale must be auto or a number of metres > 0, got '" + text + "'");
  }
  return value;
}

void check_output_folder(const TrackOptions& o) {
  std::error_code error;
  if (!o.overwrite && std::filesystem::is_directory(o.out, error) && !std::filesystem::is_empty(o.out, error)) {
    throw Error(o.out + ": the output folder is not empty; choose another --out or pass --overwrite");
  }
  std::filesystem::create_directories(std::filesystem::path(o.out) / (o.overlays ? "overlays" : ""), error);
  if (error) throw Error(o.out + ": cannot create the output folder: " + error.message());
}

// The object's pose in the first frame from objects.txt, for --init-from-groundtruth.
Eigen::Isometry3d groundtruth_pose(const io::Sequence& sequence, const std::string& name, double timestamp_s) {
  for (const io::StampedObjectPose& p : sequence.objects) {
    if (p.name == name && std::abs(p.timestamp_s - timestamp_s) < 1e-6) return p.c_T_o;
  }
  throw Error((sequence.folder / "objects.txt").string() + ": no pose of '" + name + "' at the first depth frame (" +
              std::to_string(timestamp_s) + "); the model file's name (" + name + ") must name the object");
}

std::optional<Eigen::Isometry3d> truth_at(const io::Sequence& sequence, const std::string& name, double timestamp_s) {
  for (const io::StampedObjectPose& p : sequence.objects) {
    if (p.name == name && std::abs(p.timestamp_s - timestamp_s) < 1e-6) return p.c_T_o;
  }
  return std::nullopt;
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[std::min(values.size() - 1, std::size_t(q * double(values.size())))];
}

double rms(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v * v;
  return values.empty() ? 0.0 : std::sqrt(sum / double(values.size()));
}

// Depth in grey (near bright), each tracked object's outline in its colour, and the
// residual |captured - rendered| in red on the object's pixels (full red at 2 cm).
io::ColorImage overlay(const io::DepthImage& depth, double depth_scale, const render::DepthFrame& rendered) {
  io::ColorImage out{.width = depth.width, .height = depth.height, .channels = 3,
                     .pixels = std::vector<std::uint8_t>(std::size_t(depth.width) * std::size_t(depth.height) * 3)};
  static constexpr std::uint8_t kColours[4][3] = {{0, 255, 0}, {0, 160, 255}, {255, 200, 0}, {255, 0, 255}};
  const auto id_at = [&](int x, int y) {
    x = std::clamp(x, 0, depth.width - 1), y = std::clamp(y, 0, depth.height - 1);
    return rendered.object_id[std::size_t(y) * std::size_t(depth.width) + std::size_t(x)];
  };
  for (int y = 0; y < depth.height; ++y) {
    for (int x = 0; x < depth.width; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(depth.width) + std::size_t(x);
      const double d = depth.pixels[i] * depth_scale;
      const auto grey = std::uint8_t(d > 0.0 ? std::clamp(255.0 - d * 70.0, 40.0, 255.0) : 0.0);
      std::uint8_t* px = &out.pixels[3 * i];
      px[0] = px[1] = px[2] = grey;
      const std::uint32_t id = id_at(x, y);
      if (id != 0 && d > 0.0) {
        const double residual = std::min(1.0, std::abs(d - rendered.depth_m[i]) / 0.02);
        px[0] = std::uint8_t(std::max(double(grey), 255.0 * residual));
      }
      const bool outline = id != id_at(x + 1, y) || id != id_at(x, y + 1);
      if (outline) {
        const std::uint32_t o = std::max(id, std::max(id_at(x + 1, y), id_at(x, y + 1)));
        std::copy_n(kColours[(o - 1) % 4], 3, px);
      }
    }
  }
  return out;
}

// The GPU time of the frame's render, one pass for all objects (with --stage-times).
double frame_render_ms(const track::FrameTimings& timings) {
  for (const auto& [name, ms] : timings.gpu_regions_ms) {
    if (name == "render") return ms;
  }
  return 0.0;
}

std::string quality_header(bool stage_times, bool with_truth) {
  return std::string("frame,timestamp,object,state,model_pixels,inliers,inlier_ratio,rms_mm,constraint,iterations,frame_ms,"
                     "robust_scale_mm") +
         (stage_times ? ",gpu_render_ms,gpu_model_pyramid_ms,gpu_icp_ms" : "") +
         (with_truth ? ",error_t_mm,error_r_deg" : "") + "\n";
}

int run_track(const TrackOptions& o, const GlobalOptions& global) {
  if (o.models.empty()) throw Error("give at least one --model");
  if (o.init_from_groundtruth == !o.inits.empty()) {
    throw Error("give either --init POSEFILE (one per --model) or --init-from-groundtruth");
  }
  if (!o.inits.empty() && o.inits.size() != o.models.size()) {
    throw Error("--init must be given once per --model: " + std::to_string(o.models.size()) + " models, " +
                std::to_string(o.inits.size()) + " initial poses");
  }
  const io::Sequence sequence = io::read_sequence(o.sequence);
  if (sequence.depth.empty()) throw Error(o.sequence + ": the sequence has no depth frames");
  check_output_folder(o);
  const gpu::Context context = gpu::Context::create({.device_selector = global.device});
  track::TrackerOptions options;
  options.iterations_coarse_to_fine = o.iterations;
  options.icp.robust = parse_robust(o.robust);
  options.icp.robust_scale_m = parse_robust_scale(o.robust_scale);
  options.icp.depth_sigma_at_1m_m = o.noise_at_1m_mm * 1e-3;
  if (o.range_m.size() != 2) throw Error("--range takes two numbers, min and max metres");
  options.sensor_min_m = o.range_m[0];
  options.sensor_max_m = o.range_m[1];
  options.gpu_stage_times = o.stage_times;
  options.submission = *track::frame_submission_from(o.submission);
  options.predict_motion = !o.no_prediction;
  track::Tracker tracker = track::Tracker::create(context, sequence.calibration.depth, options);
  std::vector<TrackedObject> objects;
  for (std::size_t m = 0; m < o.models.size(); ++m) {
    TrackedObject& object = objects.emplace_back();
    object.name = std::filesystem::path(o.models[m]).stem().string();
    object.model = track::tracked_mesh(mesh::load_model(o.models[m]), sequence.calibration.depth, o.subdivide_nearest_m);
    object.id = tracker.add_object(object.model, object.name);
    const double t0 = sequence.depth.front().timestamp_s;
    tracker.initialize(object.id, o.init_from_groundtruth ? groundtruth_pose(sequence, object.name, t0)
                                                          : io::read_pose_file(o.inits[m]));
  }
  std::optional<render::DepthRenderer> overlay_renderer;
  if (o.overlays) {
    const camera::RayTable rays(sequence.calibration.depth);
    overlay_renderer.emplace(render::DepthRenderer::create(context, sequence.calibration.depth, rays));
    for (const TrackedObject& object : objects) overlay_renderer->add_mesh(object.model.positions, object.model.indices);
  }
  const bool with_truth = !sequence.objects.empty();
  std::string quality = quality_header(o.stage_times, with_truth);
  std::vector<double> frame_ms;
  int lost_frames = 0;
  RunOutputs outputs;
  const Progress progress("track", int(sequence.depth.size()));
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t f = 0; f < sequence.depth.size(); ++f) {
    const io::DepthImage depth = io::read_depth(sequence, f);
    const double timestamp = sequence.depth[f].timestamp_s;
    const track::FrameTimings& timings = tracker.track(depth.pixels, sequence.calibration.depth_scale);
    frame_ms.push_back(timings.total_ms);
    bool any_lost = false;
    std::vector<render::MeshInstance> instances;
    for (TrackedObject& object : objects) {
      const track::ObjectEstimate& e = tracker.estimate(object.id);
      object.trajectory.push_back({timestamp, e.c_T_o});
      const bool lost = e.state == track::TrackingState::lost;
      any_lost = any_lost || lost;
      object.lost_frames += lost ? 1 : 0;
      object.degraded_frames += e.state == track::TrackingState::degraded ? 1 : 0;
      instances.push_back({.mesh = object.id, .c_T_o = e.c_T_o, .object_id = object.id + 1});
      char line[256];
      std::snprintf(line, sizeof line, "%zu,%.6f,%s,%s,%d,%d,%.4f,%.3f,%.4f,%d,%.3f,%.4f", f, timestamp,
                    object.name.c_str(), std::string(track::to_string(e.state)).c_str(), e.model_pixels, e.inliers,
                    e.inlier_ratio, 1000.0 * e.rms_m, e.constraint, e.iterations, timings.total_ms,
                    1000.0 * e.robust_scale_m);
      quality += line;
      if (o.stage_times) {
        std::snprintf(line, sizeof line, ",%.3f,%.3f,%.3f", frame_render_ms(timings), e.gpu_times.model_pyramid_ms,
                      e.gpu_times.icp_ms);
        quality += line;
      }
      if (with_truth) {
        if (const auto truth = truth_at(sequence, object.name, timestamp)) {
          const Eigen::Isometry3d d = truth->inverse() * e.c_T_o;
          const double t = d.translation().norm(), r = Eigen::AngleAxisd(d.linear()).angle() * 180.0 / M_PI;
          object.error_t_m.push_back(t);
          object.error_r_deg.push_back(r);
          std::snprintf(line, sizeof line, ",%.3f,%.4f", 1000.0 * t, r);
          quality += line;
        } else {
          quality += ",,";
        }
      }
      quality += "\n";
    }
    lost_frames += any_lost ? 1 : 0;
    if (overlay_renderer) {
      const render::DepthFrame rendered = overlay_renderer->render(instances);
      char name[64];
      std::snprintf(name, sizeof name, "overlays/%06zu.png", f);
      io::write_color_png(std::filesystem::path(o.out) / name, overlay(depth, sequence.calibration.depth_scale, rendered));
      outputs.add(std::filesystem::path(o.out) / name);
    }
    progress.frame_done(int(f + 1), std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  const std::filesystem::path out(o.out);
  nlohmann::json summary{{"sequence", o.sequence},
                         {"device", context.device().name},
                         {"frames", sequence.depth.size()},
                         {"lost_frames", lost_frames},
                         {"ms_median", percentile(frame_ms, 0.5)},
                         {"ms_p95", percentile(frame_ms, 0.95)}};
  std::printf("tracked %zu frames of %s on %s: %d with an object lost, %.2f ms median, %.2f ms p95 per frame\n",
              sequence.depth.size(), o.sequence.c_str(), context.device().name.c_str(), lost_frames,
              percentile(frame_ms, 0.5), percentile(frame_ms, 0.95));
  for (const TrackedObject& object : objects) {
    io::write_tum_trajectory(out / (object.name + ".txt"), object.trajectory);
    outputs.add(out / (object.name + ".txt"));
    nlohmann::json entry{{"lost_frames", object.lost_frames},
                         {"degraded_frames", object.degraded_frames},
                         {"trajectory", (out / (object.name + ".txt")).string()}};
    if (!object.error_t_m.empty()) {
      entry["rmse_t_m"] = rms(object.error_t_m);
      entry["rmse_r_deg"] = rms(object.error_r_deg);
      entry["max_t_m"] = *std::max_element(object.error_t_m.begin(), object.error_t_m.end());
      entry["max_r_deg"] = *std::max_element(object.error_r_deg.begin(), object.error_r_deg.end());
      std::printf("  %-10s lost %d, degraded %d frames; vs ground truth: RMSE %.2f mm / %.3f deg, max %.2f mm / %.3f deg\n",
                  object.name.c_str(), object.lost_frames, object.degraded_frames, 1000.0 * entry["rmse_t_m"].get<double>(),
                  entry["rmse_r_deg"].get<double>(), 1000.0 * entry["max_t_m"].get<double>(),
                  entry["max_r_deg"].get<double>());
    } else {
      std::printf("  %-10s lost %d, degraded %d frames (no ground truth)\n", object.name.c_str(), object.lost_frames,
                  object.degraded_frames);
    }
    summary["objects"][object.name] = entry;
  }
  files::write_file_atomically(out / "quality.csv", quality);
  outputs.add(out / "quality.csv");
  files::write_file_atomically(out / "summary.json", summary.dump(2) + "\n");
  outputs.keep();
  if (global.json) std::printf("%s\n", summary.dump().c_str());
  return 0;
}

}  // namespace

void add_track_command(CLI::App& app, const GlobalOptions& global, Run& run) {
  auto o = std::make_shared<TrackOptions>();
  CLI::App* cmd = app.add_subcommand("track", "Track CAD models through every frame of a sequence folder");
  cmd->add_option("--sequence", o->sequence, "sequence folder (calibration.json, depth.txt, depth/)")->required();
  cmd->add_option("--model", o->models, "object model (glTF, OBJ or PLY, metres); repeat for several")->required();
  cmd->add_option("--init", o->inits, "initial c_T_o of each model: a file of 16 numbers, row-major 4x4");
  cmd->add_flag("--init-from-groundtruth", o->init_from_groundtruth,
                "start from the sequence's objects.txt (the model file's stem names the object)");
  cmd->add_option("--out", o->out, "output folder: <model>.txt (TUM), quality.csv, summary.json")->required();
  cmd->add_flag("--overlays", o->overlays, "also write overlays/<frame>.png: depth, outlines, residual");
  cmd->add_flag("--overwrite", o->overwrite, "write into a non-empty output folder");
  cmd->add_option("--iterations", o->iterations, "ICP iterations per level, coarse to fine")->capture_default_str();
  cmd->add_option("--robust", o->robust, "residual weights: none, huber or tukey")->capture_default_str();
  cmd->add_option("--robust-scale", o->robust_scale,
                  "Huber k or Tukey c: auto (from each step's residuals: factor x 1.4826 x their median) "
                  "or fixed metres")
      ->capture_default_str();
  cmd->add_option("--noise-at-1m-mm", o->noise_at_1m_mm,
                  "the depth sensor's noise (sigma, mm) at 1 m, growing with z^2: the auto scale never rejects "
                  "what that noise explains at a pixel's depth; 0: the residuals' scale alone")
      ->check(CLI::Range(0.0, 40.0))
      ->capture_default_str();
  cmd->add_flag("--no-prediction", o->no_prediction,
                "render each object at its last pose, not at the one its last two frames predict");
  cmd->add_flag("--stage-times", o->stage_times,
                "GPU timestamps around each object's stages, as gpu_*_ms columns of quality.csv (slower on CPU drivers)");
  cmd->add_option("--submission", o->submission,
                  "per-step: a GPU submission per ICP step, solved on the host; one: the whole frame in one "
                  "submission, solved on the GPU")
      ->check(CLI::IsMember({"per-step", "one"}))
      ->capture_default_str();
  cmd->add_option("--subdivide-nearest", o->subdivide_nearest_m,
                  "nearest working distance (m) the models are subdivided for; 0: as in the file")
      ->capture_default_str();
  cmd->add_option("--range", o->range_m, "the depth sensor's range, min max metres (Azure Kinect WFOV binned)")
      ->expected(2)
      ->capture_default_str();
  cmd->callback([&run, &global, o] { run = [&global, o] { return run_track(*o, global); }; });
}

}  // namespace vkloco::cli
