#version 460
// The synthetic colour camera: every vertex projected with the colour camera's own
// distortion model (camera.glsl), like the depth renderer does for the depth camera.
#extension GL_GOOGLE_include_directive : require
#include "camera.glsl"
#include "sensor_color_layout.h"

layout(std140, set = 0, binding = 0) uniform Uniforms { ColorUniforms u; };
layout(push_constant) uniform Push { ColorDrawPush draw; };

layout(location = 0) in vec3 position_o;
layout(location = 1) in vec3 normal_o;
layout(location = 2) in vec2 uv;

// The distortion makes the projection non-projective, so the rasterizer cannot correct
// for perspective itself: attributes go divided by z and are divided back per fragment.
layout(location = 0) noperspective out vec3 position_c_over_z;
layout(location = 1) noperspective out vec3 normal_c_over_z;
layout(location = 2) noperspective out vec2 uv_over_z;
layout(location = 3) noperspective out float inverse_z;

// As in render/depth.vert: a vertex the model cannot project goes far outside the image
// along its own direction, so that edges towards it leave the image instead of folding
// back into it.
vec2 outside_image(vec3 p_c) {
  vec2 direction = length(p_c.xy) > 0.0 ? normalize(p_c.xy) : vec2(1.0, 0.0);
  vec2 centre = u.camera.focal_principal.zw;
  return centre + direction * 4.0 * float(max(u.camera.size_model.x, u.camera.size_model.y));
}

void main() {
  vec3 p_c = (draw.c_T_o * vec4(position_o, 1.0)).xyz;
  vec2 px;
  if (!camera_project(u.camera, p_c, px)) px = outside_image(p_c);
  float near = u.depth_range.x;
  float z = max(p_c.z, near);
  inverse_z = 1.0 / z;
  position_c_over_z = p_c * inverse_z;
  normal_c_over_z = mat3(draw.c_T_o) * normal_o * inverse_z;
  uv_over_z = uv * inverse_z;
  // The standard projective depth, affine in screen space for planar triangles, so the
  // depth test is right with w = 1; a vertex behind the camera lies beyond the far plane.
  float depth = p_c.z > 0.0 ? u.depth_range.z * (1.0 - near / p_c.z) : 2.0;
  vec2 size = vec2(u.camera.size_model.xy);
  gl_Position = vec4((px + 0.5) / size * 2.0 - 1.0, depth, 1.0);
}
