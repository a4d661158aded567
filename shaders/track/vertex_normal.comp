#version 460
// The normal map of one pyramid level (DESIGN.md, tracker step 2). A vertex is depth
// times the level's ray (so the distortion costs nothing per frame); it is computed here
// and wherever else one is read, not stored (writing a vertex map cost lavapipe more than
// the rest of this kernel). Normals come from the four neighbours' vertices (central
// differences), invalid where a neighbour is or lies across a depth jump. The pixel's own
// vertex stays out of its normal: with forward differences its depth noise tilted its
// normal, the association's angle gate then kept pixels by the sign of their noise, and
// at 2-3 m (noise 6-12 mm against 9 mm between pixels) that biased the pose by
// millimetres. cross(down - up, right - left) points towards the camera for surfaces that
// face it, and the captured and rendered maps are built alike, so their normals face the
// same way. Only the rectangle around the objects is computed; pixels outside it count as
// no depth.
#extension GL_GOOGLE_include_directive : require
#include "normal_code.glsl"
#include "rect_cursor.glsl"
#include "track_layout.h"

layout(local_size_x = 256) in;

layout(std430, set = 0, binding = 0) readonly buffer Depth { float depth_m[]; };
layout(std430, set = 0, binding = 1) readonly buffer Rays { vec2 rays[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Normals { uint normals[]; };  // normal_code.glsl
layout(push_constant) uniform Push { PyramidPush p; };

// (x, y, z, 1) in metres, or 0 where there is no depth or no ray.
vec4 vertex_at(ivec2 q) {
  if (any(lessThan(q, p.rect.xy)) || any(greaterThanEqual(q, p.rect.zw))) return vec4(0.0);
  uint i = uint(q.y) * p.size.x + uint(q.x);
  float d = depth_m[i];
  vec2 ray = rays[i];
  if (!(d > 0.0) || ray.x >= VKLOCO_INVALID_RAY) return vec4(0.0);
  return vec4(ray * d, d, 1.0);
}

// A neighbour on the same surface: with a vertex, within the depth jump.
bool near_vertex(vec4 neighbour, vec4 v) { return neighbour.w > 0.0 && abs(neighbour.z - v.z) <= p.thresholds.x; }

void compute_pixel(ivec2 q) {
  uint i = uint(q.y) * p.size.x + uint(q.x);
  vec4 v = vertex_at(q);
  uint n = 0u;
  if (v.w > 0.0) {
    vec4 left = vertex_at(q - ivec2(1, 0));
    vec4 right = vertex_at(q + ivec2(1, 0));
    vec4 up = vertex_at(q - ivec2(0, 1));
    vec4 down = vertex_at(q + ivec2(0, 1));
    if (near_vertex(left, v) && near_vertex(right, v) && near_vertex(up, v) && near_vertex(down, v)) {
      vec3 c = cross(down.xyz - up.xyz, right.xyz - left.xyz);
      float len = length(c);
      if (len > 0.0) n = encode_normal(c / len);
    }
  }
  normals[i] = n;
}

void main() {
  for (RectCursor c = rect_cursor(p.rect, gl_WorkGroupSize.x); rect_cursor_inside(c, p.rect); rect_cursor_advance(c, p.rect)) {
    compute_pixel(c.q);
  }
}
