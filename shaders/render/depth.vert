#version 460
// Distorted depth rendering (DESIGN.md, tracker step 3): each vertex is projected with the
// real camera's model, so straight model edges must be short (subdivided at load time).
#extension GL_GOOGLE_include_directive : require
#include "camera.glsl"
#include "render_layout.h"

layout(std140, set = 0, binding = 0) uniform Uniforms { RenderUniforms u; };
layout(push_constant) uniform Push { DrawPush draw; };

layout(location = 0) in vec3 position_o;

// A vertex the model cannot project (behind the camera or beyond the metric radius, where
// the polynomial folds back) is pushed far outside the image along its own direction, so
// that edges towards it leave the image where the true edge does, instead of folding back
// into it. Fragments beyond the valid disc are discarded by the ray table.
vec2 outside_image(vec3 p_c) {
  vec2 direction = length(p_c.xy) > 0.0 ? normalize(p_c.xy) : vec2(1.0, 0.0);
  vec2 centre = u.camera.focal_principal.zw;
  return centre + direction * 4.0 * float(max(u.camera.size_model.x, u.camera.size_model.y));
}

void main() {
  vec3 p_c = (draw.c_T_o * vec4(position_o, 1.0)).xyz;
  vec2 uv;
  if (!camera_project(u.camera, p_c, uv)) uv = outside_image(p_c);
  vec2 size = vec2(u.camera.size_model.xy);
  // Pixel centres sit at integer coordinates; NDC -1 is the left edge of pixel 0.
  gl_Position = vec4((uv + 0.5) / size * 2.0 - 1.0, 0.5, 1.0);
}
