#ifndef VKLOCO_SENSOR_COLOR_LAYOUT_H
#define VKLOCO_SENSOR_COLOR_LAYOUT_H
// What the synthetic colour camera's shaders (shaders/sensor/color.*) and engine/sensor
// share. mat4 and vec4 are render_layout.h's and camera_params.h's.

#include "render_layout.h"

#ifdef __cplusplus
namespace vkloco::shader_layout {
#endif

// Bound once per camera (uniform buffer, binding 0).
struct ColorUniforms {
  CameraParams camera;  // the colour camera, distortion included
  vec4 depth_range;     // near (m), far (m), far / (far - near), 0
  vec4 lighting;        // ambient, diffuse, 0, 0
};

// Per draw (push constants): one mesh of a placed model.
struct ColorDrawPush {
  mat4 c_T_o;        // object into the colour camera, metres
  vec4 base_color;   // linear RGBA, multiplies the texture
  vec4 light_c;      // unit direction towards the light in the colour camera; w: 1 if textured
};

#ifdef __cplusplus
static_assert(sizeof(ColorUniforms) == 112);
static_assert(sizeof(ColorDrawPush) == 96);
}  // namespace vkloco::shader_layout
#endif

#endif  // VKLOCO_SENSOR_COLOR_LAYOUT_H
