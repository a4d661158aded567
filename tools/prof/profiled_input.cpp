#include "profiled_input.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "../vkloco/progress.hpp"
#include "vkloco/error.hpp"
#include "vkloco/io/sequence.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/sensor/scenario.hpp"
#include "vkloco/sensor/synthetic_kinect.hpp"
#include "vkloco/track/tracker.hpp"

namespace vkloco::prof {
namespace {

constexpr double kScenarioRateHz = 30.0;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

ProfiledInput scenario_input(const gpu::Context& context, const std::string& name, const std::string& models_dir,
                             const camera::Calibration& calibration, int frames) {
  const sensor::Scenario scenario = sensor::make_scenario(name, models_dir);
  ProfiledInput in{.calibration = calibration};
  sensor::SyntheticKinect kinect = sensor::SyntheticKinect::create(context, in.calibration, {.color = false});
  std::vector<std::uint32_t> ids;
  for (const sensor::ScenarioModel& m : scenario.models) ids.push_back(kinect.add_model(m.model, m.original));
  const cli::Progress progress("render " + name, frames);
  const auto start = std::chrono::steady_clock::now();
  for (int f = 0; f < frames; ++f) {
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
        in.objects.push_back({.name = truth.name, .model = model->original,
                              .mesh = track::tracked_mesh(model->original, in.calibration.depth), .c_T_o = truth.c_T_o});
      }
    }
    in.depth.push_back(std::move(frame.depth));
    progress.frame_done(f + 1, seconds_since(start));
  }
  if (in.objects.empty()) throw Error("scenario '" + name + "' has no object with ground truth to track");
  return in;
}

ProfiledInput sequence_input(const std::string& folder, const std::vector<std::string>& models, int frames) {
  if (models.empty()) throw Error("--sequence needs at least one --model to track");
  const io::Sequence sequence = io::read_sequence(folder);
  if (sequence.depth.size() < std::size_t(frames)) {
    throw Error(folder + ": " + std::to_string(sequence.depth.size()) + " depth frames, --warmup + --frames need " +
                std::to_string(frames));
  }
  ProfiledInput in{.calibration = sequence.calibration};
  const double t0 = sequence.depth.front().timestamp_s;
  for (const std::string& path : models) {
    const std::string name = std::filesystem::path(path).stem().string();
    const auto pose = std::find_if(sequence.objects.begin(), sequence.objects.end(), [&](const io::StampedObjectPose& p) {
      return p.name == name && std::abs(p.timestamp_s - t0) < 1e-6;
    });
    if (pose == sequence.objects.end()) {
      throw Error((sequence.folder / "objects.txt").string() + ": no pose of '" + name +
                  "' at the first depth frame, needed to start tracking it");
    }
    mesh::Model model = mesh::load_model(path);
    mesh::Mesh drawn = track::tracked_mesh(model, in.calibration.depth);
    in.objects.push_back({.name = name, .model = std::move(model), .mesh = std::move(drawn), .c_T_o = pose->c_T_o});
  }
  for (int f = 0; f < frames; ++f) in.depth.push_back(io::read_depth(sequence, std::size_t(f)));
  return in;
}

ProfiledInput with_object_copies(const ProfiledInput& input, int copies) {
  ProfiledInput out{.calibration = input.calibration, .depth = input.depth, .objects = {}};
  for (int c = 0; c < copies; ++c) {
    for (TrackedObject object : input.objects) {
      if (c > 0) object.name += "#" + std::to_string(c + 1);
      out.objects.push_back(std::move(object));
    }
  }
  return out;
}

ProfiledInput with_subdivision(const ProfiledInput& input, double nearest_m) {
  ProfiledInput out{.calibration = input.calibration, .depth = input.depth, .objects = input.objects};
  for (TrackedObject& object : out.objects) object.mesh = track::tracked_mesh(object.model, out.calibration.depth, nearest_m);
  return out;
}

}  // namespace vkloco::prof
