#ifndef VKLOCO_LAYOUT_TYPES_H
#define VKLOCO_LAYOUT_TYPES_H
// The GLSL vector types that layout headers shared by GLSL and C++ use, as C++ structs.
// Layout structs use only these 16- and 32-byte types, so std140, std430 and C++ agree without
// padding rules. In GLSL this header defines nothing.

#ifdef __cplusplus
#include <cstddef>
#include <cstdint>

namespace vkloco::shader_layout {

// GLSL's vec4 in std430/std140 layout.
struct alignas(16) vec4 {
  float x, y, z, w;
};
// GLSL's ivec4.
struct alignas(16) ivec4 {
  std::int32_t x, y, z, w;
};
// GLSL's uvec4.
struct alignas(16) uvec4 {
  std::uint32_t x, y, z, w;
};
// 64-bit floats, for kernels that must reproduce a CPU reference's double math (GLSL
// dvec4: 32-byte aligned in std140 and std430 alike).
struct alignas(32) dvec4 {
  double x, y, z, w;
};
// GLSL's mat4.
struct alignas(16) mat4 {
  vec4 columns[4];  // column-major, as GLSL
};

static_assert(sizeof(vec4) == 16 && alignof(vec4) == 16);
static_assert(sizeof(ivec4) == 16 && alignof(ivec4) == 16);
static_assert(sizeof(uvec4) == 16 && alignof(uvec4) == 16);
static_assert(sizeof(dvec4) == 32 && alignof(dvec4) == 32);
static_assert(sizeof(mat4) == 64 && alignof(mat4) == 16);

}  // namespace vkloco::shader_layout
#endif

#endif  // VKLOCO_LAYOUT_TYPES_H
