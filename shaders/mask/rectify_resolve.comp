#version 460
// Depth rectification, step 2: the z-buffer's bits as depth in metres, 0 where no point
// landed.
#extension GL_GOOGLE_include_directive : require
#include "rect_cursor.glsl"
#include "mask_layout.h"

layout(local_size_x = 256) in;

layout(std430, set = 0, binding = 0) readonly buffer ZBuffer { uint z_bits[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Splat { float splat_m[]; };
layout(push_constant) uniform Push { uvec4 size; };  // pinhole width, height, 0, 0

void main() {
  ivec4 rect = ivec4(0, 0, int(size.x), int(size.y));
  for (RectCursor c = rect_cursor(rect, gl_WorkGroupSize.x); rect_cursor_inside(c, rect); rect_cursor_advance(c, rect)) {
    uint i = uint(c.q.y) * size.x + uint(c.q.x);
    uint bits = z_bits[i];
    splat_m[i] = bits == RECTIFY_EMPTY_Z ? 0.0 : uintBitsToFloat(bits);
  }
}
