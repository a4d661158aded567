#include "vkloco/sensor/synthetic_kinect.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <thread>

#include "vkloco/camera/ray_table.hpp"
#include "vkloco/error.hpp"
#include "vkloco/gpu/buffer.hpp"
#include "vkloco/gpu/command_stream.hpp"
#include "vkloco/render/depth_renderer.hpp"
#include "vkloco/render/ray_caster.hpp"

namespace vkloco::sensor {
namespace {

// What one model handle holds: the depth renderer's meshes (one per mesh of the model,
// sharing its pose) for the gpu_render source, its colour model, and its exact surface
// as one mesh for the ray_cast source.
struct SensorModel {
  std::vector<std::uint32_t> depth_meshes;
  std::uint32_t color_model = 0;
  mesh::Mesh exact;
};

struct GpuDepth {
  render::DepthRenderer renderer;
  gpu::Buffer readback;
};

struct ColorCamera {
  ColorRenderer renderer;
  Eigen::Isometry3d color_T_depth;
  gpu::Buffer readback;
};

std::size_t pixel_count(const camera::Intrinsics& in) { return std::size_t(in.width) * std::size_t(in.height); }

std::optional<GpuDepth> make_gpu_depth(const gpu::Context& context, const camera::Calibration& calibration,
                                       const camera::RayTable& rays, const SensorOptions& options,
                                       const render::DepthRenderOptions& depth_range) {
  if (options.depth_source != DepthSource::gpu_render) return std::nullopt;
  return GpuDepth{
      .renderer = render::DepthRenderer::create(context, calibration.depth, rays, depth_range),
      .readback = gpu::Buffer::create(context, pixel_count(calibration.depth) * sizeof(float),
                                      gpu::BufferKind::readback)};
}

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

unsigned ray_cast_threads(const SensorOptions& options) {
  if (options.ray_cast_threads > 0) return options.ray_cast_threads;
  return std::max(1u, std::thread::hardware_concurrency());
}

// A placement in the depth camera.
struct PosedModel {
  std::uint32_t handle = 0;
  Eigen::Isometry3d c_T_o;
};

// The placements in the depth camera; their object ids count from 1 in scene order.
std::vector<PosedModel> posed_models(std::span<const Placement> scene, std::size_t model_count,
                                     const Eigen::Isometry3d& c_T_w) {
  std::vector<PosedModel> posed;
  for (const Placement& placement : scene) {
    if (placement.model >= model_count) {
      throw Error("model handle " + std::to_string(placement.model) + " was not added to the sensor");
    }
    posed.push_back({placement.model, c_T_w * placement.w_T_o});
  }
  return posed;
}

// sRGB-encoded 8-bit value -> linear light, and back (the colour shader's formulas).
double srgb_to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double linear_to_srgb(double c) { return c <= 0.0031308 ? c * 12.92 : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055; }

// Sums RGBA8 renders in linear light and gives their mean, sRGB-encoded, as RGB8: a
// camera integrates light, not encoded values.
class ExposureMean {
 public:
  explicit ExposureMean(std::size_t pixels) : sum_(pixels * 3, 0.0f) {
    for (int v = 0; v < 256; ++v) linear_[std::size_t(v)] = float(srgb_to_linear(v / 255.0));
  }
  void add(std::span<const std::uint8_t> rgba) {
    for (std::size_t i = 0, n = sum_.size() / 3; i < n; ++i) {
      for (std::size_t k = 0; k < 3; ++k) sum_[3 * i + k] += linear_[rgba[4 * i + k]];
    }
    ++count_;
  }
  std::vector<std::uint8_t> rgb() const {
    std::vector<std::uint8_t> out(sum_.size());
    for (std::size_t i = 0; i < sum_.size(); ++i) {
      const double encoded = linear_to_srgb(std::clamp(double(sum_[i]) / count_, 0.0, 1.0));
      out[i] = std::uint8_t(std::lround(255.0 * encoded));
    }
    return out;
  }

 private:
  std::array<float, 256> linear_{};
  std::vector<float> sum_;
  int count_ = 0;
};

bool has_triangles(const mesh::Model& model) {
  return std::any_of(model.meshes.begin(), model.meshes.end(), [](const mesh::Mesh& m) { return !m.indices.empty(); });
}

}  // namespace

struct SyntheticKinect::State {
  camera::Calibration calibration;
  SensorOptions options;
  camera::RayTable rays;
  render::DepthRenderOptions depth_range;
  std::optional<GpuDepth> gpu_depth;
  std::optional<ColorCamera> color;
  gpu::CommandStream stream;
  std::vector<SensorModel> models;

  // Records the depth render (gpu_render source) and, with `with_color`, the colour render
  // of one instant, with their copies to the readback buffers.
  void record_gpu_frame(std::span<const PosedModel> posed, const Eigen::Isometry3d& c_T_w, bool with_depth,
                        bool with_color);
  // The colour image of an exposure (SyntheticKinect::capture).
  io::ColorImage capture_exposure(std::span<const ColorInstant> exposure);
  // The exact depth of the ray_cast source.
  std::vector<float> ray_cast_depth(std::span<const PosedModel> posed) const;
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
  std::optional<GpuDepth> gpu_depth = make_gpu_depth(context, calibration, rays, options, depth_range);
  auto state = std::make_unique<State>(State{
      .calibration = calibration,
      .options = options,
      .rays = std::move(rays),
      .depth_range = depth_range,
      .gpu_depth = std::move(gpu_depth),
      .color = make_color_camera(context, calibration, options),
      .stream = gpu::CommandStream::create(context, 0)});
  return SyntheticKinect(std::move(state));
}

std::uint32_t SyntheticKinect::add_model(const mesh::Model& model) { return add_model(model, model); }

std::uint32_t SyntheticKinect::add_model(const mesh::Model& rendered, const mesh::Model& exact) {
  State& s = *state_;
  if (!has_triangles(rendered) || !has_triangles(exact)) {
    throw Error("a sensor scene model needs at least one mesh with triangles");
  }
  SensorModel model;
  if (s.gpu_depth) {
    for (const mesh::Mesh& m : rendered.meshes) {
      if (!m.indices.empty()) model.depth_meshes.push_back(s.gpu_depth->renderer.add_mesh(m.positions, m.indices));
    }
  }
  if (s.options.depth_source == DepthSource::ray_cast) {
    model.exact = mesh::merge_meshes(exact);
    mesh::check_mesh(model.exact, "the exact surface of a sensor scene model");
  }
  if (s.color) model.color_model = s.color->renderer.add_model(rendered);
  s.models.push_back(std::move(model));
  return static_cast<std::uint32_t>(s.models.size() - 1);
}

std::vector<float> SyntheticKinect::State::ray_cast_depth(std::span<const PosedModel> posed) const {
  std::vector<render::TriangleMesh> meshes;
  for (const SensorModel& model : models) meshes.push_back({model.exact.positions, model.exact.indices});
  std::vector<render::MeshInstance> instances;
  for (std::size_t p = 0; p < posed.size(); ++p) {
    instances.push_back({.mesh = posed[p].handle, .c_T_o = posed[p].c_T_o, .object_id = std::uint32_t(p + 1)});
  }
  return render::ray_cast(rays, meshes, instances, depth_range, ray_cast_threads(options)).depth_m;
}

SensorFrame SyntheticKinect::capture(std::uint64_t index, const Eigen::Isometry3d& w_T_c,
                                     std::span<const Placement> scene, std::span<const ColorInstant> color_exposure) {
  State& s = *state_;
  if (!color_exposure.empty() && !s.color) {
    throw Error("a colour exposure was given to a synthetic Kinect without a colour camera");
  }
  const bool color_now = s.color && color_exposure.empty();
  const Eigen::Isometry3d c_T_w = w_T_c.inverse();
  const auto posed = posed_models(scene, s.models.size(), c_T_w);
  SensorFrame frame{.index = index, .w_T_c = w_T_c};
  for (std::size_t p = 0; p < scene.size(); ++p) {
    if (!scene[p].name.empty()) frame.objects.push_back({scene[p].name, posed[p].c_T_o});
  }
  if (s.gpu_depth || color_now) {
    s.record_gpu_frame(posed, c_T_w, s.gpu_depth.has_value(), color_now);
    s.stream.submit_and_wait();
  }
  if (s.gpu_depth) {
    frame.exact_depth_m.resize(pixel_count(s.calibration.depth));
    s.gpu_depth->readback.download_span(std::span(frame.exact_depth_m));
  } else {
    frame.exact_depth_m = s.ray_cast_depth(posed);
  }
  frame.depth = {.width = s.calibration.depth.width, .height = s.calibration.depth.height,
                 .pixels = measure_depth({.exact_depth_m = frame.exact_depth_m, .seed = s.options.seed, .frame = index},
                                         s.rays, s.options.noise, s.calibration.depth_scale)};
  if (color_now) {
    const camera::Intrinsics& in = *s.calibration.color;
    std::vector<std::uint8_t> rgba(pixel_count(in) * 4);
    s.color->readback.download_span(std::span(rgba));
    frame.rgb = ColorRenderer::to_rgb(rgba, in.width, in.height);
  } else if (s.color) {
    frame.rgb = s.capture_exposure(color_exposure);
  }
  return frame;
}

io::ColorImage SyntheticKinect::State::capture_exposure(std::span<const ColorInstant> exposure) {
  const camera::Intrinsics& in = *calibration.color;
  ExposureMean mean(pixel_count(in));
  std::vector<std::uint8_t> rgba(pixel_count(in) * 4);
  for (const ColorInstant& instant : exposure) {
    const Eigen::Isometry3d c_T_w = instant.w_T_c.inverse();
    record_gpu_frame(posed_models(instant.scene, models.size(), c_T_w), c_T_w, false, true);
    stream.submit_and_wait();
    color->readback.download_span(std::span(rgba));
    mean.add(rgba);
  }
  return {.width = in.width, .height = in.height, .channels = 3, .pixels = mean.rgb()};
}

void SyntheticKinect::State::record_gpu_frame(std::span<const PosedModel> posed, const Eigen::Isometry3d& c_T_w,
                                              bool with_depth, bool with_color) {
  std::vector<render::MeshInstance> depth_instances;
  std::vector<ColorInstance> color_instances;
  for (std::size_t p = 0; p < posed.size(); ++p) {
    const SensorModel& model = models[posed[p].handle];
    if (with_depth) {
      for (std::uint32_t mesh : model.depth_meshes) {
        depth_instances.push_back({.mesh = mesh, .c_T_o = posed[p].c_T_o, .object_id = std::uint32_t(p + 1)});
      }
    }
    if (with_color) color_instances.push_back({model.color_model, color->color_T_depth * posed[p].c_T_o});
  }
  stream.begin();
  if (with_depth) gpu_depth->renderer.record(stream, depth_instances);
  if (with_color) {
    const Eigen::Vector3d light_c = (color->color_T_depth.linear() * c_T_w.linear() * options.light_w).normalized();
    color->renderer.record(stream, color_instances, light_c);
  }
  stream.barrier(gpu::Stage::graphics, gpu::Stage::transfer);
  if (with_depth) stream.copy(gpu_depth->renderer.depth_image(), gpu_depth->readback);
  if (with_color) stream.copy(color->renderer.image(), color->readback);
}

const camera::Calibration& SyntheticKinect::calibration() const { return state_->calibration; }
const SensorOptions& SyntheticKinect::options() const { return state_->options; }

}  // namespace vkloco::sensor
