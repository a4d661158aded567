#ifndef VKLOCO_TRACK_LAYOUT_H
#define VKLOCO_TRACK_LAYOUT_H
// What the tracker's shaders (shaders/track/*) and engine/track share.

#include "camera_params.h"

#ifdef __cplusplus
namespace vkloco::shader_layout {
#endif

// Pyramid kernels (push constants).
struct PyramidPush {
  uvec4 size;         // width, height of the level written; width, height of its source
  vec4 thresholds;    // depth jump (m) that separates surfaces, 0, 0, 0
  ivec4 rect;         // the pixels written: x0, y0, x1, y1 (exclusive)
  ivec4 source_rect;  // the source pixels computed this frame; others count as no depth
};

// One object's pixels of the frame's render of all objects (push constants).
struct SelectPush {
  uvec4 size_id;     // image width, height, the object's id in the id image, 0
  ivec4 rect;        // the pixels written: x0, y0, x1, y1 (exclusive)
  vec4 thresholds;   // depth jump (m) across which no normal is kept (PyramidOptions), 0, 0, 0
};

// Gathering a level's model pixels into the ICP's point list (push constants).
struct CompactPush {
  uvec4 size;  // level width, height, 0, 0
  ivec4 rect;  // the pixels gathered: x0, y0, x1, y1 (exclusive)
};

// One object's ICP steps at one pyramid level in this frame (storage buffer, written by
// the host, so that the recorded commands can be run again). Not a uniform buffer:
// lavapipe inlines the values of a uniform buffer a shader branches on and looks the
// shader's variant up again at every dispatch; as one, this block (without the guess,
// IcpState's) made every ICP dispatch cost about a step there (README, the frame in one
// submission).
struct IcpParams {
  CameraParams camera;     // the captured camera at this level
  vec4 gates;              // delta_d (m), cos(delta_theta), fixed robust scale (m), robust kernel
  // The data-driven scale (icp_scale.comp): the kernel's factor on sigma (Tukey 4.6851,
  // Huber 1.345), 1 if the step uses it (0: gates.z), the share of the correspondences
  // whose residuals it covers at least, 0 (its lower bound is the step's, IcpState)
  vec4 robust;
  // The depth noise (IcpOptions): the floor under the data-driven scale, kernel factor x
  // sigma at 1 m (0 with a fixed scale or no kernel); sigma's exponent on depth; sigma at
  // 1 m / sqrt(2), for the captured normals' angular noise (icp_association.glsl); 0
  vec4 noise;
  ivec4 captured_rect;     // captured pixels computed this frame, at this level
  uvec4 size;              // level width, height, 0, 0
};

// What changes from one ICP step of an object to the next (storage buffer, shared by its
// levels): written by the host before each submission of a step, or, in a frame of one
// submission, by the GPU's own solve (icp_solve.glsl).
struct IcpState {
  mat4 model_to_captured;  // the current guess: model (rendered) camera into the captured one
  // The robust scale's lower bound for this step (m); 1 while the object iterates (0: its
  // steps add nothing; in a frame of one submission its steps' arguments stop it
  // instead); 0, 0
  vec4 step;
  // Written by the GPU's solve: the steps it solved this frame, 1 once one failed (a
  // singular or too small system), 0, 0
  uvec4 solves;
};

// The per-frame constants of an object's solve on the GPU (storage buffer, host-written).
struct IcpSolveFrame {
  vec4 centre_radius;  // the model's centre in the rendered camera (m), the radius of its box (m)
  // The early stop at level 0 (m, rad; times 2^level at coarser levels), the robust
  // scale's lower bound (IcpOptions, m), its factor on the last step's rim motion
  vec4 stop_scale;
  uvec4 flags;         // 1 if the object is tracked this frame, 0, 0, 0
};

// Which step an object's solve on the GPU follows (push constants): its level, the
// frame's sets of step arguments (ICP_SOLVE_ARGS_UINTS each: one per level, then the
// final evaluation's), the first float of the object's sums in the results buffer, 0.
struct IcpSolvePush {
  uvec4 step;
};

// Final reduction of partial sums (push constants).
struct ReducePush {
  uvec4 groups_offset;  // partial groups, first output float, 0, 0
};

#ifdef __cplusplus
static_assert(sizeof(PyramidPush) == 64);
static_assert(sizeof(CompactPush) == 32);
static_assert(sizeof(SelectPush) == 48);
static_assert(sizeof(IcpParams) == 160);
static_assert(sizeof(IcpState) == 96);
static_assert(sizeof(IcpSolveFrame) == 48);
static_assert(sizeof(IcpSolvePush) == 16);
static_assert(sizeof(ReducePush) == 16);
}  // namespace vkloco::shader_layout
#endif

// The 29 sums of one point-to-plane step: JtJ upper triangle (21), Jtr (6), sum of r^2, count.
#define ICP_SUMS 29
// What a step leaves per object in the results buffer: its sums, then the robust scale
// (m) its weights used.
#define ICP_RESULT_FLOATS 30
// The histogram of a step's absolute point-to-plane residuals, from which icp_scale.comp
// takes their median: bin 0 holds |r| < ICP_HISTOGRAM_MIN_M, bins 1..BINS-1 are
// log-spaced up to ICP_HISTOGRAM_MAX_M (9.5 % wide), the last also holds everything above.
#define ICP_HISTOGRAM_BINS 128
#define ICP_HISTOGRAM_MIN_M 1e-6
#define ICP_HISTOGRAM_MAX_M 0.1
// The median absolute deviation of normal noise is 1 / 1.4826 of its sigma.
#define ICP_MAD_TO_SIGMA 1.4826
// An object's step arguments at one level (icp_solve.glsl): three VkDispatchIndirectCommand,
// for the wide kernels (residuals, association), the single-workgroup ones (scale,
// reduction) and the solve after them.
#define ICP_SOLVE_ARGS_UINTS 9
#define ICP_ROBUST_NONE 0
#define ICP_ROBUST_HUBER 1
#define ICP_ROBUST_TUKEY 2

#endif  // VKLOCO_TRACK_LAYOUT_H
