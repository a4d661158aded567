#version 460
// Second pass of the ICP reduction: one workgroup adds the per-workgroup sums in a fixed
// order and writes the object's 29 floats and the step's robust scale, the only data
// that leave the GPU.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "track_layout.h"
#define REDUCTION_WIDTH ICP_SUMS
#include "reduction.glsl"

layout(local_size_x = REDUCTION_WORKGROUP_SIZE) in;

layout(std430, set = 0, binding = 0) readonly buffer Partials { float partials[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Results { float results[]; };
layout(std430, set = 0, binding = 2) readonly buffer Scale { vec4 scale; };  // x: metres
layout(push_constant) uniform Push { ReducePush p; };

void main() {
  float sums[ICP_SUMS];
  [[unroll]] for (int k = 0; k < ICP_SUMS; ++k) sums[k] = 0.0;
  for (uint g = gl_LocalInvocationIndex; g < p.groups_offset.x; g += REDUCTION_WORKGROUP_SIZE) {
    [[unroll]] for (int k = 0; k < ICP_SUMS; ++k) sums[k] += partials[g * ICP_SUMS + k];
  }
  float total = workgroup_reduce(sums);
  if (gl_LocalInvocationIndex < ICP_SUMS) results[p.groups_offset.y + gl_LocalInvocationIndex] = total;
  if (gl_LocalInvocationIndex == ICP_SUMS) results[p.groups_offset.y + ICP_SUMS] = scale.x;
}
