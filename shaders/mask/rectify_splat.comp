#version 460
// Depth rectification, step 1 (engine/mask/gpu_depth_rectifier.cpp): every valid depth
// pixel back-projected with its ray, moved by color_T_depth and splatted on the pinhole
// pixel whose centre is nearest its projection; the nearest surface wins through an
// atomicMin on the depth's bits (positive floats order as their bits do), so the result
// does not depend on the order of the invocations. The arithmetic is the CPU reference's
// (mask::rectify_depth_to_color), operation for operation in double, and `precise` keeps
// the compiler from fusing a multiply and an add, so both choose the same pixel.
#extension GL_GOOGLE_include_directive : require
#include "rect_cursor.glsl"
#include "camera_params.h"
#include "mask_layout.h"
#include "nearest_float.glsl"

layout(local_size_x = 256) in;

layout(std140, set = 0, binding = 0) uniform Params { RectifyParams p; };
layout(std430, set = 0, binding = 1) readonly buffer Rays { vec2 rays[]; };
layout(std430, set = 0, binding = 2) readonly buffer Depth { float depth_m[]; };
layout(std430, set = 0, binding = 3) buffer ZBuffer { uint z_bits[]; };

void main() {
  int width = int(p.sizes.x);
  ivec4 rect = ivec4(0, 0, width, int(p.sizes.y));
  for (RectCursor c = rect_cursor(rect, gl_WorkGroupSize.x); rect_cursor_inside(c, rect); rect_cursor_advance(c, rect)) {
    uint i = uint(c.q.y) * uint(width) + uint(c.q.x);
    float d = depth_m[i];
    vec2 ray = rays[i];
    if (!(d > 0.0) || ray.x >= VKLOCO_INVALID_RAY) continue;
    precise double z_d = double(d);
    precise double x_d = double(ray.x) * z_d;
    precise double y_d = double(ray.y) * z_d;
    precise double x = p.rotation_rows[0].x * x_d + p.rotation_rows[0].y * y_d + p.rotation_rows[0].z * z_d + p.translation.x;
    precise double y = p.rotation_rows[1].x * x_d + p.rotation_rows[1].y * y_d + p.rotation_rows[1].z * z_d + p.translation.y;
    precise double z = p.rotation_rows[2].x * x_d + p.rotation_rows[2].y * y_d + p.rotation_rows[2].z * z_d + p.translation.z;
    if (!(z > 0.0)) continue;
    precise double u = floor(p.pinhole.x * x / z + p.pinhole.z + 0.5);
    precise double v = floor(p.pinhole.y * y / z + p.pinhole.w + 0.5);
    if (!(u >= 0.0 && u < double(p.sizes.z) && v >= 0.0 && v < double(p.sizes.w))) continue;
    atomicMin(z_bits[uint(v) * p.sizes.z + uint(u)], floatBitsToUint(nearest_float(z)));
  }
}
