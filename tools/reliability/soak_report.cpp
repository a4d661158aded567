#include "vkloco/reliability/soak_report.hpp"

#include <algorithm>
#include <cstdio>

#include "vkloco/error.hpp"

namespace vkloco::reliability {
namespace {

double growth_percent(double from, double to) { return from > 0.0 ? 100.0 * (to - from) / from : 0.0; }

double ratio(double last, double first) { return first > 0.0 ? last / first : 0.0; }

nlohmann::json sample_json(const SoakSample& s) {
  nlohmann::json j{{"frame", s.frame},
                   {"rss_kib", s.rss_kib},
                   {"hwm_kib", s.hwm_kib},
                   {"gpu_engine_bytes", s.gpu_engine_bytes},
                   {"track_ms_median", s.track_ms_median},
                   {"slam_ms_median", s.slam_ms_median}};
  j["gpu_driver_bytes"] = s.gpu_driver_bytes ? nlohmann::json(*s.gpu_driver_bytes) : nlohmann::json(nullptr);
  return j;
}

}  // namespace

SoakSummary summarize_soak(const std::vector<SoakSample>& samples, int warmup_frames) {
  const auto baseline = std::find_if(samples.begin(), samples.end(),
                                     [&](const SoakSample& s) { return s.frame >= warmup_frames; });
  if (baseline == samples.end() || baseline + 1 == samples.end()) {
    throw Error("the soak needs two samples at or after the warm-up's " + std::to_string(warmup_frames) +
                " frames: run more frames, sample more often or shorten the warm-up");
  }
  SoakSummary summary{.warmup_frames = warmup_frames, .baseline = *baseline, .last = samples.back()};
  const SoakSample& b = summary.baseline;
  const SoakSample& l = summary.last;
  summary.rss_growth_percent = growth_percent(double(b.rss_kib), double(l.rss_kib));
  std::uint64_t peak_kib = b.rss_kib;
  bool every_driver = true;
  for (auto s = baseline; s != samples.end(); ++s) {
    peak_kib = std::max(peak_kib, s->rss_kib);
    every_driver = every_driver && s->gpu_driver_bytes.has_value();
  }
  summary.rss_peak_growth_percent = growth_percent(double(b.rss_kib), double(peak_kib));
  summary.hwm_growth_percent = growth_percent(double(b.hwm_kib), double(l.hwm_kib));
  summary.gpu_engine_growth_percent = growth_percent(double(b.gpu_engine_bytes), double(l.gpu_engine_bytes));
  if (every_driver) {
    summary.gpu_driver_growth_percent = growth_percent(double(*b.gpu_driver_bytes), double(*l.gpu_driver_bytes));
  }
  summary.track_ms_ratio = ratio(l.track_ms_median, b.track_ms_median);
  summary.slam_ms_ratio = ratio(l.slam_ms_median, b.slam_ms_median);
  return summary;
}

std::string soak_samples_csv(const std::vector<SoakSample>& samples) {
  std::string csv =
      "frame,rss_kib,hwm_kib,gpu_engine_bytes,gpu_driver_bytes,track_ms_median,slam_ms_median,"
      "track_lost_frames,slam_lost_frames\n";
  for (const SoakSample& s : samples) {
    char line[256];
    std::snprintf(line, sizeof line, "%d,%llu,%llu,%llu,%s,%.3f,%.3f,%d,%d\n", s.frame,
                  static_cast<unsigned long long>(s.rss_kib), static_cast<unsigned long long>(s.hwm_kib),
                  static_cast<unsigned long long>(s.gpu_engine_bytes),
                  s.gpu_driver_bytes ? std::to_string(*s.gpu_driver_bytes).c_str() : "", s.track_ms_median,
                  s.slam_ms_median, s.track_lost_frames, s.slam_lost_frames);
    csv += line;
  }
  return csv;
}

nlohmann::json soak_summary_json(const SoakSummary& s) {
  return {{"warmup_frames", s.warmup_frames},
          {"baseline", sample_json(s.baseline)},
          {"last", sample_json(s.last)},
          {"rss_growth_percent", s.rss_growth_percent},
          {"rss_peak_growth_percent", s.rss_peak_growth_percent},
          {"hwm_growth_percent", s.hwm_growth_percent},
          {"gpu_engine_growth_percent", s.gpu_engine_growth_percent},
          {"gpu_driver_growth_percent",
           s.gpu_driver_growth_percent ? nlohmann::json(*s.gpu_driver_growth_percent) : nlohmann::json(nullptr)},
          {"track_ms_ratio", s.track_ms_ratio},
          {"slam_ms_ratio", s.slam_ms_ratio}};
}

}  // namespace vkloco::reliability
