#pragma once
// The per-frame pipeline `vkloco-prof run` profiles, as the mission loop runs it: the
// tracker (upload, captured pyramid, render, model pyramids, association + reduction per
// level and step), the object mask from the tracker's own id render, and the masked
// depth's rectification into the colour camera's pinhole (where the calibration has one
// and the device has shaderFloat64).

#include <memory>
#include <string>
#include <vector>

#include "profiled_input.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/track/tracker.hpp"

namespace vkloco::prof {

class ProfiledPipeline {
 public:
  // Sets up every stage. A stage recorded once (the ICP steps at the first frame, the
  // rectification here) keeps the regions of the profiling in force then. `notes` gets
  // a line for each stage left out.
  static ProfiledPipeline create(const gpu::Context& context, const ProfiledInput& input,
                                 const track::TrackerOptions& options, int mask_margin_px,
                                 std::vector<std::string>& notes);
  ~ProfiledPipeline();
  ProfiledPipeline(ProfiledPipeline&&) noexcept;
  ProfiledPipeline& operator=(ProfiledPipeline&&) noexcept;

  // Runs every stage on depth frame `frame` of the input.
  void run_frame(std::size_t frame);

 private:
  struct State;
  explicit ProfiledPipeline(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace vkloco::prof
