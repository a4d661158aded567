#version 460
// Distorted depth rendering (DESIGN.md, tracker step 3): each vertex is projected with the
// real camera's model, so straight model edges must be short (subdivided at load time).
// Only chunks that lie wholly where the camera projects come here (render/view_chunks.hpp);
// the others go through depth_clipped.vert and .geom.
#extension GL_GOOGLE_include_directive : require
#include "render_layout.h"
#include "view_clip.glsl"

layout(std140, set = 0, binding = 0) readonly buffer Uniforms { RenderUniforms u; };
layout(push_constant) uniform Push { DrawPush draw; };

layout(location = 0) in vec3 position_o;

void main() {
  vec2 uv = image_position(u.camera, (draw.c_T_o * vec4(position_o, 1.0)).xyz);
  vec2 size = vec2(u.camera.size_model.xy);
  // Pixel centres sit at integer coordinates; NDC -1 is the left edge of pixel 0.
  gl_Position = vec4((uv + 0.5) / size * 2.0 - 1.0, 0.5, 1.0);
}
