#pragma once
// The Vulkan instance, the chosen device and its queue. Every other GPU object is made
// from a Context and keeps the device alive for as long as it lives.

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vkloco/error.hpp"
#include "vkloco/gpu/device_selection.hpp"
#include "vkloco/gpu/profile.hpp"

namespace vkloco::gpu {

// How Context::create chooses the device and the validation layer.
struct ContextOptions {
  // Empty: VKLOCO_DEVICE if set, else the default choice of choose_device().
  std::string device_selector;
  // Khronos validation layer; unset: VKLOCO_VALIDATION (1/0) if set, else on in debug
  // builds. Asking for it without the layer installed is an error.
  std::optional<bool> validation;
  // A test seam: the device behaves as one whose queue has no timestamps
  // (timestampValidBits 0, in device().limits too), as some do.
  bool without_timestamps = false;
  // A profiling seam: grid-stride kernels run at most this many 256-wide workgroups
  // (grid_stride_groups()); 0, the device's choice. Reductions' bits follow the count.
  std::uint32_t grid_workgroups = 0;
};

// The device was lost (VK_ERROR_DEVICE_LOST: a GPU reset, a driver crash, work the
// driver killed): every object made from its Context is unusable from then on, and each
// later submission throws this again at once. Make a new Context and the GPU objects
// anew (track::Tracker::recreate keeps the tracker's objects and last good poses).
class DeviceLost : public Error {
 public:
  using Error::Error;
};

// A submission the device refused (out of memory, a driver error) with the device still
// usable: the work of that submission was not done.
class SubmissionFailed : public Error {
 public:
  using Error::Error;
};

// Faults a test can make a context's submissions give (Context::inject_fault), as real
// devices give them rarely.
enum class InjectedFault {
  submission_fails,  // one submission throws SubmissionFailed; the device stays usable
  device_lost,       // the device is lost: DeviceLost, then and at every later submission
};

// A message the validation layer reported at warning or error severity.
struct ValidationMessage {
  bool is_error = false;
  std::string id;
  std::string text;
};

// The Vulkan instance, the chosen device and its queue, shared by every GPU object made
// from it.
class Context {
 public:
  struct Impl;

  // Creates the instance and the logical device; throws vkloco::Error when the loader,
  // the device or a required feature is missing.
  static Context create(const ContextOptions& options = {});

  // The chosen device's description.
  const DeviceInfo& device() const;
  // Whether the Khronos validation layer is on.
  bool validation_enabled() const;
  // The options it was made with.
  const ContextOptions& options() const;
  // Warnings and errors reported by the validation layer so far.
  std::vector<ValidationMessage> validation_messages() const;
  // Blocks until the device is idle.
  void wait_idle() const;

  // A test seam: after `successful_submissions` more submissions (command streams' and
  // set-up copies'), the next one fails as `fault` says, without reaching the device.
  void inject_fault(InjectedFault fault, int successful_submissions = 0) const;
  // Whether the device was lost (really or by inject_fault): the context is unusable.
  bool device_lost() const;
  // A new context made with this one's options (the same device, if it is back), for
  // after DeviceLost. Throws vkloco::Error as create() does.
  Context recreated() const;

  // How many 256-wide workgroups a grid-stride kernel over `items` should use: on a GPU
  // enough to fill it; on a CPU driver a few (4), because lavapipe pays a large fixed
  // cost per workgroup of a kernel with shared memory and a barrier (measured: an ICP
  // step at 512 x 512 took 3 ms with 2 groups, 10 ms with 128, 34 ms with 512). A
  // function of the device and the count only, never of the environment (LP_NUM_THREADS,
  // cores), so that fixed-order reductions give the same bits everywhere. At most
  // ContextOptions::grid_workgroups where that is set.
  std::uint32_t grid_stride_groups(std::uint32_t items) const;

  // Starts collecting every submission of every command stream of this context, with its
  // named regions (profile.hpp), timed by `timing`; timestamps on a device without them
  // fall back to submissions. Regions are those of recordings begun from now on: a
  // recording made once at set-up must be made after this call. Returns the timing used.
  ProfileTiming start_profiling(ProfileTiming timing) const;
  // Stops collecting; regions then cost one branch each again.
  void stop_profiling() const;
  // The timing of the current profile (off when not profiling).
  ProfileTiming profile_timing() const;
  // What was collected since profiling started or since the last call, which it clears.
  Profile take_profile() const;

  // For engine/gpu's own types, which share the device.
  explicit Context(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
  // The shared device, for the same types.
  const std::shared_ptr<Impl>& impl() const { return impl_; }

 private:
  std::shared_ptr<Impl> impl_;
};

// Every physical device the loader reports, usable or not (for `vkloco devices`).
// Throws vkloco::Error when there is no Vulkan loader.
std::vector<DeviceInfo> list_devices();

}  // namespace vkloco::gpu
