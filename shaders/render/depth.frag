#version 460
// Exact depth: the pixel's ray (ray table) meets the triangle's plane, so depth is right
// however coarsely the distorted triangle was rasterized (DESIGN.md, tracker step 3).
#extension GL_GOOGLE_include_directive : require
#include "normal_code.glsl"
#include "render_layout.h"

layout(std140, set = 0, binding = 0) readonly buffer Uniforms { RenderUniforms u; };
layout(std430, set = 0, binding = 1) readonly buffer Rays { vec2 rays[]; };
// Each triangle's plane in its object frame: n . p + w = 0, |n| = 1.
layout(std430, set = 0, binding = 2) readonly buffer Planes { vec4 planes_o[]; };
layout(push_constant) uniform Push { DrawPush draw; };

layout(location = 0) out float depth_m;
layout(location = 1) out uint object_id;
// The triangle's exact normal in the camera, facing it (normal_code.glsl): the tracker's
// model normals at full resolution, where central differences of the depth would mix
// the faces of a crease.
layout(location = 2) out uint normal_code;

void main() {
  ivec2 px = ivec2(gl_FragCoord.xy);
  vec2 ray = rays[px.y * u.camera.size_model.x + px.x];
  if (ray.x >= VKLOCO_INVALID_RAY) discard;
  vec4 plane_o = planes_o[draw.triangles_object.x + uint(gl_PrimitiveID)];
  vec3 n_c = mat3(draw.c_T_o) * plane_o.xyz;
  float w_c = plane_o.w - dot(n_c, draw.c_T_o[3].xyz);
  float z = -w_c / dot(n_c, vec3(ray, 1.0));
  // Also rejects NaN (degenerate triangles) and grazing rays that meet the plane behind.
  if (!(z > u.depth_range.x && z < u.depth_range.y)) discard;
  depth_m = z;
  object_id = draw.triangles_object.y;
  normal_code = encode_normal(dot(n_c, vec3(ray, 1.0)) > 0.0 ? -n_c : n_c);
  gl_FragDepth = z * u.depth_range.z;
}
