#include "vkloco/render/depth_renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "render_layout.h"
#include "vkloco/render/gpu_layout.hpp"
#include "vkloco/camera/camera_model.hpp"
#include "vkloco/error.hpp"
#include "vkloco/gpu/buffer.hpp"
#include "vkloco/gpu/pipeline.hpp"
#include "vkloco/mesh/orientation.hpp"
#include "vkloco/render/view_chunks.hpp"

namespace vkloco::render {
namespace {

namespace layout = vkloco::shader_layout;

struct GpuMesh {
  gpu::Buffer vertices;
  gpu::Buffer indices;  // in chunk order
  std::vector<ViewChunk> chunks;
  std::uint32_t first_triangle = 0;  // into the shared plane buffer
  bool closed = false;               // triangles facing away are hidden: skip them
};

// A pipeline and its descriptor set (bound to the shared buffers once they exist).
struct Pass {
  gpu::Pipeline pipeline;
  std::optional<gpu::DescriptorSet> set;
};

// Planes n . p + w = 0 of each triangle in its object frame (unit n; zero for degenerate
// triangles, whose fragments the shader then rejects).
std::vector<layout::vec4> triangle_planes(std::span<const Eigen::Vector3f> positions,
                                          std::span<const std::uint32_t> indices) {
  std::vector<layout::vec4> planes;
  planes.reserve(indices.size() / 3);
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    const Eigen::Vector3d a = positions[indices[t]].cast<double>();
    const Eigen::Vector3d b = positions[indices[t + 1]].cast<double>();
    const Eigen::Vector3d c = positions[indices[t + 2]].cast<double>();
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double norm = n.norm();
    n = norm > 0.0 ? Eigen::Vector3d(n / norm) : Eigen::Vector3d::Zero();
    planes.push_back({float(n.x()), float(n.y()), float(n.z()), float(-n.dot(a))});
  }
  return planes;
}

}  // namespace

struct DepthRenderer::State {
  gpu::Context context;
  camera::Intrinsics intrinsics;
  DepthRenderOptions options;
  // [clipped][culling]: chunks wholly in view are projected per vertex, the others clipped
  // first (render/view_chunks.hpp); closed meshes are drawn without the triangles facing away.
  std::array<std::array<Pass, 2>, 2> passes;
  gpu::Buffer uniforms;
  gpu::Buffer rays;
  gpu::Image depth;
  gpu::Image ids;
  gpu::Image normals;
  gpu::Image z_buffer;
  std::vector<GpuMesh> meshes;
  std::vector<layout::vec4> planes;      // all meshes' triangles, in add order
  std::optional<gpu::Buffer> plane_buffer;
  // render()'s recording and the buffers it reads the images back through, made at its
  // first call and kept: one submission a render, no allocation.
  struct Readback {
    gpu::CommandStream stream;
    gpu::Buffer depth, ids, normals;
  };
  std::optional<Readback> readback;
};

DepthRenderer::DepthRenderer(std::unique_ptr<State> state) : state_(std::move(state)) {}
DepthRenderer::~DepthRenderer() = default;
DepthRenderer::DepthRenderer(DepthRenderer&&) noexcept = default;
DepthRenderer& DepthRenderer::operator=(DepthRenderer&&) noexcept = default;

DepthRenderer DepthRenderer::create(const gpu::Context& context,
                                    const camera::Intrinsics& intrinsics,
                                    const camera::RayTable& rays,
                                    const DepthRenderOptions& options) {
  camera::validate(intrinsics, "depth camera");
  if (rays.width() != intrinsics.width || rays.height() != intrinsics.height) {
    throw Error("ray table of " + std::to_string(rays.width()) + "x" + std::to_string(rays.height()) +
                " does not fit the " + std::to_string(intrinsics.width) + "x" +
                std::to_string(intrinsics.height) + " camera");
  }
  if (!(options.near_m > 0.0 && options.far_m > options.near_m && std::isfinite(options.far_m))) {
    throw Error("depth render range must satisfy 0 < near_m < far_m, got near_m " +
                std::to_string(options.near_m) + ", far_m " + std::to_string(options.far_m));
  }
  using gpu::BindingType;
  const auto make_pass = [&](bool clipped, bool culling) {
    const gpu::GraphicsPipelineDesc desc{
        .vertex_shader = clipped ? "render/depth_clipped.vert" : "render/depth.vert",
        .geometry_shader = clipped ? "render/depth_clipped.geom" : "",
        .fragment_shader = "render/depth.frag",
        // The uniforms in a storage buffer: lavapipe 22.3 compiles a shader that branches on a
        // uniform buffer's values again at every draw and keeps every copy (README, Soak).
        .bindings = {BindingType::storage_buffer, BindingType::storage_buffer, BindingType::storage_buffer},
        .push_constant_bytes = sizeof(layout::DrawPush),
        .vertex_stride_bytes = sizeof(Eigen::Vector3f),
        .vertex_attributes = {{.location = 0, .format = gpu::VertexFormat::float32x3}},
        .color_formats = {gpu::ImageFormat::r32_float, gpu::ImageFormat::r32_uint, gpu::ImageFormat::r32_uint},
        .depth_format = gpu::ImageFormat::depth32_float,
        // The projection keeps the camera's axes (x right, y down, in the camera and in
        // the framebuffer), so a triangle counter-clockwise seen from outside stays so on
        // screen: Vulkan's front face (counter-clockwise in the pipeline); the faces turned
        // away are back.
        .cull = culling ? gpu::CullMode::back : gpu::CullMode::none};
    return Pass{.pipeline = gpu::Pipeline::create_graphics(context, desc), .set = std::nullopt};
  };
  const layout::RenderUniforms u{
      .camera = camera::to_gpu_params(intrinsics),
      .depth_range = {float(options.near_m), float(options.far_m), float(1.0 / options.far_m), 0.0f}};
  gpu::Buffer uniforms = gpu::Buffer::create(context, sizeof u, gpu::BufferKind::device);
  uniforms.upload(std::as_bytes(std::span(&u, 1)));
  const std::vector<Eigen::Vector2f> ray_values = camera::to_gpu_rays(rays);
  gpu::Buffer ray_buffer = gpu::Buffer::create(context, ray_values.size() * sizeof(Eigen::Vector2f),
                                               gpu::BufferKind::device);
  ray_buffer.upload_span(std::span<const Eigen::Vector2f>(ray_values));
  const auto w = static_cast<std::uint32_t>(intrinsics.width);
  const auto h = static_cast<std::uint32_t>(intrinsics.height);
  auto state = std::make_unique<State>(State{
      .context = context,
      .intrinsics = intrinsics,
      .options = options,
      .passes = {{{make_pass(false, false), make_pass(false, true)}, {make_pass(true, false), make_pass(true, true)}}},
      .uniforms = std::move(uniforms),
      .rays = std::move(ray_buffer),
      .depth = gpu::Image::create(context, w, h, gpu::ImageFormat::r32_float),
      .ids = gpu::Image::create(context, w, h, gpu::ImageFormat::r32_uint),
      .normals = gpu::Image::create(context, w, h, gpu::ImageFormat::r32_uint),
      .z_buffer = gpu::Image::create(context, w, h, gpu::ImageFormat::depth32_float)});
  return DepthRenderer(std::move(state));
}

std::uint32_t DepthRenderer::add_mesh(std::span<const Eigen::Vector3f> positions_m,
                                      std::span<const std::uint32_t> triangle_indices) {
  if (positions_m.empty() || triangle_indices.empty() || triangle_indices.size() % 3 != 0) {
    throw Error("a rendered mesh needs vertices and a multiple of 3 indices, got " +
                std::to_string(positions_m.size()) + " vertices and " +
                std::to_string(triangle_indices.size()) + " indices");
  }
  for (std::uint32_t i : triangle_indices) {
    if (i >= positions_m.size()) {
      throw Error("mesh index " + std::to_string(i) + " out of range for " +
                  std::to_string(positions_m.size()) + " vertices");
    }
  }
  State& s = *state_;
  // A closed mesh hides the back of every triangle, whichever way it was wound: one wound
  // inside out is reversed so that culling drops the right ones. On lavapipe the culled
  // half of a closed model's triangles is a third of its render time.
  const mesh::Closure closure = mesh::closure(positions_m, triangle_indices);
  std::vector<std::uint32_t> indices(triangle_indices.begin(), triangle_indices.end());
  if (closure == mesh::Closure::closed_inward) {
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) std::swap(indices[t + 1], indices[t + 2]);
  }
  ChunkedTriangles chunked = chunk_triangles(positions_m, indices);
  GpuMesh mesh{
      .vertices = gpu::Buffer::create(s.context, positions_m.size_bytes(), gpu::BufferKind::device),
      .indices = gpu::Buffer::create(s.context, triangle_indices.size_bytes(), gpu::BufferKind::device),
      .chunks = std::move(chunked.chunks),
      .first_triangle = static_cast<std::uint32_t>(s.planes.size()),
      .closed = closure != mesh::Closure::open};
  mesh.vertices.upload_span(positions_m);
  mesh.indices.upload_span(std::span<const std::uint32_t>(chunked.indices));
  const std::vector<layout::vec4> planes = triangle_planes(positions_m, chunked.indices);
  s.planes.insert(s.planes.end(), planes.begin(), planes.end());
  // The plane buffer holds every mesh's triangles, so it is rebuilt when one is added
  // (set-up time, not per frame).
  s.plane_buffer.emplace(gpu::Buffer::create(s.context, s.planes.size() * sizeof(layout::vec4),
                                             gpu::BufferKind::device));
  s.plane_buffer->upload_span(std::span<const layout::vec4>(s.planes));
  for (auto& by_culling : s.passes) {
    for (Pass& pass : by_culling) {
      pass.set.emplace(gpu::DescriptorSet::create(s.context, pass.pipeline));
      pass.set->bind(0, s.uniforms).bind(1, s.rays).bind(2, *s.plane_buffer);
    }
  }
  s.meshes.push_back(std::move(mesh));
  return static_cast<std::uint32_t>(s.meshes.size() - 1);
}

void DepthRenderer::record(gpu::CommandStream& stream, std::span<const MeshInstance> instances,
                           std::optional<gpu::Rect> area) const {
  const State& s = *state_;
  stream.begin_rendering({.color = {&s.depth, &s.ids, &s.normals},
                          .clear_color = {{0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}},
                          .depth = &s.z_buffer,
                          .clear_depth = 1.0f,
                          .area = area});
  // Draws grouped by pass, so that each pipeline is bound once.
  struct Draw {
    const Pass* pass;
    const GpuMesh* mesh;
    ChunkRun run;
    layout::DrawPush push;
  };
  std::vector<Draw> draws;
  for (const MeshInstance& instance : instances) {
    if (instance.mesh >= s.meshes.size()) {
      throw Error("mesh handle " + std::to_string(instance.mesh) + " was not added to the renderer");
    }
    const GpuMesh& mesh = s.meshes[instance.mesh];
    const layout::mat4 c_T_o = render::to_gpu_mat4(instance.c_T_o);
    for (const ChunkRun& run : chunk_runs(s.intrinsics, mesh.chunks, instance.c_T_o, s.options.near_m)) {
      // gl_PrimitiveID counts from each draw's first index.
      draws.push_back({.pass = &s.passes[run.clipped][mesh.closed],
                       .mesh = &mesh,
                       .run = run,
                       .push = {.c_T_o = c_T_o,
                                .triangles_object = {mesh.first_triangle + run.first_index / 3,
                                                     instance.object_id, 0, 0}}});
    }
  }
  std::stable_sort(draws.begin(), draws.end(), [](const Draw& a, const Draw& b) { return a.pass < b.pass; });
  for (const Draw& d : draws) {
    stream.draw_indexed(d.pass->pipeline, &*d.pass->set, std::as_bytes(std::span(&d.push, 1)), d.mesh->vertices,
                        d.mesh->indices, d.run.index_count, d.run.first_index);
  }
  stream.end_rendering();
}

DepthFrame DepthRenderer::render(std::span<const MeshInstance> instances) const {
  State& s = *state_;
  const std::size_t pixels = std::size_t(s.intrinsics.width) * std::size_t(s.intrinsics.height);
  if (!s.readback) {
    const auto buffer = [&] { return gpu::Buffer::create(s.context, pixels * sizeof(float), gpu::BufferKind::readback); };
    s.readback.emplace(State::Readback{.stream = gpu::CommandStream::create(s.context),
                                       .depth = buffer(), .ids = buffer(), .normals = buffer()});
  }
  State::Readback& r = *s.readback;
  r.stream.begin();
  record(r.stream, instances);
  r.stream.barrier(gpu::Stage::graphics, gpu::Stage::transfer);
  r.stream.copy(s.depth, r.depth);
  r.stream.copy(s.ids, r.ids);
  r.stream.copy(s.normals, r.normals);
  r.stream.submit_and_wait();
  DepthFrame frame{.width = s.intrinsics.width, .height = s.intrinsics.height,
                   .depth_m = std::vector<float>(pixels), .object_id = std::vector<std::uint32_t>(pixels),
                   .normal_code = std::vector<std::uint32_t>(pixels)};
  r.depth.download_span(std::span(frame.depth_m));
  r.ids.download_span(std::span(frame.object_id));
  r.normals.download_span(std::span(frame.normal_code));
  return frame;
}

const gpu::Image& DepthRenderer::depth_image() const { return state_->depth; }
const gpu::Image& DepthRenderer::id_image() const { return state_->ids; }
const gpu::Image& DepthRenderer::normal_image() const { return state_->normals; }

DepthFrame DepthRenderer::download() const {
  DepthFrame frame;
  frame.width = state_->intrinsics.width;
  frame.height = state_->intrinsics.height;
  frame.depth_m.resize(std::size_t(frame.width) * std::size_t(frame.height));
  frame.object_id.resize(frame.depth_m.size());
  frame.normal_code.resize(frame.depth_m.size());
  state_->depth.download(std::as_writable_bytes(std::span(frame.depth_m)));
  state_->ids.download(std::as_writable_bytes(std::span(frame.object_id)));
  state_->normals.download(std::as_writable_bytes(std::span(frame.normal_code)));
  return frame;
}

}  // namespace vkloco::render
