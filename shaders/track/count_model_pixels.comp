#version 460
// Counts the rendered model's pixels that have a vertex and a normal at level 0: the
// silhouette against which the tracker's inlier ratio is measured (DESIGN.md, step 6).
// First pass; gpu/reduce_sum_final.comp adds the partials.
#extension GL_GOOGLE_include_directive : require
#include "rect_cursor.glsl"
#include "track_layout.h"
#define REDUCTION_WIDTH 1
#include "reduction.glsl"

layout(local_size_x = REDUCTION_WORKGROUP_SIZE) in;

layout(std430, set = 0, binding = 0) readonly buffer Vertices { vec4 vertices[]; };
layout(std430, set = 0, binding = 1) readonly buffer Normals { vec4 normals[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Partials { float partials[]; };
layout(push_constant) uniform Push { uvec4 size; ivec4 rect; } p;  // size: width, height

void main() {
  float v[REDUCTION_WIDTH];
  v[0] = 0.0;
  for (RectCursor c = rect_cursor(p.rect, gl_WorkGroupSize.x); rect_cursor_inside(c, p.rect); rect_cursor_advance(c, p.rect)) {
    uint i = uint(c.q.y) * p.size.x + uint(c.q.x);
    if (vertices[i].w != 0.0 && normals[i].w != 0.0) v[0] += 1.0;
  }
  float total = workgroup_reduce(v);
  if (gl_LocalInvocationIndex == 0) partials[gl_WorkGroupID.x] = total;
}
