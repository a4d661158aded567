#ifndef VKLOCO_CAMERA_PARAMS_H
#define VKLOCO_CAMERA_PARAMS_H
// Camera parameters as the GPU reads them, one layout for GLSL and C++ (engine/camera's
// to_gpu_params fills it from Intrinsics). Every member is a vec4 or ivec4, so std140,
// std430 and C++ all place them at multiples of 16 bytes with no padding rules to agree
// on.

#define VKLOCO_CAMERA_MODEL_PINHOLE 0
#define VKLOCO_CAMERA_MODEL_BROWN_CONRADY 1

// Ray-table entries (normalized x, y at z = 1) of pixels the camera cannot unproject
// carry this value in x and y (engine/camera's to_gpu_rays).
#define VKLOCO_INVALID_RAY 1.0e30

#include "layout_types.h"

#ifdef __cplusplus
namespace vkloco::shader_layout {
#endif

// A camera's intrinsics as the shaders read them (camera.glsl), built by
// camera::to_gpu_params.
struct CameraParams {
  vec4 focal_principal;     // fx, fy, cx, cy in pixels
  vec4 radial_k1234;        // k1, k2, k3 (numerator), k4 (denominator)
  vec4 radial_k56_tangent;  // k5, k6 (denominator), p1, p2
  vec4 cod_radius;          // codx, cody, metric radius (normalized, 1.7 if unset), 0
  ivec4 size_model;         // width, height, VKLOCO_CAMERA_MODEL_*, 0
};

#ifdef __cplusplus
static_assert(sizeof(CameraParams) == 80 && alignof(CameraParams) == 16);
static_assert(offsetof(CameraParams, radial_k1234) == 16);
static_assert(offsetof(CameraParams, radial_k56_tangent) == 32);
static_assert(offsetof(CameraParams, cod_radius) == 48);
static_assert(offsetof(CameraParams, size_model) == 64);

}  // namespace vkloco::shader_layout
#endif

#endif  // VKLOCO_CAMERA_PARAMS_H
