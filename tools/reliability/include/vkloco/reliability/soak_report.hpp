#pragma once
// The soak's samples (tools/reliability/soak.cpp, issue 12 item 6) and what they show:
// memory growth after warm-up and the drift of the per-frame times. Pure: tested without
// a GPU.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vkloco::reliability {

// One sample, taken after `frame` frames, of memory now and of the frames of the window
// that ends there.
struct SoakSample {
  int frame = 0;
  std::uint64_t rss_kib = 0;  // VmRSS
  std::uint64_t hwm_kib = 0;  // VmHWM
  std::uint64_t gpu_engine_bytes = 0;             // the engine's live device memory
  std::optional<std::uint64_t> gpu_driver_bytes;  // the driver's (VK_EXT_memory_budget), if it has it
  double track_ms_median = 0.0;  // the tracker's frame (Tracker::track)
  double slam_ms_median = 0.0;   // the SLAM's frame (Slam::track)
  int track_lost_frames = 0;     // frames of the window with the object lost
  int slam_lost_frames = 0;      // frames of the window the SLAM had no pose for
};

// Growth from the first sample at or after the warm-up (the baseline) to the last one,
// and the per-frame times of the last window against the baseline's window.
struct SoakSummary {
  int warmup_frames = 0;
  SoakSample baseline;
  SoakSample last;
  double rss_growth_percent = 0.0;
  double rss_peak_growth_percent = 0.0;  // the largest sample after the baseline against it
  double hwm_growth_percent = 0.0;
  double gpu_engine_growth_percent = 0.0;
  std::optional<double> gpu_driver_growth_percent;  // where every sample has the driver's figure
  double track_ms_ratio = 0.0;  // last window's median / baseline window's
  double slam_ms_ratio = 0.0;
};

// vkloco::Error when no sample lies at or after `warmup_frames`, or the baseline is not
// before the last sample (nothing to compare).
SoakSummary summarize_soak(const std::vector<SoakSample>& samples, int warmup_frames);

// A header and a line per sample.
std::string soak_samples_csv(const std::vector<SoakSample>& samples);

// The summary's figures, for summary.json.
nlohmann::json soak_summary_json(const SoakSummary& summary);

}  // namespace vkloco::reliability
