#version 460
// The synthetic colour camera: every vertex projected with the colour camera's own
// distortion model (camera.glsl), like the depth renderer does for the depth camera. Only
// chunks wholly in view come here (render/view_chunks.hpp); the others go through
// color_clipped.vert and .geom.
#extension GL_GOOGLE_include_directive : require
#include "sensor_color_layout.h"
#include "sensor_color_vertex.glsl"

layout(std140, set = 0, binding = 0) readonly buffer Uniforms { ColorUniforms u; };
layout(push_constant) uniform Push { ColorDrawPush draw; };

layout(location = 0) in vec3 position_o;
layout(location = 1) in vec3 normal_o;
layout(location = 2) in vec2 uv;

layout(location = 0) noperspective out vec3 position_c_over_z;
layout(location = 1) noperspective out vec3 normal_c_over_z;
layout(location = 2) noperspective out vec2 uv_over_z;
layout(location = 3) noperspective out float inverse_z;

void main() {
  ColorVertex v = color_vertex(u.camera, u.depth_range, (draw.c_T_o * vec4(position_o, 1.0)).xyz,
                               mat3(draw.c_T_o) * normal_o, uv);
  position_c_over_z = v.position_c_over_z;
  normal_c_over_z = v.normal_c_over_z;
  uv_over_z = v.uv_over_z;
  inverse_z = v.inverse_z;
  gl_Position = v.position;
}
