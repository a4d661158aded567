#version 460
// Second pass of the two-pass sum: one workgroup adds the partials in a fixed order.
#extension GL_GOOGLE_include_directive : require
#define REDUCTION_WIDTH 1
#include "reduction.glsl"

layout(local_size_x = REDUCTION_WORKGROUP_SIZE) in;

layout(std430, set = 0, binding = 0) readonly buffer Partials { float partials[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Total { float total; };
layout(push_constant) uniform Push { uint count; } push;

void main() {
  float v[REDUCTION_WIDTH];
  v[0] = 0.0;
  for (uint i = gl_LocalInvocationIndex; i < push.count; i += REDUCTION_WORKGROUP_SIZE) v[0] += partials[i];
  float sum = workgroup_reduce(v);
  if (gl_LocalInvocationIndex == 0) total = sum;
}
