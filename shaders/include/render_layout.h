#ifndef VKLOCO_RENDER_LAYOUT_H
#define VKLOCO_RENDER_LAYOUT_H
// What the depth renderer's shaders (shaders/render/depth.*) and engine/render share.

#include "camera_params.h"

#ifdef __cplusplus
namespace vkloco::shader_layout {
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
static_assert(sizeof(RenderUniforms) == 96);
static_assert(sizeof(DrawPush) == 80);
}  // namespace vkloco::shader_layout
#endif

#endif  // VKLOCO_RENDER_LAYOUT_H
