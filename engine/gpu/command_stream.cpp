#include "vkloco/gpu/command_stream.hpp"

#include <cassert>
#include <chrono>

#include "gpu_objects.hpp"
#include "vkloco/error.hpp"

namespace vkloco::gpu {

using Clock = std::chrono::steady_clock;

struct CommandStream::Impl {
  std::shared_ptr<Context::Impl> context;
  std::uint32_t max_regions = 0;
  vk::raii::CommandPool pool = nullptr;
  vk::raii::CommandBuffer commands = nullptr;
  vk::raii::Fence fence = nullptr;
  vk::raii::QueryPool queries = nullptr;
  bool recording = false;
  bool recorded = false;  // a finished recording that submit_and_wait() may run again
  bool rendering = false;
  // What draw_indexed() last bound inside the current rendering: lavapipe re-validates its
  // whole graphics state on each bind, which costs more than a small draw.
  struct Bound {
    const void* pipeline = nullptr;
    const void* set = nullptr;
    const void* vertices = nullptr;
    const void* indices = nullptr;
  } bound;
  RegionTiming region_timing = RegionTiming::when_profiling;
  vk::raii::QueryPool statistics = nullptr;  // pipeline statistics, one per region at most
  // How the current recording's regions are timed, decided at begin().
  ProfileTiming timing = ProfileTiming::off;
  std::chrono::steady_clock::time_point record_start;
  double record_ms = 0.0;  // of the recording not yet submitted; 0 once it was
  std::vector<std::string> region_names;          // in the order they began
  std::vector<int> region_depths;                 // how many regions were open around each
  std::vector<std::uint32_t> open_regions;        // indices into region_names
  int open_untimed_regions = 0;                   // opened while the timing is off
  std::vector<RegionTime> region_times;
  std::vector<RegionSample> region_samples;       // of the last submission, for the profile

  void create_query_pools(bool with_statistics);
  // Binds a compute pipeline, its set and its push constants, checked, for a dispatch.
  void bind_compute(const Pipeline& pipeline, const DescriptorSet& set, std::span<const std::byte> push_constants);
  ProfileTiming timing_of_next_recording() const;
  void read_timestamps();
  void log_submission(Clock::time_point submit_start, Clock::time_point wait_start, Clock::time_point done);
};

namespace {


double ms_between(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}

// Vertex, fragment and compute invocations, in this order (Vulkan returns the counters
// in the order of their bits).
constexpr vk::QueryPipelineStatisticFlags kCountedInvocations =
    vk::QueryPipelineStatisticFlagBits::eVertexShaderInvocations |
    vk::QueryPipelineStatisticFlagBits::eFragmentShaderInvocations |
    vk::QueryPipelineStatisticFlagBits::eComputeShaderInvocations;

bool has(Stage set, Stage bit) {
  return (static_cast<std::uint32_t>(set) & static_cast<std::uint32_t>(bit)) != 0;
}

struct Scope {
  vk::PipelineStageFlags2 stages;
  vk::AccessFlags2 reads;
  vk::AccessFlags2 writes;
};

Scope scope_of(Stage stage) {
  using S = vk::PipelineStageFlagBits2;
  using A = vk::AccessFlagBits2;
  Scope scope;
  if (has(stage, Stage::compute)) {
    scope.stages |= S::eComputeShader;
    scope.reads |= A::eShaderStorageRead | A::eShaderSampledRead | A::eUniformRead;
    scope.writes |= A::eShaderStorageWrite;
  }
  if (has(stage, Stage::transfer)) {
    scope.stages |= S::eAllTransfer;
    scope.reads |= A::eTransferRead;
    scope.writes |= A::eTransferWrite;
  }
  if (has(stage, Stage::graphics)) {
    scope.stages |= S::eVertexInput | S::eVertexShader | S::eFragmentShader |
                    S::eEarlyFragmentTests | S::eLateFragmentTests | S::eColorAttachmentOutput;
    scope.reads |= A::eVertexAttributeRead | A::eIndexRead | A::eShaderStorageRead |
                   A::eShaderSampledRead | A::eUniformRead | A::eColorAttachmentRead |
                   A::eDepthStencilAttachmentRead;
    scope.writes |= A::eShaderStorageWrite | A::eColorAttachmentWrite |
                    A::eDepthStencilAttachmentWrite;
  }
  if (has(stage, Stage::indirect)) {
    scope.stages |= S::eDrawIndirect;
    scope.reads |= A::eIndirectCommandRead;
  }
  if (has(stage, Stage::host)) {
    scope.stages |= S::eHost;
    scope.reads |= A::eHostRead;
    scope.writes |= A::eHostWrite;
  }
  return scope;
}

void memory_barrier(const vk::raii::CommandBuffer& commands, const Scope& from, const Scope& to) {
  const vk::MemoryBarrier2 barrier{.srcStageMask = from.stages, .srcAccessMask = from.writes,
                                   .dstStageMask = to.stages,
                                   .dstAccessMask = to.reads | to.writes};
  commands.pipelineBarrier2(vk::DependencyInfo{.memoryBarrierCount = 1, .pMemoryBarriers = &barrier});
}

void require(bool condition, const char* what) {
  if (!condition) throw Error(std::string("command stream misuse: ") + what);
}

}  // namespace

void record_submission_start(const vk::raii::CommandBuffer& commands) {
  const Scope all{vk::PipelineStageFlagBits2::eAllCommands,
                  vk::AccessFlagBits2::eMemoryRead, vk::AccessFlagBits2::eMemoryWrite};
  memory_barrier(commands, all, all);
}

void record_host_readback_barrier(const vk::raii::CommandBuffer& commands) {
  const Scope all{vk::PipelineStageFlagBits2::eAllCommands, {}, vk::AccessFlagBits2::eMemoryWrite};
  memory_barrier(commands, all, scope_of(Stage::host));
}

void CommandStream::Impl::create_query_pools(bool with_statistics) {
  const Context::Impl& ctx = *context;
  if (max_regions == 0 || ctx.timestamp_valid_bits == 0) return;
  if (!*queries) {
    queries = vk::raii::QueryPool(ctx.device, vk::QueryPoolCreateInfo{
        .queryType = vk::QueryType::eTimestamp, .queryCount = 2 * max_regions});
  }
  if (!*statistics && ctx.pipeline_statistics && with_statistics) {
    statistics = vk::raii::QueryPool(ctx.device, vk::QueryPoolCreateInfo{
        .queryType = vk::QueryType::ePipelineStatistics, .queryCount = max_regions,
        .pipelineStatistics = kCountedInvocations});
  }
}

ProfileTiming CommandStream::Impl::timing_of_next_recording() const {
  const ProfileTiming profiling = context->profile.timing;
  if (profiling != ProfileTiming::off) return profiling;
  const bool timestamps = region_timing == RegionTiming::always && context->timestamp_valid_bits > 0;
  return timestamps ? ProfileTiming::timestamps : ProfileTiming::off;
}

void CommandStream::Impl::read_timestamps() {
  const Context::Impl& ctx = *context;
  const auto count = static_cast<std::uint32_t>(2 * region_names.size());
  const auto [result, stamps] = queries.getResults<std::uint64_t>(
      0, count, count * sizeof(std::uint64_t), sizeof(std::uint64_t),
      vk::QueryResultFlagBits::e64 | vk::QueryResultFlagBits::eWait);
  require(result == vk::Result::eSuccess, "timestamp queries did not complete");
  const double ms_per_tick = double(ctx.limits.timestampPeriod) * 1e-6;
  const std::uint64_t valid_mask = ctx.timestamp_valid_bits >= 64
                                       ? ~std::uint64_t{0}
                                       : (std::uint64_t{1} << ctx.timestamp_valid_bits) - 1;
  const auto ticks = [&](std::uint64_t from, std::uint64_t to) { return double((to - from) & valid_mask); };
  for (std::size_t i = 0; i < region_names.size(); ++i) {
    const double ms = ticks(stamps[2 * i], stamps[2 * i + 1]) * ms_per_tick;
    region_times.push_back({region_names[i], ms});
    region_samples[i].gpu_ms = ms;
    region_samples[i].start_ms = ticks(stamps[0], stamps[2 * i]) * ms_per_tick;
    if (!*statistics || region_depths[i] != 0) continue;
    const auto [counted, counts] = statistics.getResults<std::uint64_t>(
        std::uint32_t(i), 1, 3 * sizeof(std::uint64_t), 3 * sizeof(std::uint64_t),
        vk::QueryResultFlagBits::e64 | vk::QueryResultFlagBits::eWait);
    require(counted == vk::Result::eSuccess, "pipeline statistics queries did not complete");
    region_samples[i].invocations = Invocations{.vertex = counts[0], .fragment = counts[1], .compute = counts[2]};
  }
}

void CommandStream::Impl::log_submission(Clock::time_point submit_start, Clock::time_point wait_start,
                                         Clock::time_point done) {
  ProfileLog& log = context->profile;
  if (log.timing == ProfileTiming::off) return;
  SubmissionSample sample{.record_ms = record_ms, .submit_ms = ms_between(submit_start, wait_start),
                          .wait_ms = ms_between(wait_start, done), .regions = region_samples};
  std::lock_guard lock(log.mutex);
  sample.begin_ms = ms_between(log.start, submit_start);
  log.submissions.push_back(std::move(sample));
}

CommandStream CommandStream::create(const Context& context, std::uint32_t max_regions, RegionTiming timing) {
  auto impl = std::make_shared<Impl>();
  impl->context = context.impl();
  impl->max_regions = max_regions;
  impl->region_timing = timing;
  const Context::Impl& ctx = *impl->context;
  impl->pool = vk::raii::CommandPool(ctx.device, vk::CommandPoolCreateInfo{
      .flags = vk::CommandPoolCreateFlagBits::eResetCommandBuffer,
      .queueFamilyIndex = ctx.queue_family});
  vk::raii::CommandBuffers buffers(ctx.device, vk::CommandBufferAllocateInfo{
      .commandPool = *impl->pool, .level = vk::CommandBufferLevel::ePrimary,
      .commandBufferCount = 1});
  impl->commands = std::move(buffers.front());
  impl->fence = vk::raii::Fence(ctx.device, vk::FenceCreateInfo{});
  return CommandStream(std::move(impl));
}

void CommandStream::begin() {
  require(!impl_->recording, "begin() while a recording is open");
  impl_->commands.reset();
  impl_->record_start = Clock::now();
  impl_->commands.begin(vk::CommandBufferBeginInfo{});
  impl_->timing = impl_->timing_of_next_recording();
  // Invocation counts only while profiling: TrackerOptions::gpu_stage_times wants times alone.
  if (impl_->timing == ProfileTiming::timestamps) {
    impl_->create_query_pools(impl_->context->profile.timing != ProfileTiming::off);
  }
  if (impl_->timing == ProfileTiming::timestamps && !*impl_->queries) impl_->timing = ProfileTiming::submissions;
  if (impl_->timing == ProfileTiming::timestamps) {
    impl_->commands.resetQueryPool(*impl_->queries, 0, 2 * impl_->max_regions);
    if (*impl_->statistics) impl_->commands.resetQueryPool(*impl_->statistics, 0, impl_->max_regions);
  }
  record_submission_start(impl_->commands);
  impl_->recording = true;
  impl_->recorded = false;
  impl_->region_names.clear();
  impl_->region_depths.clear();
  impl_->open_regions.clear();
  impl_->open_untimed_regions = 0;
}

void CommandStream::barrier(Stage from, Stage to) {
  require(impl_->recording && !impl_->rendering, "barrier() outside a recording or inside rendering");
  memory_barrier(impl_->commands, scope_of(from), scope_of(to));
}

void CommandStream::copy(const Buffer& src, const Buffer& dst, std::size_t size_bytes,
                         std::size_t src_offset_bytes, std::size_t dst_offset_bytes) {
  require(impl_->recording && !impl_->rendering, "copy() outside a recording or inside rendering");
  require(src_offset_bytes + size_bytes <= src.size_bytes() &&
              dst_offset_bytes + size_bytes <= dst.size_bytes(),
          "buffer copy out of range");
  impl_->commands.copyBuffer(*src.impl()->buffer, *dst.impl()->buffer,
                             vk::BufferCopy{.srcOffset = src_offset_bytes,
                                            .dstOffset = dst_offset_bytes, .size = size_bytes});
}

void CommandStream::copy(const Buffer& src, const Image& dst) {
  require(impl_->recording && !impl_->rendering, "copy() outside a recording or inside rendering");
  require(src.size_bytes() >= dst.size_bytes(), "buffer smaller than the image it fills");
  record_copy_to_image(impl_->commands, *src.impl()->buffer, *dst.impl());
}

void CommandStream::copy(const Image& src, const Buffer& dst) {
  require(impl_->recording && !impl_->rendering, "copy() outside a recording or inside rendering");
  require(dst.size_bytes() >= src.size_bytes(), "buffer smaller than the image copied into it");
  record_copy_from_image(impl_->commands, *src.impl(), *dst.impl()->buffer);
}

void CommandStream::copy(const Image& src, const Buffer& dst, const Rect& rect) {
  require(impl_->recording && !impl_->rendering, "copy() outside a recording or inside rendering");
  require(dst.size_bytes() >= src.size_bytes(), "buffer smaller than the image copied into it");
  require(rect.x + rect.width <= src.width() && rect.y + rect.height <= src.height(), "copy rectangle outside the image");
  if (rect.width == 0 || rect.height == 0) return;
  const Image::Impl& image = *src.impl();
  vk::BufferImageCopy region = whole_image_copy(image);
  region.bufferOffset = (std::size_t{rect.y} * image.width + rect.x) * bytes_per_pixel(image.format);
  region.bufferRowLength = image.width;
  region.imageOffset = vk::Offset3D{std::int32_t(rect.x), std::int32_t(rect.y), 0};
  region.imageExtent = vk::Extent3D{rect.width, rect.height, 1};
  record_layout_change(impl_->commands, image, vk::ImageLayout::eGeneral, vk::ImageLayout::eTransferSrcOptimal);
  impl_->commands.copyImageToBuffer(*image.image, vk::ImageLayout::eTransferSrcOptimal,
                                    *dst.impl()->buffer, region);
  record_layout_change(impl_->commands, image, vk::ImageLayout::eTransferSrcOptimal, vk::ImageLayout::eGeneral);
}

void CommandStream::fill(const Buffer& dst, std::uint32_t value) {
  require(impl_->recording && !impl_->rendering, "fill() outside a recording or inside rendering");
  impl_->commands.fillBuffer(*dst.impl()->buffer, 0, VK_WHOLE_SIZE, value);
}

void CommandStream::Impl::bind_compute(const Pipeline& pipeline, const DescriptorSet& set,
                                        std::span<const std::byte> push_constants) {
  require(recording && !rendering, "dispatch() outside a recording or inside rendering");
  const Pipeline::Impl& p = *pipeline.impl();
  require(p.bind_point == vk::PipelineBindPoint::eCompute, "dispatch() of a graphics pipeline");
  require(push_constants.size() == p.push_constant_bytes, "push constant size differs from the pipeline's");
  require(set.impl()->pipeline.get() == &p, "descriptor set made for another pipeline");
  commands.bindPipeline(vk::PipelineBindPoint::eCompute, *p.pipeline);
  commands.bindDescriptorSets(vk::PipelineBindPoint::eCompute, *p.layout, 0, *set.impl()->set, nullptr);
  if (!push_constants.empty()) {
    commands.pushConstants<std::byte>(*p.layout, p.stages, 0, push_constants);
  }
}

void CommandStream::dispatch(const Pipeline& pipeline, const DescriptorSet& set,
                             std::span<const std::byte> push_constants, std::uint32_t groups_x,
                             std::uint32_t groups_y, std::uint32_t groups_z) {
  impl_->bind_compute(pipeline, set, push_constants);
  impl_->commands.dispatch(groups_x, groups_y, groups_z);
}

void CommandStream::dispatch_indirect(const Pipeline& pipeline, const DescriptorSet& set,
                                      std::span<const std::byte> push_constants, const Buffer& args,
                                      std::size_t offset_bytes) {
  require(args.kind() != BufferKind::readback, "indirect arguments in a readback buffer");
  require(offset_bytes % 4 == 0 && offset_bytes + 3 * sizeof(std::uint32_t) <= args.size_bytes(),
          "indirect arguments outside their buffer or not 4-byte aligned");
  impl_->bind_compute(pipeline, set, push_constants);
  impl_->commands.dispatchIndirect(*args.impl()->buffer, offset_bytes);
}

void CommandStream::begin_rendering(const RenderTarget& target) {
  require(impl_->recording && !impl_->rendering, "begin_rendering() outside a recording or inside rendering");
  require(!target.color.empty() || target.depth != nullptr, "render target without attachments");
  require(target.clear_color.size() == target.color.size(), "one clear colour per colour image");
  std::vector<vk::RenderingAttachmentInfo> colors;
  const Image* first = target.color.empty() ? target.depth : target.color.front();
  for (std::size_t i = 0; i < target.color.size(); ++i) {
    const Image& image = *target.color[i];
    require(image.width() == first->width() && image.height() == first->height(),
            "render target images differ in size");
    const vk::ClearValue clear{
        .color = image.format() == ImageFormat::r32_uint
                     ? vk::ClearColorValue{.uint32 = std::array<std::uint32_t, 4>{
                           static_cast<std::uint32_t>(target.clear_color[i][0]), 0, 0, 0}}
                     : vk::ClearColorValue{.float32 = target.clear_color[i]}};
    colors.push_back({.imageView = *image.impl()->view, .imageLayout = vk::ImageLayout::eGeneral,
                      .loadOp = vk::AttachmentLoadOp::eClear,
                      .storeOp = vk::AttachmentStoreOp::eStore, .clearValue = clear});
  }
  vk::RenderingAttachmentInfo depth{};
  if (target.depth != nullptr) {
    depth = vk::RenderingAttachmentInfo{.imageView = *target.depth->impl()->view, .imageLayout = vk::ImageLayout::eGeneral,
             .loadOp = vk::AttachmentLoadOp::eClear, .storeOp = vk::AttachmentStoreOp::eStore,
             .clearValue = vk::ClearValue{.depthStencil = {target.clear_depth, 0}}};
  }
  const Rect whole{0, 0, first->width(), first->height()};
  const Rect r = target.area.value_or(whole);
  require(r.x + r.width <= first->width() && r.y + r.height <= first->height() && r.width > 0 && r.height > 0,
          "render area outside the target images or empty");
  const vk::Rect2D area{{std::int32_t(r.x), std::int32_t(r.y)}, {r.width, r.height}};
  impl_->commands.beginRendering(vk::RenderingInfo{
      .renderArea = area, .layerCount = 1,
      .colorAttachmentCount = static_cast<std::uint32_t>(colors.size()),
      .pColorAttachments = colors.data(),
      .pDepthAttachment = target.depth != nullptr ? &depth : nullptr});
  impl_->commands.setViewport(0, vk::Viewport{0.0f, 0.0f, float(first->width()),
                                              float(first->height()), 0.0f, 1.0f});
  impl_->commands.setScissor(0, area);
  impl_->rendering = true;
  impl_->bound = {};
}

void CommandStream::draw_indexed(const Pipeline& pipeline, const DescriptorSet* set,
                                 std::span<const std::byte> push_constants,
                                 const Buffer& vertices, const Buffer& indices_u32,
                                 std::uint32_t index_count, std::uint32_t first_index) {
  require(impl_->rendering, "draw_indexed() outside begin_rendering()/end_rendering()");
  const Pipeline::Impl& p = *pipeline.impl();
  require(p.bind_point == vk::PipelineBindPoint::eGraphics, "draw_indexed() of a compute pipeline");
  require(push_constants.size() == p.push_constant_bytes, "push constant size differs from the pipeline's");
  require((std::uint64_t(first_index) + index_count) * sizeof(std::uint32_t) <= indices_u32.size_bytes(),
          "index range exceeds the index buffer");
  require(set != nullptr || p.bindings.empty(), "the pipeline has bindings but no descriptor set was given");
  require(set == nullptr || set->impl()->pipeline.get() == &p, "descriptor set made for another pipeline");
  const auto& cmd = impl_->commands;
  Impl::Bound& bound = impl_->bound;
  if (bound.pipeline != &p) {
    cmd.bindPipeline(vk::PipelineBindPoint::eGraphics, *p.pipeline);
    bound = {.pipeline = &p};
  }
  if (set != nullptr && bound.set != set->impl().get()) {
    cmd.bindDescriptorSets(vk::PipelineBindPoint::eGraphics, *p.layout, 0, *set->impl()->set, nullptr);
    bound.set = set->impl().get();
  }
  if (!push_constants.empty()) cmd.pushConstants<std::byte>(*p.layout, p.stages, 0, push_constants);
  if (bound.vertices != vertices.impl().get()) {
    cmd.bindVertexBuffers(0, *vertices.impl()->buffer, vk::DeviceSize{0});
    bound.vertices = vertices.impl().get();
  }
  if (bound.indices != indices_u32.impl().get()) {
    cmd.bindIndexBuffer(*indices_u32.impl()->buffer, 0, vk::IndexType::eUint32);
    bound.indices = indices_u32.impl().get();
  }
  cmd.drawIndexed(index_count, 1, first_index, 0, 0);
}

void CommandStream::end_rendering() {
  require(impl_->rendering, "end_rendering() without begin_rendering()");
  impl_->commands.endRendering();
  impl_->rendering = false;
}

void CommandStream::begin_region(std::string_view name) {
  require(impl_->recording && !impl_->rendering, "begin_region() outside a recording or inside rendering");
  Impl& r = *impl_;
  if (r.timing == ProfileTiming::off) {
    ++r.open_untimed_regions;
    return;
  }
  require(r.region_names.size() < r.max_regions, "more named regions than max_regions");
  const auto index = static_cast<std::uint32_t>(r.region_names.size());
  const bool outermost = r.open_regions.empty();
  r.region_names.emplace_back(name);
  r.region_depths.push_back(int(r.open_regions.size()));
  r.open_regions.push_back(index);
  if (r.timing != ProfileTiming::timestamps) return;
  r.commands.writeTimestamp2(vk::PipelineStageFlagBits2::eAllCommands, *r.queries, 2 * index);
  // A pipeline statistics query cannot run inside another: outermost regions only.
  if (*r.statistics && outermost) r.commands.beginQuery(*r.statistics, index, {});
}

void CommandStream::end_region() {
  require(impl_->recording && !impl_->rendering, "end_region() outside a recording or inside rendering");
  Impl& r = *impl_;
  if (r.timing == ProfileTiming::off) {
    require(r.open_untimed_regions > 0, "end_region() without begin_region()");
    --r.open_untimed_regions;
    return;
  }
  require(!r.open_regions.empty(), "end_region() without begin_region()");
  const std::uint32_t index = r.open_regions.back();
  r.open_regions.pop_back();
  if (r.timing != ProfileTiming::timestamps) return;
  if (*r.statistics && r.open_regions.empty()) r.commands.endQuery(*r.statistics, index);
  r.commands.writeTimestamp2(vk::PipelineStageFlagBits2::eAllCommands, *r.queries, 2 * index + 1);
}

void CommandStream::end() {
  require(impl_->recording, "end() without an open recording");
  require(!impl_->rendering, "end() inside rendering");
  require(impl_->open_regions.empty() && impl_->open_untimed_regions == 0, "a named region is still open");
  record_host_readback_barrier(impl_->commands);
  impl_->commands.end();
  impl_->recording = false;
  impl_->recorded = true;
  impl_->record_ms = ms_between(impl_->record_start, Clock::now());
}

void CommandStream::submit_and_wait() {
  require(impl_->recording || impl_->recorded, "submit_and_wait() without a recording");
  if (impl_->recording) end();
  Impl& r = *impl_;
  const Context::Impl& ctx = *r.context;
  const auto submit_start = Clock::now();
  const auto wait_start = ctx.submit_and_wait(r.commands, r.fence);
  const auto done = Clock::now();
  r.region_times.clear();
  r.region_samples.clear();
  for (std::size_t i = 0; i < r.region_names.size(); ++i) {
    r.region_samples.push_back({.name = r.region_names[i], .depth = r.region_depths[i]});
  }
  if (r.timing == ProfileTiming::timestamps && !r.region_names.empty()) r.read_timestamps();
  r.log_submission(submit_start, wait_start, done);
  r.record_ms = 0.0;
}

const std::vector<RegionTime>& CommandStream::region_times() const { return impl_->region_times; }

}  // namespace vkloco::gpu
