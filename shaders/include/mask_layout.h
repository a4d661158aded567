#ifndef VKLOCO_MASK_LAYOUT_H
#define VKLOCO_MASK_LAYOUT_H
// What engine/mask's GPU kernels (shaders/mask/*) and their C++ classes share.

#include "layout_types.h"

#ifdef __cplusplus
namespace vkloco::shader_layout {
#endif

// Both passes of the object mask's disc dilation (push constants).
struct ObjectMaskPush {
  // width, height, margin_px, number of ids in the only-ids list (0: every id but 0)
  uvec4 size_margin_ids;
  uvec4 flags;  // 1 if the depth is zeroed on the mask, 0, 0, 0
};

// The depth rectification's constants, written once per calibration (uniform buffer). The
// math is double, as in the CPU reference (engine/mask/rectify_depth.cpp), so that both
// splat every point on the same pixel and fill every hole with the same value.
struct RectifyParams {
  dvec4 rotation_rows[3];  // rows of color_T_depth's rotation, 0
  dvec4 translation;       // color_T_depth's translation (m), 0
  dvec4 pinhole;           // the undistorted pinhole's fx, fy, cx, cy
  dvec4 options;           // hole_fill_relative_tolerance, 0, 0, 0
  uvec4 sizes;             // depth width, height; pinhole width, height
};

// One hole-filling pass (push constants).
struct FillPush {
  // this pass's slot in the fill counters; the candidate list it reads (0 or 1; the apply
  // step writes the other); 1 if it looks at every pixel instead (the first pass); 0
  uvec4 pass;
};

// Colour resampling (push constants).
struct UndistortPush {
  uvec4 color_size;   // colour width, height, channels, 0
  uvec4 output_size;  // pinhole pixels, bytes of the output image, 0, 0
};

#ifdef __cplusplus
static_assert(sizeof(ObjectMaskPush) == 32);
static_assert(sizeof(RectifyParams) == 224);
static_assert(offsetof(RectifyParams, sizes) == 192);
static_assert(sizeof(FillPush) == 16);
static_assert(sizeof(UndistortPush) == 32);
}  // namespace vkloco::shader_layout
#endif

// A z-buffer pixel no point landed on (above every positive float's bits).
#define RECTIFY_EMPTY_Z 0xFFFFFFFFu

#endif  // VKLOCO_MASK_LAYOUT_H
