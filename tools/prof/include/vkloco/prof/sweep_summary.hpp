#pragma once
// `vkloco-prof run --sweep`: how each stage's cost grows with one parameter. A stage is a
// region with the tracked objects' names taken out ("icp <object> L0"), summed over the
// objects frame by frame, so that the objects sweep shows the cost of all of them.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "vkloco/plot/svg_plot.hpp"
#include "vkloco/prof/report.hpp"

namespace vkloco::prof {

// One value of the swept parameter and the run it gave.
struct SweepRun {
  double value = 0.0;
  Report report;
  std::vector<std::string> object_names;  // the tracked objects, as the regions name them
};

struct StageSeries {
  std::string name;  // "<object>" where an object's name was
  std::string source;
  std::vector<double> median_ms;  // per value: the median over frames of the per-frame sum; NaN where absent
};

struct SweepSummary {
  std::string parameter;
  std::vector<double> values;
  std::vector<double> frame_median_ms;
  std::vector<double> submissions_per_frame;
  std::vector<StageSeries> stages;  // in the order they first ran
};

SweepSummary summarize_sweep(const std::string& parameter, const std::vector<SweepRun>& runs);

// {"sweep", "values", "frame_median_ms", "submissions_per_frame", "stages": [{"name",
// "source", "median_ms": [...]}], "runs": [to_json(report) per value]}; NaN as null.
nlohmann::json to_json(const SweepSummary& summary, const std::vector<SweepRun>& runs);

// A row per stage, a column per value.
std::string to_table(const SweepSummary& summary);

// The frame's and each stage's median against the swept value (vkloco-prof --svg): the
// x axis named for the parameter, a gap where a stage did not run.
plot::LinePlot to_plot(const SweepSummary& summary, const std::string& device);

}  // namespace vkloco::prof
