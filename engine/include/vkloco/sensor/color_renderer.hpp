#pragma once
// The synthetic colour camera's renderer: textured, lit triangle meshes through the colour
// camera's own intrinsics and Brown-Conrady distortion (per vertex, as the depth renderer
// does), into an sRGB-encoded RGBA8 image.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <span>

#include "vkloco/camera/intrinsics.hpp"
#include "vkloco/gpu/command_stream.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/gpu/image.hpp"
#include "vkloco/io/image.hpp"
#include "vkloco/mesh/mesh.hpp"

namespace vkloco::sensor {

// The depth range and lighting of a ColorRenderer.
struct ColorRenderOptions {
  double near_m = 0.05;
  double far_m = 30.0;
  double ambient = 0.35;  // share of the albedo lit regardless of orientation
  double diffuse = 0.75;  // Lambert term of the distant light
};

// A model placed in the colour camera for one render.
struct ColorInstance {
  std::uint32_t model = 0;  // from ColorRenderer::add_model()
  Eigen::Isometry3d c_T_o;  // object into the colour camera, metres
};

// Renders textured, lit meshes through the colour camera's distorted projection.
class ColorRenderer {
 public:
  // Pipeline, uniforms and the colour and depth targets; vkloco::Error for invalid
  // intrinsics or options.
  static ColorRenderer create(const gpu::Context& context, const camera::Intrinsics& intrinsics,
                              const ColorRenderOptions& options = {});

  // Uploads every mesh of the model (positions, normals, UVs, base colour and texture;
  // textures shared between meshes are uploaded once) and returns its handle. Throws
  // vkloco::Error for an invalid mesh.
  std::uint32_t add_model(const mesh::Model& model);

  // Records the render of `instances` into image(). `light_c` is the unit direction
  // towards the light in the colour camera.
  void record(gpu::CommandStream& stream, std::span<const ColorInstance> instances,
              const Eigen::Vector3d& light_c) const;

  const gpu::Image& image() const;  // rgba8_unorm, sRGB-encoded values
  // The colour camera it renders through.
  const camera::Intrinsics& intrinsics() const;

  // RGB of an RGBA8 download of image().
  static io::ColorImage to_rgb(std::span<const std::uint8_t> rgba, int width, int height);

  ~ColorRenderer();
  // Movable, not copyable: it owns GPU images, buffers and pipelines.
  ColorRenderer(ColorRenderer&&) noexcept;
  ColorRenderer& operator=(ColorRenderer&&) noexcept;  // the same by assignment

 private:
  struct State;
  explicit ColorRenderer(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace vkloco::sensor
