#ifndef VKLOCO_RENDER_LAYOUT_H
#define VKLOCO_RENDER_LAYOUT_H
// What the depth renderer's shaders (shaders/render/depth.*) and engine/render share.

#include "camera_params.h"

#ifdef __cplusplus
namespace vkloco::shader_layout {
struct alignas(16) mat4 {
  vec4 columns[4];  // column-major, as GLSL
};
struct alignas(16) uvec4 {
  std::uint32_t x, y, z, w;
};
#endif

// Bound once per frame (uniform buffer, binding 0).
struct RenderUniforms {
  CameraParams camera;
  vec4 depth_range;  // near (m), far (m), 1 / far, 0
};

// Per draw (push constants): one model instance.
struct DrawPush {
  mat4 c_T_o;                // object into camera, metres
  uvec4 triangles_object;    // first triangle in the plane buffer, object id (1-based), 0, 0
};

#ifdef __cplusplus
static_assert(sizeof(mat4) == 64);
static_assert(sizeof(RenderUniforms) == 96);
static_assert(sizeof(DrawPush) == 80);
}  // namespace vkloco::shader_layout
#endif

// Rays of pixels the camera cannot unproject carry this value in x (and y).
#define VKLOCO_INVALID_RAY 1.0e30

#endif  // VKLOCO_RENDER_LAYOUT_H
