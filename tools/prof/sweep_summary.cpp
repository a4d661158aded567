#include "vkloco/prof/sweep_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace vkloco::prof {
namespace {

// `name` with every object name replaced by "<object>", longest names first so that
// "bobbin#2" is not read as "bobbin" and "#2".
std::string stage_of(std::string name, std::vector<std::string> objects) {
  std::sort(objects.begin(), objects.end(), [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
  for (const std::string& object : objects) {
    if (object.empty()) continue;
    for (std::size_t at = name.find(object); at != std::string::npos; at = name.find(object, at + 8)) {
      name.replace(at, object.size(), "<object>");
    }
  }
  return name;
}

nlohmann::json numbers(const std::vector<double>& values) {
  nlohmann::json out = nlohmann::json::array();
  for (double v : values) out.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr));
  return out;
}

}  // namespace

SweepSummary summarize_sweep(const std::string& parameter, const std::vector<SweepRun>& runs) {
  SweepSummary summary{.parameter = parameter};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t v = 0; v < runs.size(); ++v) {
    const Report& report = runs[v].report;
    summary.values.push_back(runs[v].value);
    summary.frame_median_ms.push_back(report.frame_ms.median);
    summary.submissions_per_frame.push_back(report.submissions_per_frame);
    // Per stage, the per-frame sums over the regions it gathers.
    std::vector<std::pair<std::string, std::vector<double>>> sums;
    std::vector<std::string> sources;
    for (const RegionReport& r : report.regions) {
      const std::string name = stage_of(r.name, runs[v].object_names);
      auto it = std::find_if(sums.begin(), sums.end(), [&](const auto& s) { return s.first == name; });
      if (it == sums.end()) {
        sums.push_back({name, std::vector<double>(r.samples_ms.size(), 0.0)});
        sources.push_back(r.source);
        it = sums.end() - 1;
      }
      for (std::size_t f = 0; f < r.samples_ms.size() && f < it->second.size(); ++f) it->second[f] += r.samples_ms[f];
    }
    for (std::size_t i = 0; i < sums.size(); ++i) {
      auto stage = std::find_if(summary.stages.begin(), summary.stages.end(),
                                [&](const StageSeries& s) { return s.name == sums[i].first && s.source == sources[i]; });
      if (stage == summary.stages.end()) {
        summary.stages.push_back({sums[i].first, sources[i], std::vector<double>(runs.size(), nan)});
        stage = summary.stages.end() - 1;
      }
      stage->median_ms[v] = quantiles(sums[i].second).median;
    }
  }
  return summary;
}

nlohmann::json to_json(const SweepSummary& summary, const std::vector<SweepRun>& runs) {
  nlohmann::json stages = nlohmann::json::array();
  for (const StageSeries& s : summary.stages) {
    stages.push_back({{"name", s.name}, {"source", s.source}, {"median_ms", numbers(s.median_ms)}});
  }
  nlohmann::json reports = nlohmann::json::array();
  for (const SweepRun& run : runs) reports.push_back(to_json(run.report));
  return {{"sweep", summary.parameter},
          {"values", summary.values},
          {"frame_median_ms", numbers(summary.frame_median_ms)},
          {"submissions_per_frame", summary.submissions_per_frame},
          {"stages", stages},
          {"runs", reports}};
}

std::string to_table(const SweepSummary& summary) {
  char cell[128];
  std::string out;
  std::snprintf(cell, sizeof cell, "%-44s", ("median ms per frame, " + summary.parameter).c_str());
  out += cell;
  for (double v : summary.values) {
    std::snprintf(cell, sizeof cell, " %9g", v);
    out += cell;
  }
  out += "\n";
  const auto row = [&](const std::string& name, const std::vector<double>& values, const char* format) {
    std::snprintf(cell, sizeof cell, "%-44s", name.c_str());
    out += cell;
    for (double v : values) {
      if (std::isfinite(v)) {
        std::snprintf(cell, sizeof cell, format, v);
      } else {
        std::snprintf(cell, sizeof cell, " %9s", "-");
      }
      out += cell;
    }
    out += "\n";
  };
  row("frame (wall)", summary.frame_median_ms, " %9.2f");
  row("submissions per frame", summary.submissions_per_frame, " %9.1f");
  for (const StageSeries& s : summary.stages) row(s.name, s.median_ms, " %9.3f");
  return out;
}

namespace {

// What the sweep's values are, with their unit (sweep_points.cpp).
std::string value_label(const std::string& parameter) {
  if (parameter == "levels") return "pyramid levels";
  if (parameter == "iterations") return "ICP iterations per level (early stop off)";
  if (parameter == "objects") return "tracked objects";
  if (parameter == "resolution") return "depth image width (px)";
  if (parameter == "triangles") return "triangles of the tracked model";
  if (parameter == "workgroup") return "workgroups of a grid-stride kernel";
  return parameter;
}

}  // namespace

plot::LinePlot to_plot(const SweepSummary& summary, const std::string& device) {
  // Matplotlib's ten colours, which stay apart in print and for most colour blindness.
  static const std::vector<std::string> kColors{"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                                "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  plot::LinePlot out{.title = "vkloco-prof --sweep " + summary.parameter + " on " + device,
                     .x_label = value_label(summary.parameter),
                     .y_label = "median per frame (ms)",
                     .series = {},
                     .bands = {},
                     .levels = {}};
  out.series.push_back({.label = "frame (wall)", .color = "#000000", .x = summary.values,
                        .value = summary.frame_median_ms});
  for (std::size_t i = 0; i < summary.stages.size(); ++i) {
    const StageSeries& stage = summary.stages[i];
    out.series.push_back({.label = stage.name, .color = kColors[i % kColors.size()], .x = summary.values,
                          .value = stage.median_ms});
  }
  return out;
}

}  // namespace vkloco::prof
