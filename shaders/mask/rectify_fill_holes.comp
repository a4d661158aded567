#version 460
// Depth rectification, step 3: one pass of the one-pixel hole fill, reading one buffer and
// writing the other as the CPU reference's pass does (mask::rectify_depth_to_color), so
// that the pixels' order does not matter; the host runs passes until one fills nothing.
// The rule and its arithmetic are the reference's, in the same order: the four lines
// through the pixel, the sum of their ends in double, the spread of the ends against the
// relative tolerance, the mean rounded to the nearest float.
#extension GL_GOOGLE_include_directive : require
#include "rect_cursor.glsl"
#include "mask_layout.h"
#include "nearest_float.glsl"

layout(local_size_x = 256) in;

layout(std140, set = 0, binding = 0) uniform Params { RectifyParams p; };
layout(std430, set = 0, binding = 1) readonly buffer Source { float source_m[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Filled { float filled_m[]; };
layout(std430, set = 0, binding = 3) buffer FillCounts { uint fill_counts[]; };
layout(push_constant) uniform Push { FillPush push; };

float depth_at(ivec2 q) { return source_m[uint(q.y) * p.sizes.z + uint(q.x)]; }

void main() {
  int width = int(p.sizes.z);
  int height = int(p.sizes.w);
  ivec4 rect = ivec4(0, 0, width, height);
  const ivec2 lines[4] = ivec2[4](ivec2(1, 0), ivec2(0, 1), ivec2(1, 1), ivec2(1, -1));
  uint filled = 0u;
  for (RectCursor c = rect_cursor(rect, gl_WorkGroupSize.x); rect_cursor_inside(c, rect); rect_cursor_advance(c, rect)) {
    uint i = uint(c.q.y) * uint(width) + uint(c.q.x);
    float depth = source_m[i];
    filled_m[i] = depth;
    if (depth > 0.0 || c.q.x < 1 || c.q.y < 1 || c.q.x + 1 >= width || c.q.y + 1 >= height) continue;
    int line_count = 0;
    precise double sum_m = 0.0;
    float min_m = uintBitsToFloat(0x7F800000u);  // +infinity
    float max_m = 0.0;
    for (int k = 0; k < 4; ++k) {
      float a = depth_at(c.q + lines[k]);
      float b = depth_at(c.q - lines[k]);
      if (a <= 0.0 || b <= 0.0) continue;
      ++line_count;
      sum_m = sum_m + (double(a) + double(b));
      min_m = min(min_m, min(a, b));
      max_m = max(max_m, max(a, b));
    }
    if (line_count < 2) continue;
    precise float spread_m = max_m - min_m;
    if (double(spread_m) > p.options.x * double(min_m)) continue;
    precise double mean_m = sum_m / double(2 * line_count);
    filled_m[i] = nearest_float(mean_m);
    ++filled;
  }
  if (filled > 0u) atomicAdd(fill_counts[push.pass.x], filled);
}
