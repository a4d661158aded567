#pragma once
// What `vkloco slam` and `vkloco bench slam` share: the options that say where the SLAM's
// frames come from (a sequence folder, an optional calibration, object masks) and the
// frames themselves, read, masked and made SLAM input one at a time.

#include <CLI/CLI.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "vkloco/io/sequence.hpp"
#include "vkloco/slam/slam.hpp"
#include "vkloco/slam_input/object_masker.hpp"
#include "vkloco/slam_input/slam_input.hpp"

namespace vkloco::cli {

struct SlamSourceOptions {
  std::string sequence;
  std::string calibration;  // for plain TUM datasets
  std::vector<std::string> mask_models;
  std::vector<std::string> mask_trajectories;
  int mask_margin_px = 8;
  int frames = 0;  // 0: all
  std::vector<int> rgb_size;  // rectified pinhole, width height; empty: the default
};

// Adds --sequence, --calibration, --mask-models, --mask-trajectories, --mask-margin-px,
// --frames and --rgb-size to `command`.
void add_slam_source_options(CLI::App& command, SlamSourceOptions& options);

// The checks that need no file: mask models and trajectories pair up, sizes are positive.
// vkloco::Error naming the option otherwise.
void check_slam_source_options(const SlamSourceOptions& options);

class SlamSource {
 public:
  // Reads the sequence (vkloco::Error for a depth-only one), sets up the SLAM input and,
  // when masks are asked for, the GPU (the device `global` names) and the object masker.
  SlamSource(const SlamSourceOptions& options, const GlobalOptions& global);

  const io::Sequence& sequence() const { return sequence_; }
  const slam_input::SlamInput& input() const { return input_; }
  std::size_t frame_count() const { return frames_.pairs.size(); }
  // Depth frames skipped for want of a colour frame within 20 ms.
  std::size_t frames_without_rgb() const { return frames_.without_rgb; }
  bool masking() const { return masker_.has_value(); }

  // Frame `index` (< frame_count()): depth masked, then made SLAM input.
  slam::RgbdFrame frame(std::size_t index);
  // The instant frame(index) is of (its colour image's), and its depth masked as frame()
  // masks it, in metres (0 for none), row-major in the depth camera.
  double frame_instant_s(std::size_t index) const;
  std::vector<float> masked_depth_m(std::size_t index);
  // Per mask object, so far; empty without masks.
  std::vector<slam_input::MaskedObjectCounts> mask_counts() const;
  std::size_t masked_pixels() const { return masked_pixels_; }

  // SLAM camera poses as poses of the depth camera (the trajectories' and ground truth's
  // frame), TUM-ready.
  std::vector<io::StampedPose> depth_trajectory(const std::vector<slam::FramePose>& poses) const;

 private:
  io::DepthImage masked_depth(std::size_t index, std::size_t& masked_pixels);

  io::Sequence sequence_;
  slam_input::SlamInput input_;
  slam_input::SlamFrames frames_;
  std::optional<slam_input::ObjectMasker> masker_;
  std::size_t masked_pixels_ = 0;
};

// Tracks every frame of `source` in order, with a progress bar labelled `label`; returns
// Slam::track's time per frame, in milliseconds.
std::vector<double> track_all_frames(SlamSource& source, slam::Slam& slam, const std::string& label);

// Percentile q (0..1) of `values` (nearest rank below); 0 for none.
double percentile(std::vector<double> values, double q);

// The ATE (RMSE, metres, rigid alignment) of `estimate` against the sequence's ground
// truth; nullopt without ground truth or with fewer than 3 associated poses.
std::optional<double> ate_rmse_m(const io::Sequence& sequence, const std::vector<io::StampedPose>& estimate);

}  // namespace vkloco::cli
