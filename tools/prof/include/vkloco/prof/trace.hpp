#pragma once
// The profiled frames as a Chrome trace (the trace event format's JSON object), which
// ui.perfetto.dev and chrome://tracing open: a track of frames, one of submissions (CPU:
// submit and wait) and one per nesting depth of GPU regions. GPU regions are placed from
// their submission's submit call on, by their timestamps' offsets from its first one: the
// GPU clock is not calibrated against the CPU's, so their start is that of the
// submission, not the GPU's.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "vkloco/prof/report.hpp"

namespace vkloco::prof {

// {"traceEvents": [...], "displayTimeUnit": "ms", "otherData": {"device": ...}}.
nlohmann::json chrome_trace(const std::string& device, const std::vector<FrameRecord>& frames);

}  // namespace vkloco::prof
