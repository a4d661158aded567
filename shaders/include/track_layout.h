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

// One object's ICP step at one pyramid level (uniform buffer, written by the host before
// each submission so that the recorded commands can be run again).
struct IcpParams {
  mat4 model_to_captured;  // the current guess: model (rendered) camera into the captured one
  CameraParams camera;     // the captured camera at this level
  vec4 gates;              // delta_d (m), cos(delta_theta), fixed robust scale (m), robust kernel
  // The data-driven scale (icp_scale.comp): the kernel's factor on sigma (Tukey 4.6851,
  // Huber 1.345), its lower bound (m), 1 if the step uses it (0: gates.z), the share of
  // the correspondences whose residuals it covers at least
  vec4 robust;
  // The depth noise (IcpOptions): the floor under the data-driven scale, kernel factor x
  // sigma at 1 m (0 with a fixed scale or no kernel); sigma's exponent on depth; sigma at
  // 1 m / sqrt(2), for the captured normals' angular noise (icp_association.glsl); 0
  vec4 noise;
  ivec4 captured_rect;     // captured pixels computed this frame, at this level
  uvec4 size_active;       // level width, height, 1 if the object still iterates, 0
};

// Final reduction of partial sums (push constants).
struct ReducePush {
  uvec4 groups_offset;  // partial groups, first output float, 0, 0
};

#ifdef __cplusplus
static_assert(sizeof(PyramidPush) == 64);
static_assert(sizeof(CompactPush) == 32);
static_assert(sizeof(SelectPush) == 48);
static_assert(sizeof(IcpParams) == 224);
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
#define ICP_ROBUST_NONE 0
#define ICP_ROBUST_HUBER 1
#define ICP_ROBUST_TUKEY 2

#endif  // VKLOCO_TRACK_LAYOUT_H
