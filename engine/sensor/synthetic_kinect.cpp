#include "vkloco/sensor/synthetic_kinect.hpp"

#include "vkloco/camera/ray_table.hpp"
#include "vkloco/error.hpp"
#include "vkloco/gpu/buffer.hpp"
#include "vkloco/gpu/command_stream.hpp"
#include "vkloco/render/depth_renderer.hpp"

namespace vkloco::sensor {
namespace {

// The depth renderer draws one mesh per instance; a model's meshes share its pose.
struct DepthModel {
  std::vector<std::uint32_t> meshes;
};

struct ColorCamera {
  ColorRenderer renderer;
  Eigen::Isometry3d color_T_depth;
  gpu::Buffer readback;
};

std::size_t pixel_count(const camera::Intrinsics& in) { return std::size_t(in.width) * std::size_t(in.height); }

std::optional<ColorCamera> make_color_camera(const gpu::Context& context, const camera::Calibration& calibration,
                                             const SensorOptions& options) {
  if (!options.color) return std::nullopt;
  if (!calibration.color || !calibration.color_T_depth) {
    throw Error("the synthetic colour camera needs a calibration with a color camera and color_T_depth; "
                "this one has only the depth camera");
  }
  return ColorCamera{
      .renderer = ColorRenderer::create(context, *calibration.color, options.color_render),
      .color_T_depth = *calibration.color_T_depth,
      .readback = gpu::Buffer::create(context, pixel_count(*calibration.color) * 4, gpu::BufferKind::readback)};
}

}  // namespace

struct SyntheticKinect::State {
  camera::Calibration calibration;
  SensorOptions options;
  camera::RayTable rays;
  render::DepthRenderer depth;
  gpu::Buffer depth_readback;
  std::optional<ColorCamera> color;
  gpu::CommandStream stream;
  std::vector<DepthModel> models;
  std::vector<std::uint32_t> color_models;
};

SyntheticKinect::SyntheticKinect(std::unique_ptr<State> state) : state_(std::move(state)) {}
SyntheticKinect::~SyntheticKinect() = default;
SyntheticKinect::SyntheticKinect(SyntheticKinect&&) noexcept = default;
SyntheticKinect& SyntheticKinect::operator=(SyntheticKinect&&) noexcept = default;

SyntheticKinect SyntheticKinect::create(const gpu::Context& context, const camera::Calibration& calibration,
                                        const SensorOptions& options) {
  validate(options.noise);
  if (!(options.light_w.norm() > 0.0)) throw Error("the light direction light_w must not be zero");
  camera::RayTable rays(calibration.depth);
  // Rendered a little beyond the range, so that noise can carry surfaces across its ends
  // as it does in the real sensor.
  const render::DepthRenderOptions depth_range{.near_m = std::max(0.01, 0.5 * options.noise.min_depth_m),
                                               .far_m = 1.5 * options.noise.max_depth_m + 0.5};
  render::DepthRenderer depth = render::DepthRenderer::create(context, calibration.depth, rays, depth_range);
  auto state = std::make_unique<State>(State{
      .calibration = calibration,
      .options = options,
      .rays = std::move(rays),
      .depth = std::move(depth),
      .depth_readback = gpu::Buffer::create(context, pixel_count(calibration.depth) * sizeof(float),
                                            gpu::BufferKind::readback),
      .color = make_color_camera(context, calibration, options),
      .stream = gpu::CommandStream::create(context, 0)});
  return SyntheticKinect(std::move(state));
}

std::uint32_t SyntheticKinect::add_model(const mesh::Model& model) {
  State& s = *state_;
  DepthModel depth_model;
  for (const mesh::Mesh& m : model.meshes) {
    if (m.indices.empty()) continue;
    depth_model.meshes.push_back(s.depth.add_mesh(m.positions, m.indices));
  }
  if (depth_model.meshes.empty()) throw Error("a sensor scene model needs at least one mesh with triangles");
  s.models.push_back(std::move(depth_model));
  if (s.color) s.color_models.push_back(s.color->renderer.add_model(model));
  return static_cast<std::uint32_t>(s.models.size() - 1);
}

SensorFrame SyntheticKinect::capture(std::uint64_t index, const Eigen::Isometry3d& w_T_c,
                                     std::span<const Placement> scene) {
  State& s = *state_;
  const Eigen::Isometry3d c_T_w = w_T_c.inverse();
  SensorFrame frame{.index = index, .w_T_c = w_T_c};
  std::vector<render::MeshInstance> depth_instances;
  std::vector<ColorInstance> color_instances;
  for (std::size_t p = 0; p < scene.size(); ++p) {
    const Placement& placement = scene[p];
    if (placement.model >= s.models.size()) {
      throw Error("model handle " + std::to_string(placement.model) + " was not added to the sensor");
    }
    const Eigen::Isometry3d c_T_o = c_T_w * placement.w_T_o;
    for (std::uint32_t mesh : s.models[placement.model].meshes) {
      depth_instances.push_back({.mesh = mesh, .c_T_o = c_T_o, .object_id = std::uint32_t(p + 1)});
    }
    if (s.color) color_instances.push_back({s.color_models[placement.model], s.color->color_T_depth * c_T_o});
    if (!placement.name.empty()) frame.objects.push_back({placement.name, c_T_o});
  }
  s.stream.begin();
  s.depth.record(s.stream, depth_instances);
  if (s.color) {
    const Eigen::Vector3d light_c = (s.color->color_T_depth.linear() * c_T_w.linear() * s.options.light_w).normalized();
    s.color->renderer.record(s.stream, color_instances, light_c);
  }
  s.stream.barrier(gpu::Stage::graphics, gpu::Stage::transfer);
  s.stream.copy(s.depth.depth_image(), s.depth_readback);
  if (s.color) s.stream.copy(s.color->renderer.image(), s.color->readback);
  s.stream.submit_and_wait();

  frame.exact_depth_m.resize(pixel_count(s.calibration.depth));
  s.depth_readback.download_span(std::span(frame.exact_depth_m));
  frame.depth = {.width = s.calibration.depth.width, .height = s.calibration.depth.height,
                 .pixels = measure_depth({.exact_depth_m = frame.exact_depth_m, .seed = s.options.seed, .frame = index},
                                         s.rays, s.options.noise, s.calibration.depth_scale)};
  if (s.color) {
    const camera::Intrinsics& in = *s.calibration.color;
    std::vector<std::uint8_t> rgba(pixel_count(in) * 4);
    s.color->readback.download_span(std::span(rgba));
    frame.rgb = ColorRenderer::to_rgb(rgba, in.width, in.height);
  }
  return frame;
}

const camera::Calibration& SyntheticKinect::calibration() const { return state_->calibration; }
const SensorOptions& SyntheticKinect::options() const { return state_->options; }

}  // namespace vkloco::sensor
