#version 460
// One object's rendered depth out of the frame's single render of all tracked objects
// (DESIGN.md, tracker steps 3-4): a pixel keeps its depth only where the id image shows
// this object, so that an object hidden behind another is matched with its visible
// pixels only, never with the other's.
#extension GL_GOOGLE_include_directive : require
#include "rect_cursor.glsl"
#include "track_layout.h"

layout(local_size_x = 256) in;

layout(std430, set = 0, binding = 0) readonly buffer RenderedDepth { float rendered_depth_m[]; };
layout(std430, set = 0, binding = 1) readonly buffer RenderedIds { uint rendered_ids[]; };
layout(std430, set = 0, binding = 2) writeonly buffer ObjectDepth { float object_depth_m[]; };
layout(push_constant) uniform Push { SelectPush p; };

void main() {
  for (RectCursor c = rect_cursor(p.rect, gl_WorkGroupSize.x); rect_cursor_inside(c, p.rect); rect_cursor_advance(c, p.rect)) {
    uint i = uint(c.q.y) * p.size_id.x + uint(c.q.x);
    object_depth_m[i] = rendered_ids[i] == p.size_id.z ? rendered_depth_m[i] : 0.0;
  }
}
