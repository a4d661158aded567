#include "vkloco/sensor/color_renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "sensor_color_layout.h"
#include "vkloco/render/gpu_layout.hpp"
#include "vkloco/camera/camera_model.hpp"
#include "vkloco/error.hpp"
#include "vkloco/gpu/buffer.hpp"
#include "vkloco/gpu/pipeline.hpp"
#include "vkloco/render/view_chunks.hpp"

namespace vkloco::sensor {
namespace {

namespace layout = vkloco::shader_layout;

struct Vertex {
  float position[3];
  float normal[3];
  float uv[2];
};
static_assert(sizeof(Vertex) == 32);

struct GpuMesh {
  gpu::Buffer vertices;
  gpu::Buffer indices;  // in chunk order
  std::vector<render::ViewChunk> chunks;
  layout::vec4 base_color{};
  bool textured = false;
  std::array<gpu::DescriptorSet, 2> sets;  // for State::pipelines[clipped]
};

std::vector<Vertex> interleave(const mesh::Mesh& m) {
  std::vector<Vertex> vertices(m.positions.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Eigen::Vector3f& p = m.positions[i];
    const Eigen::Vector3f n = i < m.normals.size() ? m.normals[i] : Eigen::Vector3f::UnitZ();
    const Eigen::Vector2f uv = i < m.uvs.size() ? m.uvs[i] : Eigen::Vector2f::Zero();
    vertices[i] = {{p.x(), p.y(), p.z()}, {n.x(), n.y(), n.z()}, {uv.x(), uv.y()}};
  }
  return vertices;
}

}  // namespace

struct ColorRenderer::State {
  gpu::Context context;
  camera::Intrinsics intrinsics;
  ColorRenderOptions options;
  // [clipped]: chunks wholly in view are projected per vertex, the others clipped first
  // (render/view_chunks.hpp).
  std::array<gpu::Pipeline, 2> pipelines;
  gpu::Buffer uniforms;
  gpu::Image color;
  gpu::Image z_buffer;
  gpu::Image white;  // bound where a mesh has no texture
  std::map<const mesh::Texture*, gpu::Image> textures;
  std::vector<std::vector<GpuMesh>> models;
};

ColorRenderer::ColorRenderer(std::unique_ptr<State> state) : state_(std::move(state)) {}
ColorRenderer::~ColorRenderer() = default;
ColorRenderer::ColorRenderer(ColorRenderer&&) noexcept = default;
ColorRenderer& ColorRenderer::operator=(ColorRenderer&&) noexcept = default;

ColorRenderer ColorRenderer::create(const gpu::Context& context, const camera::Intrinsics& intrinsics,
                                    const ColorRenderOptions& options) {
  camera::validate(intrinsics, "colour camera");
  if (!(options.near_m > 0.0 && options.far_m > options.near_m && std::isfinite(options.far_m))) {
    throw Error("colour render range must satisfy 0 < near_m < far_m, got near_m " +
                std::to_string(options.near_m) + ", far_m " + std::to_string(options.far_m));
  }
  using gpu::BindingType;
  const auto make_pipeline = [&](bool clipped) {
    return gpu::Pipeline::create_graphics(
        context, {.vertex_shader = clipped ? "sensor/color_clipped.vert" : "sensor/color.vert",
                  .geometry_shader = clipped ? "sensor/color_clipped.geom" : "",
                  .fragment_shader = "sensor/color.frag",
                  // The uniforms in a storage buffer: lavapipe 22.3 compiles a shader that branches on a
                  // uniform buffer's values again at every draw and keeps every copy (README, Soak).
                  .bindings = {BindingType::storage_buffer, BindingType::sampled_image},
                  .push_constant_bytes = sizeof(layout::ColorDrawPush),
                  .vertex_stride_bytes = sizeof(Vertex),
                  .vertex_attributes = {{.location = 0, .format = gpu::VertexFormat::float32x3, .offset_bytes = 0},
                                        {.location = 1, .format = gpu::VertexFormat::float32x3, .offset_bytes = 12},
                                        {.location = 2, .format = gpu::VertexFormat::float32x2, .offset_bytes = 24}},
                  .color_formats = {gpu::ImageFormat::rgba8_unorm},
                  .depth_format = gpu::ImageFormat::depth32_float,
                  .cull = gpu::CullMode::back});
  };
  const layout::ColorUniforms u{
      .camera = camera::to_gpu_params(intrinsics),
      .depth_range = {float(options.near_m), float(options.far_m),
                      float(options.far_m / (options.far_m - options.near_m)), 0.0f},
      .lighting = {float(options.ambient), float(options.diffuse), 0.0f, 0.0f}};
  gpu::Buffer uniforms = gpu::Buffer::create(context, sizeof u, gpu::BufferKind::device);
  uniforms.upload(std::as_bytes(std::span(&u, 1)));
  const auto w = static_cast<std::uint32_t>(intrinsics.width);
  const auto h = static_cast<std::uint32_t>(intrinsics.height);
  gpu::Image white = gpu::Image::create(context, 1, 1, gpu::ImageFormat::rgba8_unorm);
  const std::uint8_t white_texel[4] = {255, 255, 255, 255};
  white.upload(std::as_bytes(std::span(white_texel)));
  auto state = std::make_unique<State>(State{
      .context = context,
      .intrinsics = intrinsics,
      .options = options,
      .pipelines = {make_pipeline(false), make_pipeline(true)},
      .uniforms = std::move(uniforms),
      .color = gpu::Image::create(context, w, h, gpu::ImageFormat::rgba8_unorm),
      .z_buffer = gpu::Image::create(context, w, h, gpu::ImageFormat::depth32_float),
      .white = std::move(white)});
  return ColorRenderer(std::move(state));
}

std::uint32_t ColorRenderer::add_model(const mesh::Model& model) {
  State& s = *state_;
  std::vector<GpuMesh> meshes;
  for (const mesh::Mesh& m : model.meshes) {
    mesh::check_mesh(m, "mesh '" + m.name + "'");
    if (m.indices.empty()) continue;
    const std::vector<Vertex> vertices = interleave(m);
    render::ChunkedTriangles chunked = render::chunk_triangles(m.positions, m.indices);
    GpuMesh g{.vertices = gpu::Buffer::create(s.context, vertices.size() * sizeof(Vertex), gpu::BufferKind::device),
              .indices = gpu::Buffer::create(s.context, m.indices.size() * sizeof(std::uint32_t), gpu::BufferKind::device),
              .chunks = std::move(chunked.chunks),
              .base_color = {m.material.base_color.x(), m.material.base_color.y(), m.material.base_color.z(),
                             m.material.base_color.w()},
              .textured = m.material.texture != nullptr,
              .sets = {gpu::DescriptorSet::create(s.context, s.pipelines[0]),
                       gpu::DescriptorSet::create(s.context, s.pipelines[1])}};
    g.vertices.upload_span(std::span<const Vertex>(vertices));
    g.indices.upload_span(std::span<const std::uint32_t>(chunked.indices));
    const gpu::Image* texture = &s.white;
    if (const mesh::Texture* t = m.material.texture.get()) {
      auto found = s.textures.find(t);
      if (found == s.textures.end()) {
        gpu::Image image = gpu::Image::create(s.context, std::uint32_t(t->width), std::uint32_t(t->height),
                                              gpu::ImageFormat::rgba8_unorm);
        image.upload(std::as_bytes(std::span(t->rgba)));
        found = s.textures.emplace(t, std::move(image)).first;
      }
      texture = &found->second;
    }
    for (gpu::DescriptorSet& set : g.sets) set.bind(0, s.uniforms).bind(1, *texture);
    meshes.push_back(std::move(g));
  }
  s.models.push_back(std::move(meshes));
  return static_cast<std::uint32_t>(s.models.size() - 1);
}

void ColorRenderer::record(gpu::CommandStream& stream, std::span<const ColorInstance> instances,
                           const Eigen::Vector3d& light_c) const {
  const State& s = *state_;
  stream.begin_rendering({.color = {&s.color},
                          .clear_color = {{0.0f, 0.0f, 0.0f, 1.0f}},
                          .depth = &s.z_buffer,
                          .clear_depth = 1.0f});
  const Eigen::Vector3f light = light_c.normalized().cast<float>();
  // Draws grouped by pipeline, so that each is bound once.
  struct Draw {
    const GpuMesh* mesh;
    render::ChunkRun run;
    layout::ColorDrawPush push;
  };
  std::vector<Draw> draws;
  for (const ColorInstance& instance : instances) {
    if (instance.model >= s.models.size()) {
      throw Error("model handle " + std::to_string(instance.model) + " was not added to the colour renderer");
    }
    const layout::mat4 c_T_o = render::to_gpu_mat4(instance.c_T_o);
    for (const GpuMesh& m : s.models[instance.model]) {
      for (const render::ChunkRun& run : render::chunk_runs(s.intrinsics, m.chunks, instance.c_T_o, s.options.near_m)) {
        draws.push_back({.mesh = &m,
                         .run = run,
                         .push = {.c_T_o = c_T_o,
                                  .base_color = m.base_color,
                                  .light_c = {light.x(), light.y(), light.z(), m.textured ? 1.0f : 0.0f}}});
      }
    }
  }
  std::stable_sort(draws.begin(), draws.end(),
                   [](const Draw& a, const Draw& b) { return a.run.clipped < b.run.clipped; });
  for (const Draw& d : draws) {
    stream.draw_indexed(s.pipelines[d.run.clipped], &d.mesh->sets[d.run.clipped],
                        std::as_bytes(std::span(&d.push, 1)), d.mesh->vertices, d.mesh->indices,
                        d.run.index_count, d.run.first_index);
  }
  stream.end_rendering();
}

const gpu::Image& ColorRenderer::image() const { return state_->color; }
const camera::Intrinsics& ColorRenderer::intrinsics() const { return state_->intrinsics; }

io::ColorImage ColorRenderer::to_rgb(std::span<const std::uint8_t> rgba, int width, int height) {
  io::ColorImage image{.width = width, .height = height, .channels = 3};
  image.pixels.resize(std::size_t(width) * std::size_t(height) * 3);
  for (std::size_t i = 0, n = image.pixels.size() / 3; i < n; ++i) {
    image.pixels[3 * i] = rgba[4 * i];
    image.pixels[3 * i + 1] = rgba[4 * i + 1];
    image.pixels[3 * i + 2] = rgba[4 * i + 2];
  }
  return image;
}

}  // namespace vkloco::sensor
