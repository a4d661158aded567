#version 460
// The synthetic colour camera's chunks that need clipping, second stage: the part of each
// triangle the camera sees (view_clip.glsl), its attributes interpolated in the camera
// frame at the vertices the clipping adds.
#extension GL_GOOGLE_include_directive : require
#include "sensor_color_layout.h"
#include "sensor_color_vertex.glsl"

layout(triangles) in;
layout(triangle_strip, max_vertices = VKLOCO_CLIP_MAX_VERTICES) out;

layout(std140, set = 0, binding = 0) readonly buffer Uniforms { ColorUniforms u; };

layout(location = 0) in vec3 position_c[];
layout(location = 1) in vec3 normal_c[];
layout(location = 2) in vec2 uv_in[];

layout(location = 0) noperspective out vec3 position_c_over_z;
layout(location = 1) noperspective out vec3 normal_c_over_z;
layout(location = 2) noperspective out vec2 uv_over_z;
layout(location = 3) noperspective out float inverse_z;

void main() {
  const vec3 triangle_c[3] = vec3[3](position_c[0], position_c[1], position_c[2]);
  const ClipPolygon polygon = clip_to_view(u.camera, triangle_c, u.depth_range.x);
  for (int k = 0; k < polygon.count; ++k) {
    const int i = strip_vertex(k, polygon.count);
    const vec3 w = polygon.weights[i];
    ColorVertex v = color_vertex(u.camera, u.depth_range, polygon.p_c[i],
                                 w.x * normal_c[0] + w.y * normal_c[1] + w.z * normal_c[2],
                                 w.x * uv_in[0] + w.y * uv_in[1] + w.z * uv_in[2]);
    position_c_over_z = v.position_c_over_z;
    normal_c_over_z = v.normal_c_over_z;
    uv_over_z = v.uv_over_z;
    inverse_z = v.inverse_z;
    gl_Position = v.position;
    EmitVertex();
  }
}
