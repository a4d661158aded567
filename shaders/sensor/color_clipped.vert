#version 460
// The synthetic colour camera's chunks that reach beyond what it can project
// (render/view_chunks.hpp), first stage: the vertex in the camera frame;
// color_clipped.geom clips and projects.
#extension GL_GOOGLE_include_directive : require
#include "sensor_color_layout.h"

layout(push_constant) uniform Push { ColorDrawPush draw; };

layout(location = 0) in vec3 position_o;
layout(location = 1) in vec3 normal_o;
layout(location = 2) in vec2 uv;

layout(location = 0) out vec3 position_c;
layout(location = 1) out vec3 normal_c;
layout(location = 2) out vec2 uv_out;

void main() {
  position_c = (draw.c_T_o * vec4(position_o, 1.0)).xyz;
  normal_c = mat3(draw.c_T_o) * normal_o;
  uv_out = uv;
}
