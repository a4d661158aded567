#include "vkloco/gpu/pipeline.hpp"

#include <optional>

#include "gpu_objects.hpp"
#include "vkloco/error.hpp"
#include "vkloco/shaders/embedded.hpp"

namespace vkloco::gpu {
namespace {

vk::DescriptorType to_vk(BindingType type) {
  switch (type) {
    case BindingType::storage_buffer: return vk::DescriptorType::eStorageBuffer;
    case BindingType::uniform_buffer: return vk::DescriptorType::eUniformBuffer;
    case BindingType::storage_image: return vk::DescriptorType::eStorageImage;
    case BindingType::sampled_image: return vk::DescriptorType::eCombinedImageSampler;
  }
  return vk::DescriptorType::eStorageBuffer;
}

vk::Format to_vk(VertexFormat format) {
  switch (format) {
    case VertexFormat::float32x2: return vk::Format::eR32G32Sfloat;
    case VertexFormat::float32x3: return vk::Format::eR32G32B32Sfloat;
    case VertexFormat::float32x4: return vk::Format::eR32G32B32A32Sfloat;
    case VertexFormat::uint32x1: return vk::Format::eR32Uint;
  }
  return vk::Format::eUndefined;
}

vk::CullModeFlags to_vk(CullMode cull) {
  switch (cull) {
    case CullMode::none: return vk::CullModeFlagBits::eNone;
    case CullMode::back: return vk::CullModeFlagBits::eBack;
    case CullMode::front: return vk::CullModeFlagBits::eFront;
  }
  return vk::CullModeFlagBits::eNone;
}

vk::raii::ShaderModule load_module(const Context::Impl& ctx, const std::string& name) {
  const auto words = shaders::spirv(name);
  return vk::raii::ShaderModule(ctx.device, vk::ShaderModuleCreateInfo{
      .codeSize = words.size_bytes(), .pCode = words.data()});
}

void create_layouts(Pipeline::Impl& p, const std::vector<BindingType>& bindings,
                    std::uint32_t push_constant_bytes, vk::ShaderStageFlags stages) {
  const Context::Impl& ctx = *p.context;
  if (push_constant_bytes > ctx.limits.maxPushConstantsSize) {
    throw Error(p.name + ": " + std::to_string(push_constant_bytes) +
                " bytes of push constants exceed the device's " +
                std::to_string(ctx.limits.maxPushConstantsSize));
  }
  p.bindings = bindings;
  p.push_constant_bytes = push_constant_bytes;
  p.stages = stages;
  std::vector<vk::DescriptorSetLayoutBinding> layout_bindings;
  for (std::uint32_t i = 0; i < bindings.size(); ++i) {
    layout_bindings.push_back({.binding = i, .descriptorType = to_vk(bindings[i]),
                               .descriptorCount = 1, .stageFlags = stages});
  }
  p.set_layout = vk::raii::DescriptorSetLayout(ctx.device, vk::DescriptorSetLayoutCreateInfo{
      .bindingCount = static_cast<std::uint32_t>(layout_bindings.size()),
      .pBindings = layout_bindings.data()});
  const vk::PushConstantRange range{.stageFlags = stages, .offset = 0, .size = push_constant_bytes};
  const vk::DescriptorSetLayout set_layout = *p.set_layout;
  p.layout = vk::raii::PipelineLayout(ctx.device, vk::PipelineLayoutCreateInfo{
      .setLayoutCount = 1,
      .pSetLayouts = &set_layout,
      .pushConstantRangeCount = push_constant_bytes > 0 ? 1u : 0u,
      .pPushConstantRanges = push_constant_bytes > 0 ? &range : nullptr});
}

template <class Create>
vk::raii::Pipeline create_or_explain(const std::string& name, Create&& create) {
  try {
    return create();
  } catch (const vk::SystemError& e) {
    throw Error("the GPU driver rejected pipeline " + name + ": " + e.what());
  }
}

}  // namespace

Pipeline Pipeline::create_compute(const Context& context, const ComputePipelineDesc& desc) {
  auto impl = std::make_shared<Impl>();
  impl->context = context.impl();
  impl->name = desc.shader;
  impl->bind_point = vk::PipelineBindPoint::eCompute;
  create_layouts(*impl, desc.bindings, desc.push_constant_bytes, vk::ShaderStageFlagBits::eCompute);
  const vk::raii::ShaderModule module = load_module(*impl->context, desc.shader);
  std::vector<vk::SpecializationMapEntry> entries;
  for (std::uint32_t i = 0; i < desc.specialization.size(); ++i) {
    entries.push_back({.constantID = i, .offset = i * 4u, .size = 4});
  }
  const vk::SpecializationInfo specialization{
      .mapEntryCount = static_cast<std::uint32_t>(entries.size()),
      .pMapEntries = entries.data(),
      .dataSize = desc.specialization.size() * 4,
      .pData = desc.specialization.data()};
  // Pinned subgroups: the fixed-order reductions give the same bits on every run, build
  // and driver version of a device only if each subgroup always has the same size.
  const vk::PipelineShaderStageRequiredSubgroupSizeCreateInfo subgroup_size{
      .requiredSubgroupSize = impl->context->info.pinned_subgroup_size};
  const vk::ComputePipelineCreateInfo info{
      .stage = {.pNext = &subgroup_size,
                .flags = vk::PipelineShaderStageCreateFlagBits::eRequireFullSubgroups,
                .stage = vk::ShaderStageFlagBits::eCompute, .module = *module, .pName = "main",
                .pSpecializationInfo = entries.empty() ? nullptr : &specialization},
      .layout = *impl->layout};
  impl->pipeline = create_or_explain(impl->name, [&] {
    return vk::raii::Pipeline(impl->context->device, nullptr, info);
  });
  return Pipeline(std::move(impl));
}

Pipeline Pipeline::create_graphics(const Context& context, const GraphicsPipelineDesc& desc) {
  auto impl = std::make_shared<Impl>();
  impl->context = context.impl();
  const bool has_geometry = !desc.geometry_shader.empty();
  impl->name = desc.vertex_shader + "+" + (has_geometry ? desc.geometry_shader + "+" : "") + desc.fragment_shader;
  impl->bind_point = vk::PipelineBindPoint::eGraphics;
  vk::ShaderStageFlags stages = vk::ShaderStageFlagBits::eVertex | vk::ShaderStageFlagBits::eFragment;
  if (has_geometry) stages |= vk::ShaderStageFlagBits::eGeometry;
  create_layouts(*impl, desc.bindings, desc.push_constant_bytes, stages);
  const vk::raii::ShaderModule vertex = load_module(*impl->context, desc.vertex_shader);
  const vk::raii::ShaderModule fragment = load_module(*impl->context, desc.fragment_shader);
  std::optional<vk::raii::ShaderModule> geometry;
  if (has_geometry) geometry.emplace(load_module(*impl->context, desc.geometry_shader));
  std::vector<vk::PipelineShaderStageCreateInfo> shader_stages{
      {.stage = vk::ShaderStageFlagBits::eVertex, .module = *vertex, .pName = "main"},
      {.stage = vk::ShaderStageFlagBits::eFragment, .module = *fragment, .pName = "main"}};
  if (geometry) {
    shader_stages.insert(shader_stages.begin() + 1,
                         {.stage = vk::ShaderStageFlagBits::eGeometry, .module = **geometry, .pName = "main"});
  }
  const vk::VertexInputBindingDescription vertex_binding{
      .binding = 0, .stride = desc.vertex_stride_bytes, .inputRate = vk::VertexInputRate::eVertex};
  std::vector<vk::VertexInputAttributeDescription> attributes;
  for (const VertexAttribute& a : desc.vertex_attributes) {
    attributes.push_back({.location = a.location, .binding = 0, .format = to_vk(a.format),
                          .offset = a.offset_bytes});
  }
  const vk::PipelineVertexInputStateCreateInfo vertex_input{
      .vertexBindingDescriptionCount = 1,
      .pVertexBindingDescriptions = &vertex_binding,
      .vertexAttributeDescriptionCount = static_cast<std::uint32_t>(attributes.size()),
      .pVertexAttributeDescriptions = attributes.data()};
  const vk::PipelineInputAssemblyStateCreateInfo assembly{
      .topology = vk::PrimitiveTopology::eTriangleList};
  const vk::PipelineViewportStateCreateInfo viewport{.viewportCount = 1, .scissorCount = 1};
  const vk::PipelineRasterizationStateCreateInfo raster{
      .polygonMode = vk::PolygonMode::eFill, .cullMode = to_vk(desc.cull),
      .frontFace = vk::FrontFace::eCounterClockwise, .lineWidth = 1.0f};
  const vk::PipelineMultisampleStateCreateInfo multisample{
      .rasterizationSamples = vk::SampleCountFlagBits::e1};
  const vk::PipelineDepthStencilStateCreateInfo depth{
      .depthTestEnable = desc.depth_format.has_value(),
      .depthWriteEnable = desc.depth_format.has_value(),
      .depthCompareOp = vk::CompareOp::eLess};
  const std::vector<vk::PipelineColorBlendAttachmentState> blend(
      desc.color_formats.size(),
      vk::PipelineColorBlendAttachmentState{
          .blendEnable = VK_FALSE,
          .colorWriteMask = vk::ColorComponentFlagBits::eR | vk::ColorComponentFlagBits::eG |
                            vk::ColorComponentFlagBits::eB | vk::ColorComponentFlagBits::eA});
  const vk::PipelineColorBlendStateCreateInfo color_blend{
      .attachmentCount = static_cast<std::uint32_t>(blend.size()), .pAttachments = blend.data()};
  const std::array dynamic_states{vk::DynamicState::eViewport, vk::DynamicState::eScissor};
  const vk::PipelineDynamicStateCreateInfo dynamic{
      .dynamicStateCount = static_cast<std::uint32_t>(dynamic_states.size()),
      .pDynamicStates = dynamic_states.data()};
  std::vector<vk::Format> color_formats;
  for (ImageFormat f : desc.color_formats) color_formats.push_back(gpu::to_vk(f));
  const vk::PipelineRenderingCreateInfo rendering{
      .colorAttachmentCount = static_cast<std::uint32_t>(color_formats.size()),
      .pColorAttachmentFormats = color_formats.data(),
      .depthAttachmentFormat = desc.depth_format ? gpu::to_vk(*desc.depth_format) : vk::Format::eUndefined};
  const vk::GraphicsPipelineCreateInfo info{
      .pNext = &rendering,
      .stageCount = static_cast<std::uint32_t>(shader_stages.size()),
      .pStages = shader_stages.data(),
      .pVertexInputState = &vertex_input,
      .pInputAssemblyState = &assembly,
      .pViewportState = &viewport,
      .pRasterizationState = &raster,
      .pMultisampleState = &multisample,
      .pDepthStencilState = &depth,
      .pColorBlendState = &color_blend,
      .pDynamicState = &dynamic,
      .layout = *impl->layout};
  impl->pipeline = create_or_explain(impl->name, [&] {
    return vk::raii::Pipeline(impl->context->device, nullptr, info);
  });
  return Pipeline(std::move(impl));
}

const std::string& Pipeline::name() const { return impl_->name; }

DescriptorSet DescriptorSet::create(const Context& context, const Pipeline& pipeline) {
  auto impl = std::make_shared<Impl>();
  impl->context = context.impl();
  impl->pipeline = pipeline.impl();  // keeps the set's layout alive
  const auto& bindings = impl->pipeline->bindings;
  std::vector<vk::DescriptorPoolSize> sizes;
  for (BindingType b : bindings) sizes.push_back({.type = to_vk(b), .descriptorCount = 1});
  impl->pool = vk::raii::DescriptorPool(impl->context->device, vk::DescriptorPoolCreateInfo{
      .flags = vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet,
      .maxSets = 1,
      .poolSizeCount = static_cast<std::uint32_t>(sizes.size()),
      .pPoolSizes = sizes.empty() ? nullptr : sizes.data()});
  const vk::DescriptorSetLayout layout = *impl->pipeline->set_layout;
  vk::raii::DescriptorSets sets(impl->context->device, vk::DescriptorSetAllocateInfo{
      .descriptorPool = *impl->pool, .descriptorSetCount = 1, .pSetLayouts = &layout});
  impl->set = std::move(sets.front());
  impl->bound.assign(bindings.size(), false);
  return DescriptorSet(std::move(impl));
}

namespace {

void check_binding(const DescriptorSet::Impl& set, std::uint32_t binding, bool is_image) {
  const auto& bindings = set.pipeline->bindings;
  if (binding >= bindings.size()) {
    throw Error(set.pipeline->name + ": binding " + std::to_string(binding) +
                " does not exist (the pipeline has " + std::to_string(bindings.size()) + ")");
  }
  const bool wants_image = bindings[binding] == BindingType::storage_image ||
                           bindings[binding] == BindingType::sampled_image;
  if (wants_image != is_image) {
    throw Error(set.pipeline->name + ": binding " + std::to_string(binding) + " expects " +
                (wants_image ? "an image" : "a buffer"));
  }
}

}  // namespace

DescriptorSet& DescriptorSet::bind(std::uint32_t binding, const Buffer& buffer) {
  check_binding(*impl_, binding, false);
  const vk::DescriptorBufferInfo info{.buffer = *buffer.impl()->buffer, .offset = 0,
                                      .range = VK_WHOLE_SIZE};
  impl_->context->device.updateDescriptorSets(
      vk::WriteDescriptorSet{.dstSet = *impl_->set, .dstBinding = binding, .descriptorCount = 1,
                             .descriptorType = to_vk(impl_->pipeline->bindings[binding]),
                             .pBufferInfo = &info},
      nullptr);
  impl_->bound[binding] = true;
  return *this;
}

DescriptorSet& DescriptorSet::bind(std::uint32_t binding, const Image& image) {
  check_binding(*impl_, binding, true);
  const vk::DescriptorImageInfo info{.sampler = *image.impl()->sampler,
                                     .imageView = *image.impl()->view,
                                     .imageLayout = vk::ImageLayout::eGeneral};
  impl_->context->device.updateDescriptorSets(
      vk::WriteDescriptorSet{.dstSet = *impl_->set, .dstBinding = binding, .descriptorCount = 1,
                             .descriptorType = to_vk(impl_->pipeline->bindings[binding]),
                             .pImageInfo = &info},
      nullptr);
  impl_->bound[binding] = true;
  return *this;
}

}  // namespace vkloco::gpu
