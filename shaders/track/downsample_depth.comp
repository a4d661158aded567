#version 460
// Depth pyramid step (DESIGN.md, tracker step 2): each pixel of the coarser level averages
// its 2 x 2 source block, skipping invalid pixels and those farther than the depth jump
// from the block's nearest surface, so that levels never blend two surfaces at an edge.
#extension GL_GOOGLE_include_directive : require
#include "track_layout.h"

layout(local_size_x = 16, local_size_y = 16) in;

layout(std430, set = 0, binding = 0) readonly buffer Source { float source_m[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Target { float target_m[]; };
layout(push_constant) uniform Push { PyramidPush p; };

void main() {
  uvec2 q = gl_GlobalInvocationID.xy;
  if (q.x >= p.size.x || q.y >= p.size.y) return;
  float d[4];
  float nearest = 1.0e30;
  for (uint k = 0; k < 4; ++k) {
    uvec2 s = 2 * q + uvec2(k & 1, k >> 1);
    d[k] = source_m[s.y * p.size.z + s.x];
    if (d[k] > 0.0) nearest = min(nearest, d[k]);
  }
  float sum = 0.0;
  float count = 0.0;
  for (uint k = 0; k < 4; ++k) {
    if (d[k] > 0.0 && d[k] - nearest <= p.thresholds.x) {
      sum += d[k];
      count += 1.0;
    }
  }
  target_m[q.y * p.size.x + q.x] = count > 0.0 ? sum / count : 0.0;
}
