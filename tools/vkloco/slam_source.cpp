#include "slam_source.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>

#include "progress.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/error.hpp"
#include "vkloco/eval/trajectory_metrics.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/io/trajectory.hpp"

namespace vkloco::cli {
namespace {

io::Sequence read_slam_sequence(const SlamSourceOptions& o) {
  io::SequenceReadOptions read;
  if (!o.calibration.empty()) read.calibration = camera::read_calibration(o.calibration);
  io::Sequence sequence = io::read_sequence(o.sequence, read);
  slam_input::require_color(sequence);
  if (sequence.depth.empty()) throw Error(o.sequence + ": the sequence has no depth frames");
  return sequence;
}

slam_input::SlamInputOptions input_options(const SlamSourceOptions& o) {
  if (o.rgb_size.empty()) return {};
  return {.rectified_width = o.rgb_size[0], .rectified_height = o.rgb_size[1]};
}

}  // namespace

void add_slam_source_options(CLI::App& command, SlamSourceOptions& o) {
  command.add_option("--sequence", o.sequence, "sequence folder with colour (rgb.txt) or a plain TUM RGB-D dataset")
      ->required();
  command.add_option("--calibration", o.calibration,
                     "calibration.json to use instead of the folder's (plain TUM datasets have none)");
  command.add_option("--mask-models", o.mask_models,
                     "models (glTF, OBJ, PLY) of objects to hide from the SLAM, one per --mask-trajectories");
  command.add_option("--mask-trajectories", o.mask_trajectories,
                     "TUM trajectories of each mask model in the depth camera (c_T_o, as `vkloco track` writes), "
                     "paired with --mask-models by order");
  command.add_option("--mask-margin-px", o.mask_margin_px, "dilation of the masks, depth pixels")->capture_default_str();
  command.add_option("--frames", o.frames, "use only the first N frames (0: all)")->capture_default_str();
  command.add_option("--rgb-size", o.rgb_size,
                     "width height of the undistorted colour pinhole that unregistered depth is rectified into "
                     "(default: the colour image halved until at most 1.25x the depth's width, 640 360 for the "
                     "Azure Kinect)")
      ->expected(2);
}

void check_slam_source_options(const SlamSourceOptions& o) {
  if (o.mask_models.size() != o.mask_trajectories.size()) {
    throw Error("--mask-models and --mask-trajectories pair by order: got " + std::to_string(o.mask_models.size()) +
                " models and " + std::to_string(o.mask_trajectories.size()) + " trajectories");
  }
  if (o.mask_margin_px < 0) throw Error("--mask-margin-px must be >= 0, got " + std::to_string(o.mask_margin_px));
  if (o.frames < 0) throw Error("--frames must be >= 0 (0: all), got " + std::to_string(o.frames));
  if (!o.rgb_size.empty() && (o.rgb_size.size() != 2 || o.rgb_size[0] <= 0 || o.rgb_size[1] <= 0)) {
    throw Error("--rgb-size takes a width and a height > 0");
  }
}

SlamSource::SlamSource(const SlamSourceOptions& o, const GlobalOptions& global)
    : sequence_(read_slam_sequence(o)),
      input_(slam_input::SlamInput::create(sequence_.calibration, input_options(o))),
      frames_(slam_input::slam_frames(sequence_, std::size_t(o.frames))) {
  if (frames_.pairs.empty()) {
    throw Error(o.sequence + ": no depth frame has a colour frame within 20 ms (rgb.txt and depth.txt stamps)");
  }
  if (o.mask_models.empty()) return;
  std::vector<slam_input::MaskedObjectSpec> objects;
  for (std::size_t i = 0; i < o.mask_models.size(); ++i) {
    objects.push_back({.model = o.mask_models[i], .c_T_o = io::read_tum_trajectory(o.mask_trajectories[i]), .name = {}});
  }
  const gpu::Context context = gpu::Context::create({.device_selector = global.device});
  masker_.emplace(slam_input::ObjectMasker::create(context, sequence_.calibration.depth, objects,
                                                   {.margin_px = o.mask_margin_px}));
}

io::DepthImage SlamSource::masked_depth(std::size_t index, std::size_t& masked_pixels) {
  const io::FramePair& pair = frames_.pairs.at(index);
  io::DepthImage depth = io::read_depth(sequence_, pair.depth);
  masked_pixels = masker_ ? masker_->apply(sequence_.depth[pair.depth].timestamp_s, depth) : 0;
  return depth;
}

slam::RgbdFrame SlamSource::frame(std::size_t index) {
  const io::FramePair& pair = frames_.pairs.at(index);
  std::size_t masked = 0;
  const io::DepthImage depth = masked_depth(index, masked);
  masked_pixels_ += masked;
  return input_.make_frame(sequence_.depth[pair.depth].timestamp_s, depth, sequence_.rgb[*pair.rgb].timestamp_s,
                           io::read_rgb(sequence_, *pair.rgb));
}

double SlamSource::frame_instant_s(std::size_t index) const { return sequence_.rgb[*frames_.pairs.at(index).rgb].timestamp_s; }

std::vector<float> SlamSource::masked_depth_m(std::size_t index) {
  std::size_t masked = 0;
  const io::DepthImage depth = masked_depth(index, masked);
  std::vector<float> depth_m(depth.pixels.size());
  const double scale = sequence_.calibration.depth_scale;
  for (std::size_t i = 0; i < depth_m.size(); ++i) depth_m[i] = float(depth.pixels[i] * scale);
  return depth_m;
}

std::vector<double> track_all_frames(SlamSource& source, slam::Slam& slam, const std::string& label) {
  const Progress progress(label, int(source.frame_count()));
  std::vector<double> frame_ms;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t f = 0; f < source.frame_count(); ++f) {
    const slam::RgbdFrame frame = source.frame(f);
    const auto before = std::chrono::steady_clock::now();
    slam.track(frame);
    frame_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - before).count());
    progress.frame_done(int(f + 1), std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return frame_ms;
}

std::vector<slam_input::MaskedObjectCounts> SlamSource::mask_counts() const {
  return masker_ ? masker_->counts() : std::vector<slam_input::MaskedObjectCounts>{};
}

std::vector<io::StampedPose> SlamSource::depth_trajectory(const std::vector<slam::FramePose>& poses) const {
  std::vector<io::StampedPose> out;
  out.reserve(poses.size());
  for (const slam::FramePose& p : poses) out.push_back({p.timestamp_s, p.w_T_c * input_.c_T_depth()});
  return out;
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[std::min(values.size() - 1, std::size_t(q * double(values.size())))];
}

std::optional<double> ate_rmse_m(const io::Sequence& sequence, const std::vector<io::StampedPose>& estimate) {
  if (sequence.groundtruth.empty() || eval::associate(sequence.groundtruth, estimate, 0.02).size() < 3) {
    return std::nullopt;
  }
  return eval::absolute_trajectory_error(sequence.groundtruth, estimate).translation_m.rmse;
}

}  // namespace vkloco::cli
