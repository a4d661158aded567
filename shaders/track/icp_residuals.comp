#version 460
// First pass of an ICP step with a data-driven robust scale: the histogram of the step's
// absolute point-to-plane residuals at the current guess, from which icp_scale.comp
// takes their median (the scale's estimate of the data's noise). Counts are integers
// added with atomics, so the histogram is the same whatever the order.
#extension GL_GOOGLE_include_directive : require
#include "icp_association.glsl"

layout(std430, set = 0, binding = 7) buffer Histogram { uint histogram[]; };

shared uint bins[ICP_HISTOGRAM_BINS];

void main() {
  load_step();
  for (uint b = gl_LocalInvocationIndex; b < ICP_HISTOGRAM_BINS; b += gl_WorkGroupSize.x) bins[b] = 0u;
  barrier();
  uint stride = point_list_stride(), k = gl_GlobalInvocationID.x, n = point_list_count();
  for (uint j = 0u; j < n; ++j) {
    Correspondence c;
    if (associate(j * stride + k, c)) atomicAdd(bins[residual_bin(abs(c.r))], 1u);
  }
  barrier();
  for (uint b = gl_LocalInvocationIndex; b < ICP_HISTOGRAM_BINS; b += gl_WorkGroupSize.x) {
    if (bins[b] != 0u) atomicAdd(histogram[b], bins[b]);
  }
}
