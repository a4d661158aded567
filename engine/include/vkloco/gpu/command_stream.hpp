#pragma once
// Records GPU work into one command buffer, submits it and waits. Synchronization is
// explicit: work that reads what earlier work wrote needs a barrier() between them.
// Named regions are timed with GPU timestamps, always or only while the context profiles
// (Context::start_profiling, profile.hpp).

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vkloco/gpu/buffer.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/gpu/image.hpp"
#include "vkloco/gpu/pipeline.hpp"

namespace vkloco::gpu {

// Pipeline stages a barrier orders; combine with |.
enum class Stage : std::uint32_t {
  compute = 1u << 0,
  transfer = 1u << 1,
  graphics = 1u << 2,  // vertex input, shaders and attachments of a render pass
  host = 1u << 3,
  indirect = 1u << 4,  // the reading of dispatch_indirect()'s arguments
};
// Both stages, for a barrier between several.
constexpr Stage operator|(Stage a, Stage b) {
  return static_cast<Stage>(static_cast<std::uint32_t>(a) | static_cast<std::uint32_t>(b));
}

// The GPU time of one named region of a recording, from its timestamp queries.
struct RegionTime {
  std::string name;
  double ms = 0.0;
};

// When a stream's named regions are timed.
enum class RegionTiming {
  // Only while the context profiles (Context::start_profiling), as it says; otherwise a
  // region costs one branch.
  when_profiling,
  // With timestamps on every submission (region_times()), where the device has them, and
  // as the context says while it profiles.
  always,
};

// A pixel rectangle [x, x + width) x [y, y + height).
struct Rect {
  std::uint32_t x = 0, y = 0, width = 0, height = 0;
};

// The images a render pass draws into, and their clear values.
struct RenderTarget {
  std::vector<const Image*> color;
  std::vector<std::array<float, 4>> clear_color;  // one per colour image
  const Image* depth = nullptr;
  float clear_depth = 1.0f;
  // Only this part of the images is cleared and drawn (default: all of them).
  std::optional<Rect> area;
};

// A recording of GPU commands on the context's queue: copies, dispatches, draws and
// the barriers between them, with named timed regions; recorded once, submitted as often
// as needed.
class CommandStream {
 public:
  struct Impl;

  // `max_regions` bounds the named regions of one recording.
  static CommandStream create(const Context& context, std::uint32_t max_regions = 64,
                              RegionTiming timing = RegionTiming::when_profiling);

  // Starts a new recording; the previous one must have been submitted and waited for.
  void begin();

  // Makes the writes of stage `from` visible to the reads and writes of stage `to`.
  void barrier(Stage from, Stage to);

  // Copies `size_bytes` between buffers, at the given offsets.
  void copy(const Buffer& src, const Buffer& dst, std::size_t size_bytes,
            std::size_t src_offset_bytes = 0, std::size_t dst_offset_bytes = 0);
  // Whole-image copies between a row-major buffer of the image's size and the image.
  void copy(const Buffer& src, const Image& dst);
  void copy(const Image& src, const Buffer& dst);  // the whole image into the buffer
  // Copies `rect` of an image into a row-major buffer of the image's size, at the same
  // pixels; the rest of the buffer is left as it was.
  void copy(const Image& src, const Buffer& dst, const Rect& rect);
  // Sets every 32-bit word of `dst` to `value`.
  void fill(const Buffer& dst, std::uint32_t value);

  // Runs a compute pipeline over groups_x x groups_y x groups_z workgroups with `set` bound
  // and `push_constants` pushed.
  void dispatch(const Pipeline& pipeline, const DescriptorSet& set,
                std::span<const std::byte> push_constants, std::uint32_t groups_x,
                std::uint32_t groups_y = 1, std::uint32_t groups_z = 1);
  // dispatch() with one push-constant struct.
  template <class T>
  void dispatch(const Pipeline& pipeline, const DescriptorSet& set, const T& push_constants,
                std::uint32_t groups_x, std::uint32_t groups_y = 1, std::uint32_t groups_z = 1) {
    dispatch(pipeline, set, std::as_bytes(std::span(&push_constants, 1)), groups_x, groups_y,
             groups_z);
  }

  // dispatch() with the workgroup counts read by the GPU from `args` at `offset_bytes` (three
  // uint32, as VkDispatchIndirectCommand), so that earlier GPU work can set them: zero
  // workgroups skip the dispatch. Work that writes them needs a barrier to Stage::indirect.
  void dispatch_indirect(const Pipeline& pipeline, const DescriptorSet& set,
                         std::span<const std::byte> push_constants, const Buffer& args,
                         std::size_t offset_bytes = 0);
  template <class T>
  void dispatch_indirect(const Pipeline& pipeline, const DescriptorSet& set, const T& push_constants,
                         const Buffer& args, std::size_t offset_bytes = 0) {
    dispatch_indirect(pipeline, set, std::as_bytes(std::span(&push_constants, 1)), args, offset_bytes);
  }

  // Starts drawing into `target` (dynamic rendering), clearing it.
  void begin_rendering(const RenderTarget& target);
  // Draws `index_count` indices of `indices_u32` from `first_index` with `vertices` bound.
  void draw_indexed(const Pipeline& pipeline, const DescriptorSet* set,
                    std::span<const std::byte> push_constants, const Buffer& vertices,
                    const Buffer& indices_u32, std::uint32_t index_count, std::uint32_t first_index = 0);
  // Ends the render pass begin_rendering() started.
  void end_rendering();

  // Opens a named region: the commands until end_region() are timed together
  // (region_times(), and the context's profile) when the stream's RegionTiming and the
  // context's profiling say so. Regions nest; every stage of the engine names its own,
  // so that profiling needs no list of them. The name is copied only when the region is
  // timed: a frame that is not profiled does not allocate for it.
  void begin_region(std::string_view name);
  // Closes the region begin_region() opened last.
  void end_region();

  // Ends the recording without running it; submit_and_wait() then runs it, as often as
  // needed (work recorded once at set-up).
  void end();

  // Ends the recording (if still open), submits it, waits (bounded: a device that does
  // not finish in time is an error, not a hang) and reads the region timestamps. Called
  // again without begin(), it runs the same recording again: per-iteration work whose
  // inputs change only in host-written buffers is recorded once.
  void submit_and_wait();
  // Times of the regions of the last submitted recording, in recording order, when it was
  // timed with timestamps.
  const std::vector<RegionTime>& region_times() const;

 private:
  explicit CommandStream(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<Impl> impl_;
};

}  // namespace vkloco::gpu
