#version 460
// Second pass of the object mask's disc dilation (see object_mask_rows.comp): a pixel is
// masked when a row within the margin has an object pixel at row distance d with
// d^2 + dy^2 <= margin^2; the depth is zeroed there when asked (mask::apply_mask).
#extension GL_GOOGLE_include_directive : require
#include "rect_cursor.glsl"
#include "mask_layout.h"

layout(local_size_x = 256) in;

layout(std430, set = 0, binding = 0) readonly buffer RowDistance { uint row_distance[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Mask { uint mask[]; };
layout(std430, set = 0, binding = 2) buffer Depth { float depth_m[]; };
layout(push_constant) uniform Push { ObjectMaskPush p; };

void main() {
  int width = int(p.size_margin_ids.x);
  int height = int(p.size_margin_ids.y);
  int margin = int(p.size_margin_ids.z);
  ivec4 rect = ivec4(0, 0, width, height);
  for (RectCursor c = rect_cursor(rect, gl_WorkGroupSize.x); rect_cursor_inside(c, rect); rect_cursor_advance(c, rect)) {
    bool masked = false;
    for (int dy = -margin; dy <= margin && !masked; ++dy) {
      int v = c.q.y + dy;
      if (v < 0 || v >= height) continue;
      int d = int(row_distance[uint(v) * uint(width) + uint(c.q.x)]);
      masked = d * d + dy * dy <= margin * margin;
    }
    uint i = uint(c.q.y) * uint(width) + uint(c.q.x);
    mask[i] = masked ? 1u : 0u;
    if (masked && p.flags.x != 0u) depth_m[i] = 0.0;
  }
}
