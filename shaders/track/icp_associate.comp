#version 460
// One point-to-plane ICP step at one pyramid level (DESIGN.md, tracker step 5; paper
// eq. 3-4): every correspondence (icp_association.glsl) adds its row [n, p x n], weighted
// by the robust kernel at the step's scale (icp_scale.comp), to the 29 sums, which the
// workgroups reduce in a fixed order.
#extension GL_GOOGLE_include_directive : require
// Constant indices keep the 29 sums in registers; a dynamically indexed array would live
// in memory.
#extension GL_EXT_control_flow_attributes : require
#include "icp_association.glsl"
#define REDUCTION_WIDTH ICP_SUMS
#include "reduction.glsl"

layout(std430, set = 0, binding = 7) writeonly buffer Partials { float partials[]; };
layout(std430, set = 0, binding = 8) readonly buffer Scale { vec4 scale; };  // x: metres

float robust_weight(float r, float scale_m) {
  int kernel = int(p.gates.w);
  float a = abs(r);
  if (kernel == ICP_ROBUST_HUBER) return a <= scale_m ? 1.0 : scale_m / a;
  if (kernel == ICP_ROBUST_TUKEY) {
    float t = a / scale_m;
    return t < 1.0 ? (1.0 - t * t) * (1.0 - t * t) : 0.0;
  }
  return 1.0;
}

void add_row(Correspondence c, float w, inout float sums[ICP_SUMS]) {
  // The row J = [n, p x n] with n the moved model normal (held fixed within the step); JtJ's upper triangle row by row,
  // written out so that every index is a constant.
  vec3 n = c.normal;
  vec3 x = cross(c.point, n);
  vec3 wn = w * n;
  vec3 wx = w * x;
  float r = c.r;
  sums[0] += wn.x * n.x;
  sums[1] += wn.x * n.y;
  sums[2] += wn.x * n.z;
  sums[3] += wn.x * x.x;
  sums[4] += wn.x * x.y;
  sums[5] += wn.x * x.z;
  sums[6] += wn.y * n.y;
  sums[7] += wn.y * n.z;
  sums[8] += wn.y * x.x;
  sums[9] += wn.y * x.y;
  sums[10] += wn.y * x.z;
  sums[11] += wn.z * n.z;
  sums[12] += wn.z * x.x;
  sums[13] += wn.z * x.y;
  sums[14] += wn.z * x.z;
  sums[15] += wx.x * x.x;
  sums[16] += wx.x * x.y;
  sums[17] += wx.x * x.z;
  sums[18] += wx.y * x.y;
  sums[19] += wx.y * x.z;
  sums[20] += wx.z * x.z;
  sums[21] += wn.x * r;
  sums[22] += wn.y * r;
  sums[23] += wn.z * r;
  sums[24] += wx.x * r;
  sums[25] += wx.y * r;
  sums[26] += wx.z * r;
  sums[27] += r * r;
  sums[28] += 1.0;
}

void main() {
  load_step();
  float sums[ICP_SUMS];
  [[unroll]] for (int k = 0; k < ICP_SUMS; ++k) sums[k] = 0.0;
  float scale_m = scale.x;
  uint stride = point_list_stride(), k = gl_GlobalInvocationID.x, n = point_list_count();
  for (uint j = 0u; j < n; ++j) {
    Correspondence c;
    if (associate(j * stride + k, c)) {
      add_row(c, robust_weight(c.r, max(scale_m, p.noise.x * c.noise_growth)), sums);
    }
  }
  float total = workgroup_reduce(sums);
  if (gl_LocalInvocationIndex < ICP_SUMS) {
    partials[gl_WorkGroupID.x * ICP_SUMS + gl_LocalInvocationIndex] = total;
  }
}
