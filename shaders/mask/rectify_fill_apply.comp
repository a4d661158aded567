#version 460
// Depth rectification, step 3b: writes the fills rectify_fill_evaluate.comp listed and
// lists the filled pixels' neighbours, once each, as the next pass's candidates (listed[]
// marks those already in the list; the next evaluation clears the marks).
#extension GL_GOOGLE_include_directive : require
#include "mask_layout.h"

layout(local_size_x = 256) in;

layout(std140, set = 0, binding = 0) uniform Params { RectifyParams p; };
layout(std430, set = 0, binding = 1) buffer Depth { float depth_m[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Candidates { uint candidates[]; };  // next pass's
layout(std430, set = 0, binding = 3) buffer ListCounts { uint list_counts[]; };
layout(std430, set = 0, binding = 4) readonly buffer Fills { uvec2 fills[]; };
layout(std430, set = 0, binding = 5) readonly buffer FillCounts { uint fill_counts[]; };
layout(std430, set = 0, binding = 6) buffer Listed { uint listed[]; };
layout(push_constant) uniform Push { FillPush push; };

void main() {
  int width = int(p.sizes.z);
  int height = int(p.sizes.w);
  uint out_list = 1u - push.pass.y;
  uint items = fill_counts[push.pass.x];
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint k = gl_GlobalInvocationID.x; k < items; k += stride) {
    uvec2 fill = fills[k];
    depth_m[fill.x] = uintBitsToFloat(fill.y);
    ivec2 q = ivec2(int(fill.x % uint(width)), int(fill.x / uint(width)));
    for (int dv = -1; dv <= 1; ++dv) {
      for (int du = -1; du <= 1; ++du) {
        ivec2 n = q + ivec2(du, dv);
        if ((du == 0 && dv == 0) || n.x < 1 || n.y < 1 || n.x + 1 >= width || n.y + 1 >= height) continue;
        uint j = uint(n.y) * uint(width) + uint(n.x);
        if (atomicExchange(listed[j], 1u) == 0u) candidates[atomicAdd(list_counts[out_list], 1u)] = j;
      }
    }
  }
}
