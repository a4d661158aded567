#include <string>
#include <vector>

#include "vkloco/gpu/device_selection.hpp"

namespace vkloco::gpu {

std::vector<std::string> timing_warnings(const DeviceInfo& device) {
  constexpr const char* kFallback = "vkloco-prof will time per submission on the CPU";
  if (device.limits.timestamp_valid_bits == 0) {
    return {device.name + " has no timestamps on its graphics and compute queue (timestampValidBits 0): " +
            kFallback};
  }
  // lavapipe executes a submission's commands one after another on the host threads, so
  // the time between two timestamps is that of serialized work, not of a GPU that
  // overlaps kernels: per-region figures there do not add up to what a GPU would show.
  if (device.type == DeviceType::cpu) {
    return {device.name + " is a CPU device: its timestamps measure serialized work, not overlapped GPU execution; " +
            kFallback};
  }
  return {};
}

ProfileTiming default_profile_timing(const DeviceInfo& device) {
  return timing_warnings(device).empty() ? ProfileTiming::timestamps : ProfileTiming::submissions;
}

std::string_view to_string(ProfileTiming timing) {
  switch (timing) {
    case ProfileTiming::off: return "off";
    case ProfileTiming::timestamps: return "timestamps";
    case ProfileTiming::submissions: return "submissions";
  }
  return "?";
}

}  // namespace vkloco::gpu
