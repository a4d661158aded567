#pragma once
// Compute and graphics pipelines from embedded SPIR-V (shaders/, by module name), and
// the descriptor sets that bind buffers and images to them. Each pipeline has one
// descriptor set (set 0) whose bindings 0..n-1 are declared in order.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vkloco/gpu/buffer.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/gpu/image.hpp"

namespace vkloco::gpu {

// What a descriptor binding of a pipeline holds.
enum class BindingType { storage_buffer, uniform_buffer, storage_image, sampled_image };

// A compute pipeline: an embedded shader and its bindings, in binding order.
struct ComputePipelineDesc {
  std::string shader;  // module name, e.g. "gpu/reduce_sum_partials.comp"
  std::vector<BindingType> bindings;
  std::uint32_t push_constant_bytes = 0;
  // Values of specialization constants 0..n-1 (e.g. a workgroup size chosen at run time).
  std::vector<std::uint32_t> specialization;
};

// The format of one vertex attribute.
enum class VertexFormat { float32x2, float32x3, float32x4, uint32x1 };

// One attribute of the interleaved vertex buffer.
struct VertexAttribute {
  std::uint32_t location = 0;
  VertexFormat format = VertexFormat::float32x3;
  std::uint32_t offset_bytes = 0;
};

// Which triangles a graphics pipeline discards by their winding.
enum class CullMode { none, back, front };

// A graphics pipeline: embedded shaders, vertex layout, bindings and render state.
struct GraphicsPipelineDesc {
  std::string vertex_shader;
  std::string geometry_shader;  // optional
  std::string fragment_shader;
  std::vector<BindingType> bindings;  // visible to every stage
  std::uint32_t push_constant_bytes = 0;
  std::uint32_t vertex_stride_bytes = 0;
  std::vector<VertexAttribute> vertex_attributes;
  std::vector<ImageFormat> color_formats;
  std::optional<ImageFormat> depth_format;  // depth test LESS and write when set
  CullMode cull = CullMode::none;
};

// A compiled compute or graphics pipeline and its layout, owned: copies share it.
class Pipeline {
 public:
  struct Impl;

  // Throws vkloco::Error if the shader is not embedded or the driver rejects it.
  static Pipeline create_compute(const Context& context, const ComputePipelineDesc& desc);
  // Throws vkloco::Error as create_compute does.
  static Pipeline create_graphics(const Context& context, const GraphicsPipelineDesc& desc);

  // The pipeline's shader name, for messages and timings.
  const std::string& name() const;
  // For engine/gpu's own types.
  const std::shared_ptr<Impl>& impl() const { return impl_; }

 private:
  explicit Pipeline(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<Impl> impl_;
};

// The resources bound to one pipeline's set 0. Bind every binding before the first use;
// a binding may be re-pointed while no submitted command uses the set.
class DescriptorSet {
 public:
  struct Impl;

  // A set with the layout of `pipeline`'s bindings; bind each before use.
  static DescriptorSet create(const Context& context, const Pipeline& pipeline);

  // Binds `buffer` or `image` at `binding`; returns the set, so bindings chain.
  DescriptorSet& bind(std::uint32_t binding, const Buffer& buffer);
  DescriptorSet& bind(std::uint32_t binding, const Image& image);  // an image at `binding`

  // For engine/gpu's own types.
  const std::shared_ptr<Impl>& impl() const { return impl_; }

 private:
  explicit DescriptorSet(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
  std::shared_ptr<Impl> impl_;
};

}  // namespace vkloco::gpu
