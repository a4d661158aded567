#include "vkloco/prof/compare.hpp"

#include <algorithm>
#include <cstdio>

#include "vkloco/error.hpp"

namespace vkloco::prof {
namespace {

struct Series {
  std::string name;
  Quantiles ms;
};

// The frame's wall time, then every region, keyed by source and name (a region timed
// with timestamps in one run and per submission in the other is not the same figure).
std::vector<Series> series_of(const Report& report) {
  std::vector<Series> out{{"frame", report.frame_ms}};
  for (const RegionReport& r : report.regions) out.push_back({r.name + " [" + r.source + "]", r.ms});
  return out;
}

RegionComparison compare_one(const Series& base, const Series& next, double threshold, double floor_ms) {
  RegionComparison c{.name = base.name, .base_median_ms = base.ms.median, .new_median_ms = next.ms.median};
  const double delta = next.ms.median - base.ms.median;
  c.change = base.ms.median > 0.0 ? delta / base.ms.median : 0.0;
  // Both runs' spread: a loaded machine's noise moves between runs, and a region measured
  // quiet in the base and noisy in the new run would otherwise be flagged for the noise.
  c.spread_ms = std::max(base.ms.p95 - base.ms.median, next.ms.p95 - next.ms.median);
  const double beyond_threshold = std::max(threshold * base.ms.median, floor_ms);
  if (delta > beyond_threshold && delta > c.spread_ms) c.verdict = Verdict::regressed;
  if (-delta > beyond_threshold && -delta > c.spread_ms) c.verdict = Verdict::improved;
  return c;
}

}  // namespace

const char* to_string(Verdict verdict) {
  switch (verdict) {
    case Verdict::unchanged: return "unchanged";
    case Verdict::regressed: return "regressed";
    case Verdict::improved: return "improved";
    case Verdict::added: return "added";
    case Verdict::removed: return "removed";
  }
  return "?";
}

bool Comparison::regressed() const {
  return std::any_of(regions.begin(), regions.end(), [](const RegionComparison& r) { return r.verdict == Verdict::regressed; });
}

Comparison compare(const Report& base, const Report& next, double threshold) {
  if (!(threshold >= 0.0 && threshold <= 10.0)) {
    throw Error("the threshold must be between 0 % and 1000 %, got " + std::to_string(threshold * 100.0) + " %");
  }
  const std::vector<Series> before = series_of(base), after = series_of(next);
  const double floor_ms = kFloorOfFrame * base.frame_ms.median;
  Comparison out;
  for (const Series& b : before) {
    const auto match = std::find_if(after.begin(), after.end(), [&](const Series& a) { return a.name == b.name; });
    if (match == after.end()) {
      out.regions.push_back({.name = b.name, .base_median_ms = b.ms.median, .verdict = Verdict::removed});
    } else {
      out.regions.push_back(compare_one(b, *match, threshold, floor_ms));
    }
  }
  for (const Series& a : after) {
    const auto match = std::find_if(before.begin(), before.end(), [&](const Series& b) { return a.name == b.name; });
    if (match == before.end()) out.regions.push_back({.name = a.name, .new_median_ms = a.ms.median, .verdict = Verdict::added});
  }
  return out;
}

std::string to_table(const Comparison& comparison, double threshold) {
  char line[512];
  std::snprintf(line, sizeof line, "%-64s %10s %10s %8s %10s  %s (threshold %.0f %% and beyond the spread)\n",
                "region", "base ms", "new ms", "change", "spread ms", "verdict", threshold * 100.0);
  std::string out = line;
  for (const RegionComparison& r : comparison.regions) {
    std::snprintf(line, sizeof line, "%-64s %10.3f %10.3f %+7.1f%% %10.3f  %s\n", r.name.c_str(), r.base_median_ms,
                  r.new_median_ms, 100.0 * r.change, r.spread_ms, to_string(r.verdict));
    out += line;
  }
  return out;
}

}  // namespace vkloco::prof
