#pragma once
// A float sum over a device buffer with the two-pass fixed-order reduction of DESIGN.md
// (shaders/include/reduction.glsl): bit-identical from run to run on a given device.

#include <cstdint>

#include "vkloco/gpu/buffer.hpp"
#include "vkloco/gpu/command_stream.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/gpu/pipeline.hpp"

namespace vkloco::gpu {

// The fixed-order two-pass float sum on the GPU (shaders/gpu/reduce_sum_*.comp): the same
// bits on every run of a device.
class SumReduction {
 public:
  // Sums the first `count` floats of `input` (a device buffer).
  static SumReduction create(const Context& context, const Buffer& input, std::uint32_t count);

  // Records both passes into `stream`; the sum is in result() after submit_and_wait().
  void record(CommandStream& stream) const;
  // The sum the last submitted record() computed.
  float result() const;

 private:
  SumReduction(Pipeline partials, Pipeline final_pass, DescriptorSet partial_set,
               DescriptorSet final_set, Buffer partial_buffer, Buffer total_buffer,
               std::uint32_t count, std::uint32_t groups);
  Pipeline partials_;
  Pipeline final_;
  DescriptorSet partial_set_;
  DescriptorSet final_set_;
  Buffer partial_buffer_;
  Buffer total_buffer_;
  std::uint32_t count_;
  std::uint32_t groups_;  // first-pass workgroups: fixed, so the order of additions is
};

}  // namespace vkloco::gpu
