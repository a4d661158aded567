#version 460
// Depth pyramid step (DESIGN.md, tracker step 2): each pixel of the coarser level averages
// its 2 x 2 source block, skipping invalid pixels and those farther than the depth jump
// from the block's nearest surface, so that levels never blend two surfaces at an edge.
// Only the rectangle around the objects is computed (work proportional to their pixels).
#extension GL_GOOGLE_include_directive : require
#include "rect_cursor.glsl"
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

void main() {
  for (RectCursor c = rect_cursor(p.rect, gl_WorkGroupSize.x); rect_cursor_inside(c, p.rect); rect_cursor_advance(c, p.rect)) {
    compute_pixel(c.q);
  }
}
