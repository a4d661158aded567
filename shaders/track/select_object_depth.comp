#version 460
// One object's rendered depth and exact face normals out of the frame's single render of
// all tracked objects (DESIGN.md, tracker steps 3-4): a pixel keeps them only where the id
// image shows this object, so that an object hidden behind another is matched with its
// visible pixels only, never with the other's. The normals are level 0 of the object's
// model pyramid (GpuPyramid::Level0Normals::given).
#extension GL_GOOGLE_include_directive : require
#include "rect_cursor.glsl"
#include "track_layout.h"

layout(local_size_x = 256) in;

layout(std430, set = 0, binding = 0) readonly buffer RenderedDepth { float rendered_depth_m[]; };
layout(std430, set = 0, binding = 1) readonly buffer RenderedIds { uint rendered_ids[]; };
layout(std430, set = 0, binding = 2) writeonly buffer ObjectDepth { float object_depth_m[]; };
layout(std430, set = 0, binding = 3) readonly buffer RenderedNormals { uint rendered_normals[]; };
layout(std430, set = 0, binding = 4) writeonly buffer ObjectNormals { uint object_normals[]; };  // normal_code.glsl
layout(push_constant) uniform Push { SelectPush p; };

// The object's depth at q, 0 where the pixel is outside the rectangle or shows something
// else.
float depth_of_object(ivec2 q) {
  if (any(lessThan(q, p.rect.xy)) || any(greaterThanEqual(q, p.rect.zw))) return 0.0;
  uint i = uint(q.y) * p.size_id.x + uint(q.x);
  return rendered_ids[i] == p.size_id.z ? rendered_depth_m[i] : 0.0;
}

// The exact normal is kept where central differences would give one (shaders/track/
// vertex_normal.comp: all four neighbours on the object, within the depth jump), so that
// an object has the same model pixels as its captured counterpart can have: a spoke one
// pixel wide has no captured normal to be matched with.
bool has_normal(ivec2 q, float depth_m) {
  const ivec2 offsets[4] = ivec2[4](ivec2(-1, 0), ivec2(1, 0), ivec2(0, -1), ivec2(0, 1));
  for (int k = 0; k < 4; ++k) {
    float d = depth_of_object(q + offsets[k]);
    if (!(d > 0.0) || abs(d - depth_m) > p.thresholds.x) return false;
  }
  return true;
}

void main() {
  for (RectCursor c = rect_cursor(p.rect, gl_WorkGroupSize.x); rect_cursor_inside(c, p.rect); rect_cursor_advance(c, p.rect)) {
    uint i = uint(c.q.y) * p.size_id.x + uint(c.q.x);
    float depth_m = depth_of_object(c.q);
    object_depth_m[i] = depth_m;
    object_normals[i] = depth_m > 0.0 && has_normal(c.q, depth_m) ? rendered_normals[i] : 0u;
  }
}
