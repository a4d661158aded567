#version 460
// First pass of the object mask's disc dilation (engine/mask/gpu_object_mask.cpp): per
// pixel, the distance along its row to the nearest object pixel, margin + 1 where there is
// none within the margin. The second pass (object_mask_disc.comp) then needs only the
// column: a pixel is within Euclidean distance r of an object pixel exactly when some row
// offset dy has a row distance d with d^2 + dy^2 <= r^2, the CPU reference's rule
// (mask::object_mask) in two 1-D scans instead of a 2-D one.
#extension GL_GOOGLE_include_directive : require
#include "mask_layout.h"

layout(local_size_x = 256) in;

layout(std430, set = 0, binding = 0) readonly buffer ObjectIds { uint object_ids[]; };
layout(std430, set = 0, binding = 1) readonly buffer OnlyIds { uint only_ids[]; };
layout(std430, set = 0, binding = 2) buffer RowDistance { uint row_distance[]; };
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

// One invocation per row, two sweeps: the distance to the nearest object pixel on the left,
// then the smaller of it and the one on the right. A row costs two reads of each pixel
// whatever the margin, where a search from every pixel costs up to 2 margin + 2.
void main() {
  int width = int(p.size_margin_ids.x);
  int height = int(p.size_margin_ids.y);
  uint none = uint(int(p.size_margin_ids.z)) + 1u;
  int v = int(gl_GlobalInvocationID.x);
  if (v >= height) return;
  uint row = uint(v) * uint(width);
  uint distance = none;
  for (int u = 0; u < width; ++u) {
    distance = is_masked_id(object_ids[row + uint(u)]) ? 0u : min(distance + 1u, none);
    row_distance[row + uint(u)] = distance;
  }
  distance = none;
  for (int u = width - 1; u >= 0; --u) {
    distance = is_masked_id(object_ids[row + uint(u)]) ? 0u : min(distance + 1u, none);
    row_distance[row + uint(u)] = min(row_distance[row + uint(u)], distance);
  }
}
