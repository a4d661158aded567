#pragma once
// Renders triangle meshes into a depth image through a real camera's distortion model
// (DESIGN.md, tracker step 3): vertices are projected per vertex with the distorted
// model, depth in each pixel is the exact intersection of its ray with the triangle's
// plane, and nothing beyond the metric radius is drawn. Several meshes with their own
// poses go into one pass; each pixel also says which object it shows.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "vkloco/camera/intrinsics.hpp"
#include "vkloco/camera/ray_table.hpp"
#include "vkloco/gpu/command_stream.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/gpu/image.hpp"

namespace vkloco::render {

// The depth range a DepthRenderer draws.
struct DepthRenderOptions {
  double near_m = 0.05;  // nothing closer is drawn
  double far_m = 20.0;   // nor anything farther
};

// One model placed in the camera for one render.
struct MeshInstance {
  std::uint32_t mesh = 0;    // from DepthRenderer::add_mesh()
  Eigen::Isometry3d c_T_o;   // object into camera, metres
  std::uint32_t object_id = 1;  // written to the id image; 0 is reserved for "nothing"
};

// A downloaded render: row-major, depth in metres along z (0 = nothing), object ids, and
// each pixel's triangle normal in the camera, facing it, as a 32-bit code
// (shaders/include/normal_code.glsl, track::decode_normal; 0 = nothing).
struct DepthFrame {
  int width = 0;
  int height = 0;
  std::vector<float> depth_m;
  std::vector<std::uint32_t> object_id;
  std::vector<std::uint32_t> normal_code;
};

// Renders posed meshes into a distorted depth image (and object ids) through one
// camera's real projection, exact per pixel.
class DepthRenderer {
 public:
  // Set-up for one camera: pipeline, ray table and output images. Throws vkloco::Error
  // for invalid intrinsics or options.
  static DepthRenderer create(const gpu::Context& context, const camera::Intrinsics& intrinsics,
                              const camera::RayTable& rays, const DepthRenderOptions& options = {});

  // Uploads a triangle mesh (object-frame positions in metres, three indices per
  // triangle) and returns its handle. A closed mesh (mesh::closure), either winding, is
  // drawn without the triangles that face away; any other is drawn whole. Throws
  // vkloco::Error for an empty mesh or indices out of range.
  std::uint32_t add_mesh(std::span<const Eigen::Vector3f> positions_m,
                         std::span<const std::uint32_t> triangle_indices);

  // Records the render of `instances` into depth_image(), id_image() and normal_image(); with `area`,
  // only that part of the images is cleared and drawn (the rest keeps older contents).
  void record(gpu::CommandStream& stream, std::span<const MeshInstance> instances,
              std::optional<gpu::Rect> area = std::nullopt) const;

  // Renders, reads the images back and waits: one submission, through a recording and
  // readback buffers made at the first call and kept for the next.
  DepthFrame render(std::span<const MeshInstance> instances) const;

  const gpu::Image& depth_image() const;  // r32_float, metres, 0 = nothing
  const gpu::Image& id_image() const;     // r32_uint, 0 = nothing
  const gpu::Image& normal_image() const;  // r32_uint normal codes, 0 = nothing
  // Downloads the last render.
  DepthFrame download() const;

  ~DepthRenderer();
  // Movable, not copyable: it owns GPU images, buffers and pipelines.
  DepthRenderer(DepthRenderer&&) noexcept;
  DepthRenderer& operator=(DepthRenderer&&) noexcept;  // the same by assignment

 private:
  struct State;
  explicit DepthRenderer(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace vkloco::render
