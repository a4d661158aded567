// The projective association of one ICP step (DESIGN.md, tracker step 5; paper eq. 3-4),
// shared by the kernel that histograms a step's residuals (track/icp_residuals.comp) and
// the one that sums its rows (track/icp_associate.comp), so that both see exactly the
// same correspondences. Declares both kernels' workgroup size and bindings 0-6.
//
// Every model pixel of the frame's point list (track/compact_model_points.comp) is moved
// by the current guess, projected with the distorted captured camera, and kept if the
// captured pixel there has a vertex within delta_d and a normal within delta_theta
// facing the same way. The residual is the distance to the captured vertex along the
// moved model normal.
#ifndef VKLOCO_ICP_ASSOCIATION_GLSL
#define VKLOCO_ICP_ASSOCIATION_GLSL

#extension GL_GOOGLE_include_directive : require
#include "camera.glsl"
#include "normal_code.glsl"
#include "track_layout.h"

// The point list's columns are as many as the gathering kernel's invocations, 256 per
// workgroup; declared here because gl_WorkGroupSize is (1, 1, 1) in functions defined
// before the declaration.
layout(local_size_x = 256) in;

layout(std430, set = 0, binding = 0) readonly buffer Params { IcpParams params; };
layout(std430, set = 0, binding = 1) readonly buffer ModelPoints { vec4 model_points[]; };
layout(std430, set = 0, binding = 2) readonly buffer ModelCounts { uint model_counts[]; };
layout(std430, set = 0, binding = 3) readonly buffer CapturedDepth { float captured_depth_m[]; };
layout(std430, set = 0, binding = 4) readonly buffer Rays { vec2 rays[]; };
layout(std430, set = 0, binding = 5) readonly buffer CapturedNormals { uint captured_normals[]; };  // normal_code.glsl
layout(std430, set = 0, binding = 6) readonly buffer State { IcpState step_state; };

// The step's parameters and state, read once by each invocation (load_step) rather than
// from the storage buffers at every point: llvmpipe reloads a storage buffer's values at
// each use (the ICP frame took 1.4 ms longer when the parameters moved there from a
// uniform buffer). They are storage buffers because lavapipe compiles a shader again
// for the values of the uniform buffers it branches on.
IcpParams p;
IcpState state;
void load_step() {
  p = params;
  state = step_state;
}

struct Correspondence {
  vec3 point;   // the model point moved into the captured camera
  vec3 normal;  // the moved model normal, along which the residual is measured
  float r;      // point-to-plane residual, metres
  float noise_growth;  // (z / 1 m)^exponent of the depth noise at the captured pixel
};

// The cosine of the widest angle allowed between the moved model normal and the captured
// one at this depth: delta_theta, or three times the captured normal's own angular noise
// where that is larger. Central differences over two pixels tilt it by about
// atan(sqrt(2) sigma(z) / (2 z / f)): 36 deg through the WFOV lens at 2.7 m, 63 deg
// through a 640x480 pinhole with f = 700 there, where a fixed 45 deg gate dropped 78 % of
// the unwinder's correct matches and lost it.
float angle_gate_cos(float depth, float noise_growth) {
  float tan_sigma = p.noise.z * p.camera.focal_principal.x * noise_growth / depth;
  return min(p.gates.y, inversesqrt(1.0 + 9.0 * tan_sigma * tan_sigma));
}

// Entry e of the point list, if it has a correspondence.
bool associate(uint e, out Correspondence c) {
  vec4 vm = model_points[2u * e];
  vec4 nm = model_points[2u * e + 1u];
  c.point = (state.model_to_captured * vec4(vm.xyz, 1.0)).xyz;
  vec2 uv;
  if (!camera_project(p.camera, c.point, uv)) return false;
  ivec2 q = ivec2(floor(uv + 0.5));
  // Only the captured pixels computed this frame (and so inside the image).
  if (any(lessThan(q, p.captured_rect.xy)) || any(greaterThanEqual(q, p.captured_rect.zw))) return false;
  uint j = uint(q.y) * p.size.x + uint(q.x);
  // A captured normal is valid only where the pixel has a vertex: depth times its ray.
  uint code = captured_normals[j];
  if (code == 0u) return false;
  c.normal = decode_normal(code).xyz;
  float depth = captured_depth_m[j];
  vec3 d = c.point - vec3(rays[j] * depth, depth);
  if (dot(d, d) > p.gates.x * p.gates.x) return false;
  vec3 n_moved = mat3(state.model_to_captured) * nm.xyz;
  // One pow per correspondence, for the gate here and the weight's noise floor.
  c.noise_growth = pow(depth, p.noise.y);
  if (dot(n_moved, c.normal) < angle_gate_cos(depth, c.noise_growth)) return false;
  // The residual along the model's normal, not the captured one: computed from noisy
  // neighbours (6-12 mm at 2-3 m against 9 mm between pixels), a captured normal tilts
  // with the very noise it then measures, and on thin or grazing surfaces it pins
  // nothing. The model's is exact, up to its finite differences across creases.
  c.normal = normalize(n_moved);
  c.r = dot(d, c.normal);
  return true;
}

// Invocation k's entries of the point list (written by the same invocation index of the
// gathering kernel, dispatched with as many invocations): e = j * stride + k, j < count.
uint point_list_stride() { return gl_NumWorkGroups.x * gl_WorkGroupSize.x; }
uint point_list_count() { return state.step.y != 0.0 ? model_counts[gl_GlobalInvocationID.x] : 0u; }

// The histogram bin of an absolute residual (track_layout.h, ICP_HISTOGRAM_*).
uint residual_bin(float abs_r) {
  const float log_width = log(float(ICP_HISTOGRAM_MAX_M / ICP_HISTOGRAM_MIN_M)) / float(ICP_HISTOGRAM_BINS - 1);
  if (abs_r < float(ICP_HISTOGRAM_MIN_M)) return 0u;
  float b = floor(log(abs_r / float(ICP_HISTOGRAM_MIN_M)) / log_width);
  return uint(min(1.0 + b, float(ICP_HISTOGRAM_BINS - 1)));
}

#endif
