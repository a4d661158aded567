#version 460
// The colour image resampled into the undistorted pinhole (engine/mask/
// gpu_color_undistortion.cpp): bilinear at the precomputed source pixel of each pinhole
// pixel, black (alpha 0) where it has none. Images are tightly packed bytes (RGB or RGBA),
// so an invocation writes one 32-bit word of the output, whichever pixels and channels its
// four bytes belong to: no two invocations write the same word. The arithmetic is the CPU
// reference's (mask::ColorUndistortion::apply) in float, unfused (`precise`), and its
// lround, so both give the same bytes.
#extension GL_GOOGLE_include_directive : require
#include "rect_cursor.glsl"
#include "mask_layout.h"

layout(local_size_x = 256) in;

layout(std430, set = 0, binding = 0) readonly buffer SourcePixels { vec2 source_px[]; };  // x < 0: none
layout(std430, set = 0, binding = 1) readonly buffer Color { uint color_bytes[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Undistorted { uint undistorted_bytes[]; };
layout(push_constant) uniform Push { UndistortPush p; };

float color_byte(int u, int v, uint channel) {
  uint k = (uint(v) * p.color_size.x + uint(u)) * p.color_size.z + channel;
  return float((color_bytes[k >> 2u] >> (8u * (k & 3u))) & 0xFFu);
}

// std::lround of a value in [0, 255]: half away from zero, exact (floor(x + 0.5) is not:
// 0.49999997 + 0.5 rounds to 1).
uint round_half_up(float x) {
  float whole = floor(x);
  return uint(whole) + (x - whole >= 0.5 ? 1u : 0u);
}

uint resampled_byte(uint k) {
  uint channels = p.color_size.z;
  uint pixel = k / channels;
  uint channel = k - pixel * channels;
  vec2 uv = source_px[pixel];
  if (uv.x < 0.0) return 0u;
  int width = int(p.color_size.x);
  int height = int(p.color_size.y);
  int u0 = min(int(uv.x), max(width - 2, 0));
  int v0 = min(int(uv.y), max(height - 2, 0));
  int u1 = min(u0 + 1, width - 1);
  int v1 = min(v0 + 1, height - 1);
  precise float a = uv.x - float(u0);
  precise float b = uv.y - float(v0);
  precise float top = (1.0 - a) * color_byte(u0, v0, channel) + a * color_byte(u1, v0, channel);
  precise float bottom = (1.0 - a) * color_byte(u0, v1, channel) + a * color_byte(u1, v1, channel);
  precise float value = clamp((1.0 - b) * top + b * bottom, 0.0, 255.0);
  return round_half_up(value);
}

void main() {
  uint bytes = p.output_size.y;
  int words = int((bytes + 3u) / 4u);
  ivec4 rect = ivec4(0, 0, words, 1);
  for (RectCursor c = rect_cursor(rect, gl_WorkGroupSize.x); rect_cursor_inside(c, rect); rect_cursor_advance(c, rect)) {
    uint word = 0u;
    for (uint b = 0u; b < 4u; ++b) {
      uint k = uint(c.q.x) * 4u + b;
      if (k < bytes) word |= resampled_byte(k) << (8u * b);
    }
    undistorted_bytes[c.q.x] = word;
  }
}
