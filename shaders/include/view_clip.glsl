#ifndef VKLOCO_VIEW_CLIP_GLSL
#define VKLOCO_VIEW_CLIP_GLSL
// What of a triangle the camera can see, cut in the camera frame before its vertices are
// distorted (DESIGN.md, tracker step 3: points beyond the metric radius are clipped, never
// folded back). A vertex behind the camera has no image direction of its own: the edges
// towards it leave the image where they cross the near plane, which may be on the
// opposite side from the vertex's own x, y, so the triangle is first clipped to
// z >= near. A Brown-Conrady model then cannot project what lies beyond its metric radius,
// a cone around the centre of distortion: each edge gets the points where it crosses that
// cone, and the vertices beyond it are pushed far outside the image along their own
// direction (which, in front of the camera, is where their image would be), so that the
// clipped polygon's image still reaches the rim of the valid disc. The ray table discards
// the fragments outside the disc.
#include "camera.glsl"

// A triangle clipped to z >= near has at most 4 vertices; each of its edges adds at most
// two crossings of the cone.
#define VKLOCO_CLIP_MAX_VERTICES 12

struct ClipPolygon {
  int count;
  vec3 p_c[VKLOCO_CLIP_MAX_VERTICES];      // camera frame, metres
  vec3 weights[VKLOCO_CLIP_MAX_VERTICES];  // barycentric in the input triangle, for attributes
};

void clip_polygon_add(inout ClipPolygon polygon, vec3 p_c, vec3 weights) {
  polygon.p_c[polygon.count] = p_c;
  polygon.weights[polygon.count] = weights;
  ++polygon.count;
}

// <= 0 inside the cone of the metric radius (for z > 0). The radius is shrunk by 1e-4 so
// that a crossing found on it projects despite rounding.
float metric_cone(CameraParams c, vec3 p) {
  vec2 off_centre = p.xy - c.cod_radius.xy * p.z;
  float radius = 0.9999 * c.cod_radius.z * p.z;
  return dot(off_centre, off_centre) - radius * radius;
}

// The parameter in [t_inside, t_outside] (either order) where the segment a + t (b - a)
// crosses the cone, on the inside: bisection, robust where the quadratic's roots are not.
float cone_crossing(CameraParams c, vec3 a, vec3 b, float t_inside, float t_outside) {
  for (int i = 0; i < 24; ++i) {
    float t = 0.5 * (t_inside + t_outside);
    if (metric_cone(c, mix(a, b, t)) <= 0.0) t_inside = t;
    else t_outside = t;
  }
  return t_inside;
}

ClipPolygon clip_to_near(vec3 p_c[3], float near_m) {
  ClipPolygon polygon;
  polygon.count = 0;
  const vec3 corner[3] = vec3[3](vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1));
  for (int i = 0; i < 3; ++i) {
    int j = (i + 1) % 3;
    bool i_in = p_c[i].z >= near_m;
    bool j_in = p_c[j].z >= near_m;
    if (i_in) clip_polygon_add(polygon, p_c[i], corner[i]);
    if (i_in != j_in) {
      float t = (near_m - p_c[i].z) / (p_c[j].z - p_c[i].z);
      vec3 p = mix(p_c[i], p_c[j], t);
      p.z = near_m;
      clip_polygon_add(polygon, p, mix(corner[i], corner[j], t));
    }
  }
  return polygon;
}

ClipPolygon add_cone_crossings(CameraParams c, ClipPolygon near) {
  ClipPolygon polygon;
  polygon.count = 0;
  for (int i = 0; i < near.count; ++i) {
    int j = (i + 1) % near.count;
    vec3 a = near.p_c[i], b = near.p_c[j];
    vec3 wa = near.weights[i], wb = near.weights[j];
    clip_polygon_add(polygon, a, wa);
    float fa = metric_cone(c, a), fb = metric_cone(c, b);
    if ((fa <= 0.0) != (fb <= 0.0)) {
      float t = fa <= 0.0 ? cone_crossing(c, a, b, 0.0, 1.0) : cone_crossing(c, a, b, 1.0, 0.0);
      clip_polygon_add(polygon, mix(a, b, t), mix(wa, wb, t));
    } else if (fa > 0.0) {
      // Both ends outside: the edge may still pass through the cone. Along the edge the
      // cone function is a quadratic; its minimum tells.
      vec2 qa = a.xy - c.cod_radius.xy * a.z, qb = b.xy - c.cod_radius.xy * b.z;
      float ra = 0.9999 * c.cod_radius.z * a.z, rb = 0.9999 * c.cod_radius.z * b.z;
      vec2 dq = qb - qa;
      float dr = rb - ra;
      float quadratic = dot(dq, dq) - dr * dr;
      float linear = 2.0 * (dot(qa, dq) - ra * dr);
      if (quadratic > 0.0) {
        float t_min = -linear / (2.0 * quadratic);
        if (t_min > 0.0 && t_min < 1.0 && metric_cone(c, mix(a, b, t_min)) <= 0.0) {
          float t_enter = cone_crossing(c, a, b, t_min, 0.0);
          float t_leave = cone_crossing(c, a, b, t_min, 1.0);
          clip_polygon_add(polygon, mix(a, b, t_enter), mix(wa, wb, t_enter));
          clip_polygon_add(polygon, mix(a, b, t_leave), mix(wa, wb, t_leave));
        }
      }
    }
  }
  return polygon;
}

// The part of the triangle the camera sees, with the cone crossings of a Brown-Conrady
// model; vertices beyond the cone stay (image_position pushes them out).
ClipPolygon clip_to_view(CameraParams c, vec3 p_c[3], float near_m) {
  ClipPolygon polygon = clip_to_near(p_c, near_m);
  if (c.size_model.z == VKLOCO_CAMERA_MODEL_PINHOLE || polygon.count < 3) return polygon;
  return add_cone_crossings(c, polygon);
}

// The pixel position of a clipped polygon's vertex (z > 0): its projection, or, beyond the
// metric radius, a point far outside the image in its direction from the centre.
vec2 image_position(CameraParams c, vec3 p_c) {
  vec2 uv;
  if (camera_project(c, p_c, uv)) return uv;
  vec2 off_centre = (p_c.xy / p_c.z - c.cod_radius.xy) * c.focal_principal.xy;
  vec2 direction = length(off_centre) > 0.0 ? normalize(off_centre) : vec2(1.0, 0.0);
  return c.focal_principal.zw + direction * 4.0 * float(max(c.size_model.x, c.size_model.y));
}

// The polygon's vertices in triangle-strip order (0, 1, n-1, 2, n-2, ...), which covers a
// polygon that is convex in the image with n - 2 triangles.
int strip_vertex(int k, int count) {
  int half_k = (k + 1) / 2;
  return k == 0 ? 0 : (k % 2 == 1 ? half_k : count - half_k);
}

#endif  // VKLOCO_VIEW_CLIP_GLSL
