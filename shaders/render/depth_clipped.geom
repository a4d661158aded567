#version 460
// Distorted depth rendering of the chunks that need clipping, second stage: the part of each triangle the camera sees
// (view_clip.glsl), its vertices projected with the real camera's model. depth.frag
// computes the depth of each pixel from the triangle's plane, found by gl_PrimitiveID.
#extension GL_GOOGLE_include_directive : require
#include "render_layout.h"
#include "view_clip.glsl"

layout(triangles) in;
layout(triangle_strip, max_vertices = VKLOCO_CLIP_MAX_VERTICES) out;

layout(std140, set = 0, binding = 0) readonly buffer Uniforms { RenderUniforms u; };

layout(location = 0) in vec3 position_c[];

void main() {
  const vec3 triangle_c[3] = vec3[3](position_c[0], position_c[1], position_c[2]);
  const ClipPolygon polygon = clip_to_view(u.camera, triangle_c, u.depth_range.x);
  const vec2 size = vec2(u.camera.size_model.xy);
  for (int k = 0; k < polygon.count; ++k) {
    const vec2 uv = image_position(u.camera, polygon.p_c[strip_vertex(k, polygon.count)]);
    // Pixel centres sit at integer coordinates; NDC -1 is the left edge of pixel 0.
    gl_Position = vec4((uv + 0.5) / size * 2.0 - 1.0, 0.5, 1.0);
    gl_PrimitiveID = gl_PrimitiveIDIn;
    EmitVertex();
  }
}
