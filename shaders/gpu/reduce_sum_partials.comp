#version 460
// First pass of the two-pass sum: each of a fixed number of workgroups adds a fixed,
// strided share of the input, and writes one partial sum.
#extension GL_GOOGLE_include_directive : require
#define REDUCTION_WIDTH 1
#include "reduction.glsl"

layout(local_size_x = REDUCTION_WORKGROUP_SIZE) in;

layout(std430, set = 0, binding = 0) readonly buffer Input { float values[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Partials { float partials[]; };
layout(push_constant) uniform Push { uint count; } push;

void main() {
  uint stride = gl_NumWorkGroups.x * REDUCTION_WORKGROUP_SIZE;
  float v[REDUCTION_WIDTH];
  v[0] = 0.0;
  for (uint i = gl_GlobalInvocationID.x; i < push.count; i += stride) v[0] += values[i];
  float total = workgroup_reduce(v);
  if (gl_LocalInvocationIndex == 0) partials[gl_WorkGroupID.x] = total;
}
