#version 460
// First pass of the object mask's disc dilation (engine/mask/gpu_object_mask.cpp): per
// pixel, the distance along its row to the nearest object pixel, margin + 1 where there is
// none within the margin. The second pass (object_mask_disc.comp) then needs only the
// column: a pixel is within Euclidean distance r of an object pixel exactly when some row
// offset dy has a row distance d with d^2 + dy^2 <= r^2, the CPU reference's rule
// (mask::object_mask) in two 1-D scans instead of a 2-D one.
#extension GL_GOOGLE_include_directive : require
#include "rect_cursor.glsl"
#include "mask_layout.h"

layout(local_size_x = 256) in;

layout(std430, set = 0, binding = 0) readonly buffer ObjectIds { uint object_ids[]; };
layout(std430, set = 0, binding = 1) readonly buffer OnlyIds { uint only_ids[]; };
layout(std430, set = 0, binding = 2) writeonly buffer RowDistance { uint row_distance[]; };
layout(push_constant) uniform Push { ObjectMaskPush p; };

bool is_masked_id(uint id) {
  if (id == 0u) return false;
  uint count = p.size_margin_ids.w;
  if (count == 0u) return true;
  for (uint k = 0u; k < count; ++k) {
    if (only_ids[k] == id) return true;
  }
  return false;
}

void main() {
  int width = int(p.size_margin_ids.x);
  int height = int(p.size_margin_ids.y);
  int margin = int(p.size_margin_ids.z);
  ivec4 rect = ivec4(0, 0, width, height);
  for (RectCursor c = rect_cursor(rect, gl_WorkGroupSize.x); rect_cursor_inside(c, rect); rect_cursor_advance(c, rect)) {
    uint row = uint(c.q.y) * uint(width);
    uint distance = uint(margin) + 1u;
    for (int dx = 0; dx <= margin; ++dx) {
      int left = c.q.x - dx;
      int right = c.q.x + dx;
      if ((left >= 0 && is_masked_id(object_ids[row + uint(left)])) ||
          (right < width && is_masked_id(object_ids[row + uint(right)]))) {
        distance = uint(dx);
        break;
      }
    }
    row_distance[row + uint(c.q.x)] = distance;
  }
}
