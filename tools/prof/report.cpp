#include "vkloco/prof/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "vkloco/error.hpp"

namespace vkloco::prof {
namespace {

// The name of a submission timed on the CPU: its outermost regions, or what it is when
// it named none.
std::string submission_label(const gpu::SubmissionSample& s) {
  std::string label;
  for (const gpu::RegionSample& r : s.regions) {
    if (r.depth != 0) continue;
    label += (label.empty() ? "" : " + ") + r.name;
  }
  return label.empty() ? "(submissions without a named region)" : label;
}

// Per region, per frame: the sum of its calls' times, its calls and invocations.
struct Accumulator {
  RegionReport report;
  std::vector<double> frame_ms;     // indexed by frame
  std::vector<int> frame_calls;
  gpu::Invocations invocations;
  bool counted = false;
};

class RegionTable {
 public:
  explicit RegionTable(std::size_t frames) : frames_(frames) {}

  void add(const std::string& name, const char* source, int depth, std::size_t frame, double ms,
           const std::optional<gpu::Invocations>& invocations) {
    const std::string key = std::string(source) + '\n' + name;
    auto [it, inserted] = index_.try_emplace(key, rows_.size());
    if (inserted) {
      rows_.push_back({.report = {.name = name, .source = source, .depth = depth},
                       .frame_ms = std::vector<double>(frames_, 0.0), .frame_calls = std::vector<int>(frames_, 0)});
    }
    Accumulator& a = rows_[it->second];
    a.frame_ms[frame] += ms;
    ++a.frame_calls[frame];
    if (invocations) {
      a.counted = true;
      a.invocations.vertex += invocations->vertex;
      a.invocations.fragment += invocations->fragment;
      a.invocations.compute += invocations->compute;
    }
  }

  std::vector<RegionReport> reports() const {
    std::vector<RegionReport> out;
    const double frames = double(std::max<std::size_t>(frames_, 1));
    for (const Accumulator& a : rows_) {
      RegionReport r = a.report;
      int calls = 0;
      for (int c : a.frame_calls) calls += c;
      r.calls_per_frame = double(calls) / frames;
      r.samples_ms = a.frame_ms;
      r.ms = quantiles(a.frame_ms);
      if (a.counted) {
        const auto per_frame = [&](std::uint64_t n) { return std::uint64_t(double(n) / frames); };
        r.invocations_per_frame = gpu::Invocations{.vertex = per_frame(a.invocations.vertex),
                                                   .fragment = per_frame(a.invocations.fragment),
                                                   .compute = per_frame(a.invocations.compute)};
      }
      out.push_back(std::move(r));
    }
    return out;
  }

 private:
  std::size_t frames_;
  std::map<std::string, std::size_t> index_;
  std::vector<Accumulator> rows_;
};

nlohmann::json quantiles_json(const Quantiles& q) {
  return {{"min", q.min}, {"median", q.median}, {"p95", q.p95}, {"max", q.max}};
}

// The field `key` of `object`, which must exist; `where` names the object for errors.
const nlohmann::json& field(const nlohmann::json& object, const char* key, const std::string& where) {
  if (!object.is_object() || !object.contains(key)) throw Error(where + ": no field \"" + key + "\"");
  return object.at(key);
}

double number(const nlohmann::json& object, const char* key, const std::string& where) {
  const nlohmann::json& value = field(object, key, where);
  if (!value.is_number()) throw Error(where + ": \"" + key + "\" must be a number");
  return value.get<double>();
}

std::string text(const nlohmann::json& object, const char* key, const std::string& where) {
  const nlohmann::json& value = field(object, key, where);
  if (!value.is_string()) throw Error(where + ": \"" + key + "\" must be a string");
  return value.get<std::string>();
}

Quantiles quantiles_from_json(const nlohmann::json& object, const char* key, const std::string& where) {
  const nlohmann::json& q = field(object, key, where);
  const std::string inner = where + "." + key;
  return {number(q, "min", inner), number(q, "median", inner), number(q, "p95", inner), number(q, "max", inner)};
}

std::vector<double> samples_from_json(const nlohmann::json& object, const char* key, const std::string& where) {
  const nlohmann::json& values = field(object, key, where);
  if (!values.is_array()) throw Error(where + ": \"" + key + "\" must be an array of numbers");
  std::vector<double> out;
  for (const nlohmann::json& v : values) {
    if (!v.is_number()) throw Error(where + ": \"" + key + "\" must be an array of numbers");
    out.push_back(v.get<double>());
  }
  return out;
}

std::string format(const char* pattern, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, pattern, value);
  return buf;
}

std::string invocations_text(const std::optional<gpu::Invocations>& n) {
  if (!n) return "-";
  std::string out;
  const auto add = [&](const char* what, std::uint64_t count) {
    if (count == 0) return;
    out += (out.empty() ? "" : " ") + std::string(what) + format("%.0f", double(count));
  };
  add("vs ", n->vertex);
  add("fs ", n->fragment);
  add("cs ", n->compute);
  return out.empty() ? "0" : out;
}

// A CSV field: quoted when it holds a comma or a quote.
std::string csv_field(const std::string& value) {
  if (value.find_first_of(",\"") == std::string::npos) return value;
  std::string out = "\"";
  for (char c : value) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

Quantiles quantiles(std::vector<double> values) {
  if (values.empty()) return {};
  std::sort(values.begin(), values.end());
  const auto rank = [&](double q) {
    const auto index = std::size_t(std::ceil(q * double(values.size())));
    return values[std::clamp<std::size_t>(index, 1, values.size()) - 1];
  };
  return {values.front(), rank(0.5), rank(0.95), values.back()};
}

Report summarize(const std::string& device, const std::vector<std::string>& warnings, int warmup,
                 const std::vector<FrameRecord>& frames) {
  Report report{.device = device, .warnings = warnings, .frames = int(frames.size()), .warmup = warmup};
  report.timing = frames.empty() ? "off" : std::string(gpu::to_string(frames.front().profile.timing));
  RegionTable table(frames.size());
  std::vector<double> record, submit, wait;
  std::size_t submissions = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const FrameRecord& frame = frames[f];
    report.frame_samples_ms.push_back(frame.wall_ms);
    double record_ms = 0.0, submit_ms = 0.0, wait_ms = 0.0;
    for (const gpu::SubmissionSample& s : frame.profile.submissions) {
      ++submissions;
      record_ms += s.record_ms, submit_ms += s.submit_ms, wait_ms += s.wait_ms;
      const bool timed = !s.regions.empty() && s.regions.front().gpu_ms.has_value();
      if (!timed) {
        table.add(submission_label(s), kFromSubmissions, 0, f, s.submit_ms + s.wait_ms, std::nullopt);
        continue;
      }
      for (const gpu::RegionSample& r : s.regions) {
        table.add(r.name, kFromTimestamps, r.depth, f, r.gpu_ms.value_or(0.0), r.invocations);
      }
    }
    record.push_back(record_ms), submit.push_back(submit_ms), wait.push_back(wait_ms);
  }
  report.submissions_per_frame = frames.empty() ? 0.0 : double(submissions) / double(frames.size());
  report.frame_ms = quantiles(report.frame_samples_ms);
  report.record_ms = quantiles(record), report.submit_ms = quantiles(submit), report.wait_ms = quantiles(wait);
  report.regions = table.reports();
  return report;
}

nlohmann::json to_json(const Report& report) {
  nlohmann::json regions = nlohmann::json::array();
  for (const RegionReport& r : report.regions) {
    nlohmann::json region = {{"name", r.name}, {"source", r.source}, {"depth", r.depth},
                             {"calls_per_frame", r.calls_per_frame}, {"gpu_ms", quantiles_json(r.ms)},
                             {"samples_ms", r.samples_ms}};
    if (r.invocations_per_frame) {
      region["invocations_per_frame"] = {{"vertex", r.invocations_per_frame->vertex},
                                         {"fragment", r.invocations_per_frame->fragment},
                                         {"compute", r.invocations_per_frame->compute}};
    }
    regions.push_back(std::move(region));
  }
  return {{"device", report.device},
          {"timing", report.timing},
          {"warnings", report.warnings},
          {"frames", report.frames},
          {"warmup", report.warmup},
          {"submissions_per_frame", report.submissions_per_frame},
          {"frame_ms", quantiles_json(report.frame_ms)},
          {"frame_samples_ms", report.frame_samples_ms},
          {"cpu_ms", {{"record", quantiles_json(report.record_ms)},
                      {"submit", quantiles_json(report.submit_ms)},
                      {"wait", quantiles_json(report.wait_ms)}}},
          {"regions", regions}};
}

Report report_from_json(const nlohmann::json& json, const std::string& source) {
  Report report;
  report.device = text(json, "device", source);
  report.timing = text(json, "timing", source);
  report.frames = int(number(json, "frames", source));
  report.warmup = int(number(json, "warmup", source));
  report.submissions_per_frame = number(json, "submissions_per_frame", source);
  report.frame_ms = quantiles_from_json(json, "frame_ms", source);
  report.frame_samples_ms = samples_from_json(json, "frame_samples_ms", source);
  const nlohmann::json& cpu = field(json, "cpu_ms", source);
  report.record_ms = quantiles_from_json(cpu, "record", source + ".cpu_ms");
  report.submit_ms = quantiles_from_json(cpu, "submit", source + ".cpu_ms");
  report.wait_ms = quantiles_from_json(cpu, "wait", source + ".cpu_ms");
  const nlohmann::json& regions = field(json, "regions", source);
  if (!regions.is_array()) throw Error(source + ": \"regions\" must be an array");
  for (std::size_t i = 0; i < regions.size(); ++i) {
    const std::string where = source + ": regions[" + std::to_string(i) + "]";
    const nlohmann::json& r = regions[i];
    RegionReport region{.name = text(r, "name", where), .source = text(r, "source", where),
                        .depth = int(number(r, "depth", where)),
                        .calls_per_frame = number(r, "calls_per_frame", where),
                        .ms = quantiles_from_json(r, "gpu_ms", where),
                        .samples_ms = samples_from_json(r, "samples_ms", where)};
    if (r.contains("invocations_per_frame")) {
      const nlohmann::json& n = r.at("invocations_per_frame");
      const std::string inner = where + ".invocations_per_frame";
      region.invocations_per_frame = gpu::Invocations{.vertex = std::uint64_t(number(n, "vertex", inner)),
                                                      .fragment = std::uint64_t(number(n, "fragment", inner)),
                                                      .compute = std::uint64_t(number(n, "compute", inner))};
    }
    report.regions.push_back(std::move(region));
  }
  return report;
}

std::string to_csv(const Report& report) {
  std::string out = "region,source,depth,calls_per_frame,min_ms,median_ms,p95_ms,max_ms,vertex_invocations,"
                    "fragment_invocations,compute_invocations\n";
  const auto row = [&](const std::string& name, const std::string& source, int depth, double calls,
                       const Quantiles& q, const std::optional<gpu::Invocations>& n) {
    out += csv_field(name) + "," + csv_field(source) + "," + std::to_string(depth) + "," + format("%.3f", calls) +
           "," + format("%.4f", q.min) + "," + format("%.4f", q.median) + "," + format("%.4f", q.p95) + "," +
           format("%.4f", q.max);
    for (const std::uint64_t count : {n ? n->vertex : 0, n ? n->fragment : 0, n ? n->compute : 0}) {
      out += "," + (n ? format("%.0f", double(count)) : std::string());
    }
    out += "\n";
  };
  row("frame", "cpu wall time", 0, 1.0, report.frame_ms, std::nullopt);
  for (const RegionReport& r : report.regions) row(r.name, r.source, r.depth, r.calls_per_frame, r.ms, r.invocations_per_frame);
  return out;
}

std::string to_table(const Report& report) {
  std::string out = "device: " + report.device + "\ntiming: " + report.timing + ", " +
                    std::to_string(report.frames) + " frames after " + std::to_string(report.warmup) +
                    " warm-up, " + format("%.1f", report.submissions_per_frame) + " submissions per frame\n";
  for (const std::string& w : report.warnings) out += "warning: " + w + "\n";
  char line[512];
  std::snprintf(line, sizeof line, "%-44s %-18s %6s %8s %8s %8s %8s  %s\n", "region (ms per frame)", "source", "calls",
                "min", "median", "p95", "max", "invocations per frame");
  out += line;
  const auto row = [&](const std::string& name, const std::string& source, double calls, const Quantiles& q,
                       const std::string& invocations) {
    std::snprintf(line, sizeof line, "%-44s %-18s %6.1f %8.3f %8.3f %8.3f %8.3f  %s\n", name.c_str(), source.c_str(),
                  calls, q.min, q.median, q.p95, q.max, invocations.c_str());
    out += line;
  };
  row("frame (wall)", "cpu", 1.0, report.frame_ms, "");
  row("  recording", "cpu", 1.0, report.record_ms, "");
  row("  submit calls", "cpu", 1.0, report.submit_ms, "");
  row("  waits", "cpu", 1.0, report.wait_ms, "");
  for (const RegionReport& r : report.regions) {
    row(std::string(std::size_t(2 * r.depth), ' ') + r.name, r.source, r.calls_per_frame, r.ms,
        invocations_text(r.invocations_per_frame));
  }
  return out;
}

}  // namespace vkloco::prof
