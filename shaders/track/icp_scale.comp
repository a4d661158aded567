#version 460
// Second pass of an ICP step with a data-driven robust scale: the median absolute
// residual from the step's histogram (icp_residuals.comp), taken as the median absolute
// deviation of the data's noise (the inliers' residuals centre on zero at the minimum),
// gives sigma = 1.4826 MAD and the kernel's scale factor * sigma; the scale is at least
// the residual below which the kept share of the correspondences lie, and the step's
// lower bound. Writes the scale the step's weights use (the data's, or the fixed one)
// and clears the histogram for the next step.
#extension GL_GOOGLE_include_directive : require
#include "track_layout.h"

layout(local_size_x = 64) in;

layout(std430, set = 0, binding = 0) readonly buffer Params { IcpParams p; };
layout(std430, set = 0, binding = 1) buffer Histogram { uint histogram[]; };
// x: the scale the step uses (m), y: the median absolute residual (m), z: residuals counted.
layout(std430, set = 0, binding = 2) writeonly buffer Scale { vec4 scale; };
layout(std430, set = 0, binding = 3) readonly buffer State { IcpState state; };

shared uint counts[ICP_HISTOGRAM_BINS];

// The value below which `rank` of the counted residuals lie, interpolated geometrically
// inside its log-spaced bin (linearly in bin 0).
float residual_at_rank(float rank) {
  const float width = pow(float(ICP_HISTOGRAM_MAX_M / ICP_HISTOGRAM_MIN_M), 1.0 / float(ICP_HISTOGRAM_BINS - 1));
  float below = 0.0;
  for (uint b = 0u; b < ICP_HISTOGRAM_BINS; ++b) {
    float c = float(counts[b]);
    if (below + c >= rank && c > 0.0) {
      float f = (rank - below) / c;
      if (b == 0u) return f * float(ICP_HISTOGRAM_MIN_M);
      return float(ICP_HISTOGRAM_MIN_M) * pow(width, float(b - 1u) + f);
    }
    below += c;
  }
  return float(ICP_HISTOGRAM_MAX_M);
}

void main() {
  for (uint b = gl_LocalInvocationIndex; b < ICP_HISTOGRAM_BINS; b += gl_WorkGroupSize.x) {
    counts[b] = histogram[b];
    histogram[b] = 0u;
  }
  barrier();
  if (gl_LocalInvocationIndex != 0u) return;
  float total = 0.0;
  for (uint b = 0u; b < ICP_HISTOGRAM_BINS; ++b) total += float(counts[b]);
  // Without residuals no weight is computed: the step adds nothing.
  float median_m = total > 0.0 ? residual_at_rank(0.5 * total) : 0.0;
  float kept_m = total > 0.0 ? residual_at_rank(p.robust.z * total) : 0.0;
  float data_scale_m = max(max(p.robust.x * float(ICP_MAD_TO_SIGMA) * median_m, kept_m), state.step.x);
  scale = vec4(p.robust.y != 0.0 ? data_scale_m : p.gates.z, median_m, total, 0.0);
}
