#pragma once
// Depth, vertex and normal pyramids (DESIGN.md, tracker steps 2 and 4), built alike for the
// captured frame and for each rendered model: on the GPU, and as a CPU reference of the
// same math that tests hold the GPU against.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "camera_levels.hpp"
#include "vkloco/gpu/buffer.hpp"
#include "vkloco/gpu/command_stream.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/gpu/pipeline.hpp"
#include "vkloco/track/options.hpp"

namespace vkloco::track {

// Pixels [x0, x1) x [y0, y1) of an image.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int area() const { return (x1 - x0) * (y1 - y0); }
  bool contains(int x, int y) const { return x >= x0 && y >= y0 && x < x1 && y < y1; }
};

// The pixels of pyramid level `level` that cover `rect` of level 0, within a
// width x height level.
PixelRect level_rect(const PixelRect& rect, int level, int width, int height);


// One level: row-major maps; a vertex or normal with w = 0 is invalid, depth 0 is none.
struct PyramidLevel {
  int width = 0;
  int height = 0;
  std::vector<float> depth_m;
  std::vector<Eigen::Vector4f> vertices;  // (x, y, z, 1), metres
  std::vector<Eigen::Vector4f> normals;   // (nx, ny, nz, 1), unit, facing the camera
};

// The CPU reference of GpuPyramid: maps inside level_rect(rect, level) at every level;
// pixels outside count as having no depth. No rect: the whole image.
std::vector<PyramidLevel> build_pyramid(std::span<const float> depth_m, const CameraLevels& cameras,
                                        const PyramidOptions& options = {},
                                        std::optional<PixelRect> rect = std::nullopt);

// The shaders of the pyramid, created once and shared by every GpuPyramid.
class PyramidKernels {
 public:
  static PyramidKernels create(const gpu::Context& context);
  const gpu::Pipeline& downsample() const { return downsample_; }
  const gpu::Pipeline& vertex_normal() const { return vertex_normal_; }

 private:
  PyramidKernels(gpu::Pipeline downsample, gpu::Pipeline vertex_normal)
      : downsample_(std::move(downsample)), vertex_normal_(std::move(vertex_normal)) {}
  gpu::Pipeline downsample_;
  gpu::Pipeline vertex_normal_;
};

// The GPU maps of one image at every level of `cameras`. The caller fills depth(0) (an
// upload or a copy of a render) and records record() after it.
class GpuPyramid {
 public:
  // With Level0Normals::given the caller writes level 0's normal map itself (the
  // tracker's models: the renderer's exact face normals, where central differences of the
  // depth would mix the faces of a crease), and record() computes the coarser levels' only.
  enum class Level0Normals { computed, given };
  static GpuPyramid create(const gpu::Context& context, const PyramidKernels& kernels,
                           const CameraLevels& cameras, const PyramidOptions& options = {},
                           Level0Normals level0_normals = Level0Normals::computed);

  int levels() const { return static_cast<int>(levels_.size()); }
  // On the GPU a level is its depth map and its normal map, one 32-bit code per pixel
  // (shaders/include/normal_code.glsl, 0 = none); a vertex is depth times the level's ray
  // (CameraLevels::gpu_rays), computed where it is read: storing a vertex map took
  // lavapipe longer than computing both maps. A valid normal implies a valid vertex.
  const gpu::Buffer& depth(int level) const { return levels_.at(level).depth; }
  const gpu::Buffer& normals(int level) const { return levels_.at(level).normals; }

  // Records the downsampling of depth(0) and every level's normal map (but level 0's when
  // it is given) inside
  // level_rect(rect, level) (no rect: everywhere); outside it the maps keep older contents
  // and must not be read.
  void record(gpu::CommandStream& stream, std::optional<PixelRect> rect = std::nullopt) const;

  // Downloads one level (tests and tools), its vertices computed as the kernels do.
  PyramidLevel download(int level) const;

 private:
  struct Level {
    std::uint32_t width, height;
    gpu::Buffer depth, normals;
    gpu::Buffer rays;  // the level's ray table, shared
    gpu::DescriptorSet vertex_normal_set;
    std::optional<gpu::DescriptorSet> downsample_set;  // from the level above; none at 0
  };
  GpuPyramid(gpu::Context context, PyramidKernels kernels, std::vector<Level> levels, float depth_jump_m,
             bool level0_normals_given)
      : context_(std::move(context)), kernels_(std::move(kernels)), levels_(std::move(levels)),
        depth_jump_m_(depth_jump_m), level0_normals_given_(level0_normals_given) {}
  gpu::Context context_;
  PyramidKernels kernels_;  // shares the pipelines
  std::vector<Level> levels_;
  float depth_jump_m_;
  bool level0_normals_given_;
};

}  // namespace vkloco::track
