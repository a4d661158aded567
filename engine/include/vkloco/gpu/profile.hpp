#pragma once
// What profiling collects: every submission of every CommandStream made from a profiling
// Context, with the named regions its recording opened (CommandStream::begin_region).
// The regions come from the engine's own instrumentation, so that a new kernel that names
// its region is profiled without touching vkloco-prof.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vkloco::gpu {

// How the regions of the submissions are timed while a Context profiles.
enum class ProfileTiming {
  off,          // regions cost one branch each; nothing is collected
  timestamps,   // GPU timestamp queries around each region, plus pipeline statistics
                // (invocations) where the device has them
  submissions,  // no queries: each submission's submit and wait, timed on the CPU
};

// "off", "timestamps" or "submissions".
std::string_view to_string(ProfileTiming timing);

// Shader invocations of a region (pipeline statistics queries).
struct Invocations {
  std::uint64_t vertex = 0;
  std::uint64_t fragment = 0;
  std::uint64_t compute = 0;
};

// One named region of a submitted recording.
struct RegionSample {
  std::string name;
  int depth = 0;  // 0 for a region opened outside any other, 1 inside one, ...
  // From the submission's first timestamp to this region's first and last; nullopt when
  // the submission was not timed with timestamps.
  std::optional<double> start_ms;
  std::optional<double> gpu_ms;
  std::optional<Invocations> invocations;  // outermost regions, where the device counts them
};

// One submit_and_wait() of a CommandStream.
struct SubmissionSample {
  double begin_ms = 0.0;   // CPU time of the submit call, from Context::start_profiling()
  double record_ms = 0.0;  // CPU time of recording it, begin() to end(); 0 when run again
  double submit_ms = 0.0;  // CPU time of the queue submit call
  double wait_ms = 0.0;    // CPU time waiting for its fence
  std::vector<RegionSample> regions;  // in the order they were opened
};

// What a Context collected since profiling started or was last taken
// (Context::take_profile).
struct Profile {
  ProfileTiming timing = ProfileTiming::off;
  std::vector<SubmissionSample> submissions;
};

}  // namespace vkloco::gpu
