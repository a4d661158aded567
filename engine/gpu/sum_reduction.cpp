#include "vkloco/gpu/sum_reduction.hpp"

#include "vkloco/error.hpp"

namespace vkloco::gpu {

SumReduction::SumReduction(Pipeline partials, Pipeline final_pass, DescriptorSet partial_set,
                           DescriptorSet final_set, Buffer partial_buffer, Buffer total_buffer,
                           std::uint32_t count, std::uint32_t groups)
    : partials_(std::move(partials)),
      final_(std::move(final_pass)),
      partial_set_(std::move(partial_set)),
      final_set_(std::move(final_set)),
      partial_buffer_(std::move(partial_buffer)),
      total_buffer_(std::move(total_buffer)),
      count_(count),
      groups_(groups) {}

SumReduction SumReduction::create(const Context& context, const Buffer& input, std::uint32_t count) {
  if (std::size_t{count} * sizeof(float) > input.size_bytes()) {
    throw Error("sum of " + std::to_string(count) + " floats over a buffer of " +
                std::to_string(input.size_bytes()) + " bytes");
  }
  const std::vector bindings{BindingType::storage_buffer, BindingType::storage_buffer};
  Pipeline partials = Pipeline::create_compute(
      context, {.shader = "gpu/reduce_sum_partials.comp", .bindings = bindings,
                .push_constant_bytes = sizeof(std::uint32_t)});
  Pipeline final_pass = Pipeline::create_compute(
      context, {.shader = "gpu/reduce_sum_final.comp", .bindings = bindings,
                .push_constant_bytes = sizeof(std::uint32_t)});
  const std::uint32_t groups = context.grid_stride_groups(count);
  Buffer partial_buffer = Buffer::create(context, groups * sizeof(float), BufferKind::device);
  Buffer total_buffer = Buffer::create(context, sizeof(float), BufferKind::readback);
  DescriptorSet partial_set = DescriptorSet::create(context, partials);
  partial_set.bind(0, input).bind(1, partial_buffer);
  DescriptorSet final_set = DescriptorSet::create(context, final_pass);
  final_set.bind(0, partial_buffer).bind(1, total_buffer);
  return SumReduction(std::move(partials), std::move(final_pass), std::move(partial_set),
                      std::move(final_set), std::move(partial_buffer), std::move(total_buffer),
                      count, groups);
}

void SumReduction::record(CommandStream& stream) const {
  stream.dispatch(partials_, partial_set_, count_, groups_);
  stream.barrier(Stage::compute, Stage::compute);
  stream.dispatch(final_, final_set_, groups_, 1);
}

float SumReduction::result() const {
  float total = 0.0f;
  total_buffer_.download_span(std::span(&total, 1));
  return total;
}

}  // namespace vkloco::gpu
