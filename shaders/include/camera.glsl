#ifndef VKLOCO_CAMERA_GLSL
#define VKLOCO_CAMERA_GLSL
// GPU twin of engine/camera's CameraModel<float>::project(), the k4a SDK's
// transformation_project_internal(): the same operations in the same order, so that the
// two agree to float rounding. Points beyond the metric radius are rejected, never folded
// back (DESIGN.md, tracker step 3). Fill CameraParams with vkloco::camera::to_gpu_params.

#include "camera_params.h"

// The pixel `uv` of camera-frame point `p` (metres, z forward); false, with uv = 0, when
// z <= 0 or the point lies beyond the metric radius.
bool camera_project(CameraParams c, vec3 p, out vec2 uv) {
  uv = vec2(0.0);
  if (!(p.z > 0.0)) return false;
  vec2 xy = vec2(p.x / p.z, p.y / p.z);
  vec2 focal = c.focal_principal.xy;
  vec2 principal = c.focal_principal.zw;
  if (c.size_model.z == VKLOCO_CAMERA_MODEL_PINHOLE) {
    uv = xy * focal + principal;
    return true;
  }

  vec2 cod = c.cod_radius.xy;
  float metric_radius = c.cod_radius.z;
  float xp = xy.x - cod.x;
  float yp = xy.y - cod.y;
  float xp2 = xp * xp;
  float yp2 = yp * yp;
  float xyp = xp * yp;
  float rs = xp2 + yp2;
  if (rs > metric_radius * metric_radius) return false;
  float rss = rs * rs;
  float rsc = rss * rs;
  vec4 k1234 = c.radial_k1234;
  vec4 k56_p12 = c.radial_k56_tangent;
  float a = 1.0 + k1234.x * rs + k1234.y * rss + k1234.z * rsc;
  float b = 1.0 + k1234.w * rs + k56_p12.x * rss + k56_p12.y * rsc;
  float bi = b != 0.0 ? 1.0 / b : 1.0;  // the SDK's guard
  float d = a * bi;

  // The SDK's Brown-Conrady tangential terms: p2 (w) goes with x, p1 (z) with y.
  float p1 = k56_p12.z;
  float p2 = k56_p12.w;
  float xp_d = xp * d + ((rs + 2.0 * xp2) * p2 + 2.0 * xyp * p1);
  float yp_d = yp * d + ((rs + 2.0 * yp2) * p1 + 2.0 * xyp * p2);
  uv = vec2((xp_d + cod.x) * focal.x + principal.x, (yp_d + cod.y) * focal.y + principal.y);
  return true;
}

#endif  // VKLOCO_CAMERA_GLSL
