// A grid-stride walk over the pixels of a rectangle [x0, x1) x [y0, y1) (an ivec4), shared by
// the tracker's kernels: invocation k visits pixels k, k + stride, ... in row-major order,
// with no integer division per pixel (a division per lane is scalar work on CPU drivers).
// The kernels run as few workgroups as the device needs (Context::grid_stride_groups), so
// each invocation visits many pixels.
#ifndef VKLOCO_RECT_CURSOR_GLSL
#define VKLOCO_RECT_CURSOR_GLSL

struct RectCursor {
  ivec2 q;     // the pixel visited
  ivec2 step;  // the stride, as whole rows and the remaining columns
};

// `workgroup_size` must be the kernel's local size: gl_WorkGroupSize is not defined where
// this file is included, before the kernel's layout declaration.
RectCursor rect_cursor(ivec4 rect, uint workgroup_size) {
  int width = rect.z - rect.x;
  RectCursor c;
  if (width <= 0 || rect.w <= rect.y) {
    c.q = ivec2(rect.x, rect.w);  // nothing to visit
    c.step = ivec2(0);
    return c;
  }
  uint k = gl_GlobalInvocationID.x;
  uint stride = gl_NumWorkGroups.x * workgroup_size;
  c.q = rect.xy + ivec2(int(k % uint(width)), int(k / uint(width)));
  c.step = ivec2(int(stride % uint(width)), int(stride / uint(width)));
  return c;
}

bool rect_cursor_inside(RectCursor c, ivec4 rect) { return c.q.y < rect.w; }

void rect_cursor_advance(inout RectCursor c, ivec4 rect) {
  c.q += c.step;
  if (c.q.x >= rect.z) {
    c.q.x -= rect.z - rect.x;
    c.q.y += 1;
  }
}

#endif
