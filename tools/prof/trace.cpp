#include "vkloco/prof/trace.hpp"

#include <algorithm>

namespace vkloco::prof {
namespace {

constexpr int kProcess = 1;
constexpr int kFramesTrack = 1;
constexpr int kSubmissionsTrack = 2;
constexpr int kFirstRegionTrack = 3;  // + the region's depth

nlohmann::json track_name(int track, const std::string& name) {
  return {{"name", "thread_name"}, {"ph", "M"}, {"pid", kProcess}, {"tid", track}, {"args", {{"name", name}}}};
}

// A complete event ("X"): times in microseconds, as the format wants.
nlohmann::json span(const std::string& name, const char* category, int track, double begin_ms, double duration_ms,
                    nlohmann::json args) {
  return {{"name", name}, {"cat", category}, {"ph", "X"}, {"pid", kProcess}, {"tid", track},
          {"ts", begin_ms * 1e3}, {"dur", std::max(duration_ms, 0.0) * 1e3}, {"args", std::move(args)}};
}

}  // namespace

nlohmann::json chrome_trace(const std::string& device, const std::vector<FrameRecord>& frames) {
  nlohmann::json events = nlohmann::json::array();
  events.push_back({{"name", "process_name"}, {"ph", "M"}, {"pid", kProcess}, {"args", {{"name", "vkloco-prof: " + device}}}});
  events.push_back(track_name(kFramesTrack, "frames (CPU)"));
  events.push_back(track_name(kSubmissionsTrack, "submit and wait (CPU)"));
  int deepest = -1;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const FrameRecord& frame = frames[f];
    events.push_back(span("frame " + std::to_string(f), "frame", kFramesTrack, frame.begin_ms, frame.wall_ms,
                          {{"submissions", frame.profile.submissions.size()}}));
    for (const gpu::SubmissionSample& s : frame.profile.submissions) {
      std::string label;
      for (const gpu::RegionSample& r : s.regions) {
        if (r.depth == 0) label += (label.empty() ? "" : " + ") + r.name;
      }
      events.push_back(span(label.empty() ? "submission" : label, "submission", kSubmissionsTrack, s.begin_ms,
                            s.submit_ms + s.wait_ms,
                            {{"record_ms", s.record_ms}, {"submit_ms", s.submit_ms}, {"wait_ms", s.wait_ms}}));
      for (const gpu::RegionSample& r : s.regions) {
        if (!r.gpu_ms || !r.start_ms) continue;
        nlohmann::json args = {{"gpu_ms", *r.gpu_ms}};
        if (r.invocations) {
          args["vertex_invocations"] = r.invocations->vertex;
          args["fragment_invocations"] = r.invocations->fragment;
          args["compute_invocations"] = r.invocations->compute;
        }
        deepest = std::max(deepest, r.depth);
        events.push_back(span(r.name, "gpu region", kFirstRegionTrack + r.depth, s.begin_ms + s.submit_ms + *r.start_ms,
                              *r.gpu_ms, std::move(args)));
      }
    }
  }
  for (int d = 0; d <= deepest; ++d) {
    events.push_back(track_name(kFirstRegionTrack + d, d == 0 ? "GPU regions" : "GPU regions, nested " + std::to_string(d)));
  }
  return {{"traceEvents", events}, {"displayTimeUnit", "ms"}, {"otherData", {{"device", device}}}};
}

}  // namespace vkloco::prof
