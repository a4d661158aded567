#pragma once
// What `vkloco-prof run` measured, frame by frame, and its summary: per named region the
// GPU time per frame (min / median / p95 / max over the frames, and every frame's sample,
// which `vkloco-prof compare` tests), calls and invocations per frame; the CPU time of
// recording, submitting and waiting; submissions per frame. Written as JSON, CSV and a
// terminal table; the JSON reads back for compare.

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "vkloco/gpu/profile.hpp"

namespace vkloco::prof {

// One profiled frame: its wall time and the submissions it made.
struct FrameRecord {
  double begin_ms = 0.0;  // CPU time of its start, from the profile's start
  double wall_ms = 0.0;   // the whole frame on the CPU: tracker, mask and rectification
  gpu::Profile profile;
};

struct Quantiles {
  double min = 0.0, median = 0.0, p95 = 0.0, max = 0.0;
};

// Nearest-rank quantiles of `values` (all zero when empty).
Quantiles quantiles(std::vector<double> values);

// Where a region's time comes from.
inline constexpr const char* kFromTimestamps = "gpu timestamps";
// The CPU time of submit and wait of the submissions that hold the region (with no
// timestamps, or for a submission without named regions).
inline constexpr const char* kFromSubmissions = "cpu per submission";

struct RegionReport {
  std::string name;
  std::string source;  // kFromTimestamps or kFromSubmissions
  int depth = 0;       // nesting in its submission (profile.hpp)
  double calls_per_frame = 0.0;
  Quantiles ms;                 // per frame: the sum over its calls
  std::vector<double> samples_ms;  // per frame, in frame order
  std::optional<gpu::Invocations> invocations_per_frame;  // mean, rounded down
};

struct Report {
  std::string device;
  std::string timing;  // gpu::to_string(ProfileTiming)
  std::vector<std::string> warnings;
  int frames = 0;
  int warmup = 0;
  double submissions_per_frame = 0.0;
  Quantiles frame_ms;
  std::vector<double> frame_samples_ms;
  // Per frame, the sums over its submissions.
  Quantiles record_ms, submit_ms, wait_ms;
  std::vector<RegionReport> regions;  // in the order they first ran
};

// The report of `frames` (warm-up frames already left out) on `device`.
Report summarize(const std::string& device, const std::vector<std::string>& warnings, int warmup,
                 const std::vector<FrameRecord>& frames);

// The JSON of issue 11: {"device", "frames", "submissions_per_frame", "regions": [{"name",
// "calls_per_frame", "gpu_ms": {"min", "median", "p95", "max"}, "samples_ms", ...}], ...}.
nlohmann::json to_json(const Report& report);
// Reads to_json()'s output back; vkloco::Error naming `source` and the field that is
// missing or of the wrong type.
Report report_from_json(const nlohmann::json& json, const std::string& source);

// One line per region: name, source, calls, min / median / p95 / max ms, invocations.
std::string to_csv(const Report& report);
// The terminal table.
std::string to_table(const Report& report);

}  // namespace vkloco::prof
