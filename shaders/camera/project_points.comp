#version 460
// Projects camera-frame points with camera.glsl: the GPU twin of engine/camera's model,
// which tests compare with the CPU on every pixel.
#extension GL_GOOGLE_include_directive : require
#include "camera.glsl"

layout(local_size_x = 64) in;

layout(std140, set = 0, binding = 0) uniform Camera { CameraParams camera; };
layout(std430, set = 0, binding = 1) readonly buffer Points { vec4 points_c[]; };
// (u, v, valid, 0) per point.
layout(std430, set = 0, binding = 2) writeonly buffer Pixels { vec4 pixels[]; };
layout(push_constant) uniform Push { uint count; } push;

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= push.count) return;
  vec2 uv;
  bool valid = camera_project(camera, points_c[i].xyz, uv);
  pixels[i] = vec4(uv, valid ? 1.0 : 0.0, 0.0);
}
