#version 460
// Depth pyramid step (DESIGN.md, tracker step 2): each pixel of the coarser level averages
// its 2 x 2 source block, skipping invalid pixels and those farther than the depth jump
// from the block's nearest surface, so that levels never blend two surfaces at an edge.
// Only the rectangle around the objects is computed (work proportional to their pixels).
#extension GL_GOOGLE_include_directive : require
#include "track_layout.h"

layout(local_size_x = 256) in;

layout(std430, set = 0, binding = 0) readonly buffer Source { float source_m[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Target { float target_m[]; };
layout(push_constant) uniform Push { PyramidPush p; };

float source_at(ivec2 s) {
  if (any(lessThan(s, p.source_rect.xy)) || any(greaterThanEqual(s, p.source_rect.zw))) return 0.0;
  return source_m[uint(s.y) * p.size.z + uint(s.x)];
}

void compute_pixel(ivec2 q) {
  float d[4];
  float nearest = 1.0e30;
  for (int k = 0; k < 4; ++k) {
    d[k] = source_at(2 * q + ivec2(k & 1, k >> 1));
    if (d[k] > 0.0) nearest = min(nearest, d[k]);
  }
  float sum = 0.0;
  float count = 0.0;
  for (int k = 0; k < 4; ++k) {
    if (d[k] > 0.0 && d[k] - nearest <= p.thresholds.x) {
      sum += d[k];
      count += 1.0;
    }
  }
  target_m[uint(q.y) * p.size.x + uint(q.x)] = count > 0.0 ? sum / count : 0.0;
}

// A grid-stride loop over the rectangle with as few workgroups as the device needs
// (Context::grid_stride_groups): lavapipe pays a fixed cost per workgroup.
void main() {
  uint rect_w = uint(p.rect.z - p.rect.x);
  uint count = rect_w * uint(p.rect.w - p.rect.y);
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  for (uint k = gl_GlobalInvocationID.x; k < count; k += stride) {
    compute_pixel(p.rect.xy + ivec2(int(k % rect_w), int(k / rect_w)));
  }
}
