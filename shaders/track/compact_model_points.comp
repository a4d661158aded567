#version 460
// Gathers the rendered model's pixels that have a normal (and so a vertex) at one pyramid level
// into a list, once per frame, so that every ICP step of that level visits the model's
// pixels only, not the rectangle around them (DESIGN.md, tracker step 5). Invocation k of
// this kernel walks the rectangle as the grid-stride cursor does and appends its pixels
// to its own column of the list (entry j at j * S + k, S invocations in all): no atomics,
// the order is fixed, and the ICP kernel's invocation k, dispatched with the same S,
// reads the same column back, so the sums stay bit-reproducible. The per-workgroup counts
// are added up by gpu/reduce_sum_final.comp into the model's pixel count (the silhouette
// of the inlier ratio, step 6).
#extension GL_GOOGLE_include_directive : require
#include "normal_code.glsl"
#include "rect_cursor.glsl"
#include "track_layout.h"
#define REDUCTION_WIDTH 1
#include "reduction.glsl"

layout(local_size_x = REDUCTION_WORKGROUP_SIZE) in;

layout(std430, set = 0, binding = 0) readonly buffer Depth { float depth_m[]; };
layout(std430, set = 0, binding = 1) readonly buffer Rays { vec2 rays[]; };
layout(std430, set = 0, binding = 2) readonly buffer Normals { uint normals[]; };  // normal_code.glsl
// Entry e is points[2e] (vertex, w = 1) and points[2e + 1] (normal).
layout(std430, set = 0, binding = 3) writeonly buffer Points { vec4 points[]; };
layout(std430, set = 0, binding = 4) writeonly buffer Counts { uint counts[]; };
layout(std430, set = 0, binding = 5) writeonly buffer Partials { float partials[]; };
layout(push_constant) uniform Push { CompactPush p; };

void main() {
  uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  uint k = gl_GlobalInvocationID.x;
  uint n = 0u;
  for (RectCursor c = rect_cursor(p.rect, gl_WorkGroupSize.x); rect_cursor_inside(c, p.rect); rect_cursor_advance(c, p.rect)) {
    uint i = uint(c.q.y) * p.size.x + uint(c.q.x);
    uint code = normals[i];
    // A normal is valid only where the pixel has a vertex.
    if (code == 0u) continue;
    float d = depth_m[i];
    uint e = n * stride + k;
    points[2u * e] = vec4(rays[i] * d, d, 1.0);
    points[2u * e + 1u] = decode_normal(code);
    ++n;
  }
  counts[k] = n;
  float v[REDUCTION_WIDTH];
  v[0] = float(n);
  float total = workgroup_reduce(v);
  if (gl_LocalInvocationIndex == 0) partials[gl_WorkGroupID.x] = total;
}
