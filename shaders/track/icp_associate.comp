#version 460
// One point-to-plane ICP step at one pyramid level (DESIGN.md, tracker step 5; paper
// eq. 3-4): every model pixel with a vertex and a normal (the frame's point list, see
// compact_model_points.comp) is moved by the current guess,
// projected with the distorted captured camera, and kept if the captured pixel there has
// a vertex within delta_d and a normal within delta_theta facing the same way. Kept pixels
// add their row [n, p x n] to the 29 sums, which the workgroups reduce in a fixed order.
#extension GL_GOOGLE_include_directive : require
// Constant indices keep the 29 sums in registers; a dynamically indexed array would live
// in memory.
#extension GL_EXT_control_flow_attributes : require
#include "camera.glsl"
#include "normal_code.glsl"
#include "track_layout.h"
#define REDUCTION_WIDTH ICP_SUMS
#include "reduction.glsl"

layout(local_size_x = REDUCTION_WORKGROUP_SIZE) in;

layout(std140, set = 0, binding = 0) uniform Params { IcpParams p; };
layout(std430, set = 0, binding = 1) readonly buffer ModelPoints { vec4 model_points[]; };
layout(std430, set = 0, binding = 2) readonly buffer ModelCounts { uint model_counts[]; };
layout(std430, set = 0, binding = 3) readonly buffer CapturedDepth { float captured_depth_m[]; };
layout(std430, set = 0, binding = 4) readonly buffer Rays { vec2 rays[]; };
layout(std430, set = 0, binding = 5) readonly buffer CapturedNormals { uint captured_normals[]; };  // normal_code.glsl
layout(std430, set = 0, binding = 6) writeonly buffer Partials { float partials[]; };

float robust_weight(float r) {
  float scale = p.gates.z;
  int kernel = int(p.gates.w);
  float a = abs(r);
  if (kernel == ICP_ROBUST_HUBER) return a <= scale ? 1.0 : scale / a;
  if (kernel == ICP_ROBUST_TUKEY) {
    float t = a / scale;
    return t < 1.0 ? (1.0 - t * t) * (1.0 - t * t) : 0.0;
  }
  return 1.0;
}

void add_point(uint e, inout float sums[ICP_SUMS]) {
  vec4 vm = model_points[2u * e];
  vec4 nm = model_points[2u * e + 1u];
  vec3 pc = (p.model_to_captured * vec4(vm.xyz, 1.0)).xyz;
  vec2 uv;
  if (!camera_project(p.camera, pc, uv)) return;
  ivec2 q = ivec2(floor(uv + 0.5));
  // Only the captured pixels computed this frame (and so inside the image).
  if (any(lessThan(q, p.captured_rect.xy)) || any(greaterThanEqual(q, p.captured_rect.zw))) return;
  uint j = uint(q.y) * p.size_active.x + uint(q.x);
  // A captured normal is valid only where the pixel has a vertex: depth times its ray.
  uint code = captured_normals[j];
  if (code == 0u) return;
  vec3 nc = decode_normal(code).xyz;
  float depth = captured_depth_m[j];
  vec3 d = pc - vec3(rays[j] * depth, depth);
  if (dot(d, d) > p.gates.x * p.gates.x) return;
  vec3 n_moved = mat3(p.model_to_captured) * nm.xyz;
  if (dot(n_moved, nc.xyz) < p.gates.y) return;
  float r = dot(d, nc.xyz);
  float w = robust_weight(r);
  // The row J = [n, p x n] with n the captured normal; JtJ's upper triangle row by row,
  // written out so that every index is a constant.
  vec3 n = nc.xyz;
  vec3 c = cross(pc, n);
  vec3 wn = w * n;
  vec3 wc = w * c;
  sums[0] += wn.x * n.x;
  sums[1] += wn.x * n.y;
  sums[2] += wn.x * n.z;
  sums[3] += wn.x * c.x;
  sums[4] += wn.x * c.y;
  sums[5] += wn.x * c.z;
  sums[6] += wn.y * n.y;
  sums[7] += wn.y * n.z;
  sums[8] += wn.y * c.x;
  sums[9] += wn.y * c.y;
  sums[10] += wn.y * c.z;
  sums[11] += wn.z * n.z;
  sums[12] += wn.z * c.x;
  sums[13] += wn.z * c.y;
  sums[14] += wn.z * c.z;
  sums[15] += wc.x * c.x;
  sums[16] += wc.x * c.y;
  sums[17] += wc.x * c.z;
  sums[18] += wc.y * c.y;
  sums[19] += wc.y * c.z;
  sums[20] += wc.z * c.z;
  sums[21] += wn.x * r;
  sums[22] += wn.y * r;
  sums[23] += wn.z * r;
  sums[24] += wc.x * r;
  sums[25] += wc.y * r;
  sums[26] += wc.z * r;
  sums[27] += r * r;
  sums[28] += 1.0;
}

void main() {
  float sums[ICP_SUMS];
  [[unroll]] for (int k = 0; k < ICP_SUMS; ++k) sums[k] = 0.0;
  if (p.size_active.z != 0u) {
    // This invocation's column of the list, written by the same invocation index.
    uint stride = gl_NumWorkGroups.x * gl_WorkGroupSize.x;
    uint k = gl_GlobalInvocationID.x;
    uint n = model_counts[k];
    for (uint j = 0u; j < n; ++j) add_point(j * stride + k, sums);
  }
  float total = workgroup_reduce(sums);
  if (gl_LocalInvocationIndex < ICP_SUMS) {
    partials[gl_WorkGroupID.x * ICP_SUMS + gl_LocalInvocationIndex] = total;
  }
}
