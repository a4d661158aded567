#version 460
// Depth rectification, step 3a: which holes one pass of the one-pixel hole fill fills, and
// with what (mask::rectify_depth_to_color's rule and arithmetic, in the same order: the
// four lines through the pixel, the sum of their ends in double, their spread against the
// relative tolerance, the mean rounded to the nearest float). It reads the depth and only
// lists the fills, which rectify_fill_apply.comp writes after a barrier: every pixel of a
// pass sees the depth of the pass before, as in the reference, whatever the order of the
// invocations. The first pass looks at every pixel; later ones only at the neighbours of
// the pixels the pass before filled, the only holes whose lines can have changed, so that
// the tens of passes a tilted splat lattice needs cost what they fill, not the image.
#extension GL_GOOGLE_include_directive : require
#include "mask_layout.h"
#include "nearest_float.glsl"

layout(local_size_x = 256) in;

layout(std140, set = 0, binding = 0) uniform Params { RectifyParams p; };
layout(std430, set = 0, binding = 1) readonly buffer Depth { float depth_m[]; };
layout(std430, set = 0, binding = 2) buffer Candidates { uint candidates[]; };  // this pass's
layout(std430, set = 0, binding = 3) buffer ListCounts { uint list_counts[]; };  // FillPush
layout(std430, set = 0, binding = 4) writeonly buffer Fills { uvec2 fills[]; };  // pixel, depth bits
layout(std430, set = 0, binding = 5) buffer FillCounts { uint fill_counts[]; };
layout(std430, set = 0, binding = 6) buffer Listed { uint listed[]; };  // 1 while in a candidate list
layout(push_constant) uniform Push { FillPush push; };

float depth_at(ivec2 q) { return depth_m[uint(q.y) * p.sizes.z + uint(q.x)]; }

// The fill of hole q, or 0 where the rule leaves it.
float filled_depth(ivec2 q) {
  const ivec2 lines[4] = ivec2[4](ivec2(1, 0), ivec2(0, 1), ivec2(1, 1), ivec2(1, -1));
  int line_count = 0;
  precise double sum_m = 0.0;
  float min_m = uintBitsToFloat(0x7F800000u);  // +infinity
  float max_m = 0.0;
  for (int k = 0; k < 4; ++k) {
    float a = depth_at(q + lines[k]);
    float b = depth_at(q - lines[k]);
    if (a <= 0.0 || b <= 0.0) continue;
    ++line_count;
    sum_m = sum_m + (double(a) + double(b));
    min_m = min(min_m, min(a, b));
    max_m = max(max_m, max(a, b));
  }
  if (line_count < 2) return 0.0;
  precise float spread_m = max_m - min_m;
  if (double(spread_m) > p.options.x * double(min_m)) return 0.0;
  precise double mean_m = sum_m / double(2 * line_count);
  return nearest_float(mean_m);
}

void main() {
  int width = int(p.sizes.z);
  int height = int(p.sizes.w);
  bool every_pixel = push.pass.z != 0u;
  uint in_list = push.pass.y;
  // The list the apply step fills next starts empty; nothing else here touches it.
  if (gl_GlobalInvocationID.x == 0u) list_counts[1u - in_list] = 0u;
  uint items = every_pixel ? uint(width * height) : list_counts[in_list];
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint k = gl_GlobalInvocationID.x; k < items; k += stride) {
    uint i = every_pixel ? k : candidates[k];
    if (!every_pixel) listed[i] = 0u;
    ivec2 q = ivec2(int(i % uint(width)), int(i / uint(width)));
    if (depth_m[i] > 0.0 || q.x < 1 || q.y < 1 || q.x + 1 >= width || q.y + 1 >= height) continue;
    float depth = filled_depth(q);
    if (depth > 0.0) fills[atomicAdd(fill_counts[push.pass.x], 1u)] = uvec2(i, floatBitsToUint(depth));
  }
}
