// One object's ICP step solved on the GPU, for a frame recorded as one submission
// (TrackerOptions::submission): the host's solve_increment() (engine/track/icp.cpp), the
// tracker's pose update, early stop and robust bound (engine/track/tracker.cpp), in
// SOLVE_REAL, double where the device has shaderFloat64 and float otherwise (the kernels
// icp_solve_f64.comp and icp_solve_f32.comp define it). One invocation: the 6x6 system is
// too small to share. Every level's steps, and the final evaluation, take their
// workgroups from a set of arguments of their own, which the host sets to run for an
// object tracked in this frame: a solve that stops the object empties its level's set,
// one that fails empties all, so that the steps recorded after it cost nothing, solves
// included (on lavapipe a dispatch of one workgroup still wakes the driver's threads:
// 20-30 us on an idle machine, milliseconds on a busy one).
#ifndef VKLOCO_ICP_SOLVE_GLSL
#define VKLOCO_ICP_SOLVE_GLSL

#extension GL_GOOGLE_include_directive : require
#include "track_layout.h"

#define REAL SOLVE_REAL

// One invocation does the work: the pipelines ask for full subgroups, of up to 64.
layout(local_size_x = 64) in;

layout(std430, set = 0, binding = 0) readonly buffer Results { float results[]; };
layout(std430, set = 0, binding = 1) buffer State { IcpState state; };
// The frame's correction so far (rendered camera into captured), the rows of [R | t].
layout(std430, set = 0, binding = 2) buffer Pose { REAL pose[12]; };
layout(std430, set = 0, binding = 3) readonly buffer Frame { IcpSolveFrame frame; };
// ICP_SOLVE_ARGS_UINTS per level, then the final evaluation's (track_layout.h).
layout(std430, set = 0, binding = 4) writeonly buffer Args { uint args[]; };
layout(push_constant) uniform Push { IcpSolvePush push; };

// A pivot below this share of the largest leaves a direction unconstrained (a plane seen
// alone, a cylinder along its axis): the host rejects below 1e-12 in double; in float the
// rounding of a singular system already leaves pivots near 1e-7 of the largest.
#ifdef SOLVE_IN_DOUBLE
const REAL kMinPivotShare = REAL(1e-12);
#else
const REAL kMinPivotShare = REAL(1e-6);
#endif

// Eigen's LDLT with its pivoting: at step k the largest remaining diagonal entry, which
// its left-looking update leaves as it was, moves to k. Solves A x = b in place in b;
// false where the host's solve_increment() would reject the system.
bool ldlt_solve(inout REAL A[6][6], inout REAL b[6]) {
  int swaps[6];
  REAL D[6];
  for (int k = 0; k < 6; ++k) {
    int m = k;
    for (int i = k + 1; i < 6; ++i) {
      if (abs(A[i][i]) > abs(A[m][m])) m = i;
    }
    swaps[k] = m;
    if (m != k) {
      for (int j = 0; j < 6; ++j) {
        REAL t = A[k][j]; A[k][j] = A[m][j]; A[m][j] = t;
      }
      for (int i = 0; i < 6; ++i) {
        REAL t = A[i][k]; A[i][k] = A[i][m]; A[i][m] = t;
      }
    }
    REAL temp[6];
    for (int j = 0; j < k; ++j) temp[j] = D[j] * A[k][j];
    for (int j = 0; j < k; ++j) A[k][k] -= A[k][j] * temp[j];
    for (int i = k + 1; i < 6; ++i) {
      for (int j = 0; j < k; ++j) A[i][k] -= A[i][j] * temp[j];
    }
    D[k] = A[k][k];
    if (D[k] != REAL(0)) {
      for (int i = k + 1; i < 6; ++i) A[i][k] /= D[k];
    }
  }
  REAL largest = D[0], smallest = D[0];
  for (int k = 1; k < 6; ++k) {
    largest = max(largest, D[k]);
    smallest = min(smallest, D[k]);
  }
  if (!(largest > REAL(0)) || smallest <= kMinPivotShare * largest) return false;
  for (int k = 0; k < 6; ++k) {
    REAL t = b[k]; b[k] = b[swaps[k]]; b[swaps[k]] = t;
  }
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < i; ++j) b[i] -= A[i][j] * b[j];
  }
  for (int i = 0; i < 6; ++i) b[i] /= D[i];
  for (int i = 5; i >= 0; --i) {
    for (int j = i + 1; j < 6; ++j) b[i] -= A[j][i] * b[j];
  }
  for (int k = 5; k >= 0; --k) {
    REAL t = b[k]; b[k] = b[swaps[k]]; b[swaps[k]] = t;
  }
  for (int k = 0; k < 6; ++k) {
    if (isnan(b[k]) || isinf(b[k])) return false;
  }
  return true;
}

// sum over n of (-theta2)^n / (2n + first)!: sin(t)/t for first = 1, (1 - cos(t))/t^2 for
// 2, (t - sin(t))/t^3 for 3. GLSL has no double sin or cos; 24 terms reach double
// precision up to |t| = 2 pi, beyond any step the gates let through.
REAL rotation_series(REAL theta2, int first) {
  REAL term = REAL(1);
  for (int f = 2; f <= first; ++f) term /= REAL(f);
  REAL sum = REAL(0);
  for (int n = 0; n < 24; ++n) {
    sum += term;
    term *= -theta2 / (REAL(2 * n + first + 1) * REAL(2 * n + first + 2));
  }
  return sum;
}

// se3_exp(): the step's rotation R and translation t = V rho, exact to rounding.
void se3_exp(REAL xi[6], out REAL R[3][3], out REAL t[3]) {
  REAL w[3] = REAL[3](xi[3], xi[4], xi[5]);
  REAL theta2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  REAL a = rotation_series(theta2, 1), b = rotation_series(theta2, 2), c = rotation_series(theta2, 3);
  REAL W[3][3] = REAL[3][3](REAL[3](REAL(0), -w[2], w[1]), REAL[3](w[2], REAL(0), -w[0]),
                            REAL[3](-w[1], w[0], REAL(0)));
  REAL V[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      REAL WW = REAL(0);
      for (int k = 0; k < 3; ++k) WW += W[i][k] * W[k][j];
      REAL I = i == j ? REAL(1) : REAL(0);
      R[i][j] = I + a * W[i][j] + b * WW;
      V[i][j] = I + b * W[i][j] + c * WW;
    }
  }
  for (int i = 0; i < 3; ++i) t[i] = V[i][0] * xi[0] + V[i][1] * xi[1] + V[i][2] * xi[2];
}

REAL norm3(REAL x, REAL y, REAL z) { return sqrt(x * x + y * y + z * z); }

// The angle of the rotation exp(w), in [0, pi], as Eigen's AngleAxis gives it.
REAL rotation_angle(REAL theta) {
  const REAL two_pi = REAL(6.283185307179586476925286766559);
  REAL wrapped = mod(theta, two_pi);
  return min(wrapped, two_pi - wrapped);
}

// One solved step: the pose update, the rim's motion, the early stop. Returns whether the
// object goes on iterating at this level; false with solves.y set where it failed.
bool apply_step() {
  const uint o = push.step.z;
  REAL A[6][6];
  REAL xi[6];
  int k = 0;
  for (int a = 0; a < 6; ++a) {
    for (int c = a; c < 6; ++c) {
      A[a][c] = REAL(results[o + uint(k)]);
      A[c][a] = A[a][c];
      ++k;
    }
  }
  for (int a = 0; a < 6; ++a) xi[a] = -REAL(results[o + 21u + uint(a)]);
  state.solves.x += 1u;
  if (results[o + 28u] < 6.0 || !ldlt_solve(A, xi)) {
    state.solves.y = 1u;
    return false;
  }
  REAL R[3][3], t[3];
  se3_exp(xi, R, t);
  // The rim's motion (tracker.cpp, rim_motion_m) about the centre at the current guess.
  REAL centre[3];
  for (int i = 0; i < 3; ++i) {
    centre[i] = pose[4 * i + 3];
    for (int j = 0; j < 3; ++j) centre[i] += pose[4 * i + j] * REAL(frame.centre_radius[j]);
  }
  REAL moved[3];
  for (int i = 0; i < 3; ++i) {
    moved[i] = t[i] - centre[i];
    for (int j = 0; j < 3; ++j) moved[i] += R[i][j] * centre[j];
  }
  REAL theta = norm3(xi[3], xi[4], xi[5]);
  REAL last_step_m = norm3(moved[0], moved[1], moved[2]) + rotation_angle(theta) * REAL(frame.centre_radius.w);
  // pose = step * pose
  REAL next[12];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) {
      next[4 * i + j] = j == 3 ? t[i] : REAL(0);
      for (int m = 0; m < 3; ++m) next[4 * i + j] += R[i][m] * pose[4 * m + j];
    }
  }
  for (int e = 0; e < 12; ++e) pose[e] = next[e];
  for (int j = 0; j < 4; ++j) {
    state.model_to_captured[j] = vec4(float(next[j]), float(next[4 + j]), float(next[8 + j]), j == 3 ? 1.0 : 0.0);
  }
  state.step.x = max(frame.stop_scale.z, frame.stop_scale.w * float(last_step_m));
  REAL level_scale = REAL(1u << push.step.x);
  return !(norm3(xi[0], xi[1], xi[2]) < level_scale * REAL(frame.stop_scale.x) &&
           theta < level_scale * REAL(frame.stop_scale.y));
}

// No workgroups for the commands of a set of step arguments.
void empty_args(uint set) {
  for (uint c = 0u; c < uint(ICP_SOLVE_ARGS_UINTS); c += 3u) args[set * uint(ICP_SOLVE_ARGS_UINTS) + c] = 0u;
}

void main() {
  if (gl_LocalInvocationIndex != 0u) return;
  if (apply_step()) return;
  if (state.solves.y != 0u) {
    for (uint set = 0u; set < push.step.y; ++set) empty_args(set);
  } else {
    empty_args(push.step.x);
  }
}

#endif
