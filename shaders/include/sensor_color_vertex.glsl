#ifndef VKLOCO_SENSOR_COLOR_VERTEX_GLSL
#define VKLOCO_SENSOR_COLOR_VERTEX_GLSL
// A vertex of the synthetic colour camera, from its camera-frame position (z >= near),
// normal and texture coordinates: color.vert's for chunks wholly in view, color_clipped.geom's
// for the vertices of clipped triangles (view_clip.glsl).
#include "view_clip.glsl"

// The distortion makes the projection non-projective, so the rasterizer cannot correct
// for perspective itself: attributes go divided by z and are divided back per fragment.
struct ColorVertex {
  vec4 position;
  vec3 position_c_over_z;
  vec3 normal_c_over_z;
  vec2 uv_over_z;
  float inverse_z;
};

ColorVertex color_vertex(CameraParams camera, vec4 depth_range, vec3 p_c, vec3 normal_c, vec2 uv) {
  ColorVertex v;
  v.inverse_z = 1.0 / p_c.z;
  v.position_c_over_z = p_c * v.inverse_z;
  v.normal_c_over_z = normal_c * v.inverse_z;
  v.uv_over_z = uv * v.inverse_z;
  vec2 px = image_position(camera, p_c);
  vec2 size = vec2(camera.size_model.xy);
  // The standard projective depth, affine in screen space for planar triangles, so the
  // depth test is right with w = 1.
  float depth = depth_range.z * (1.0 - depth_range.x / p_c.z);
  v.position = vec4((px + 0.5) / size * 2.0 - 1.0, depth, 1.0);
  return v;
}

#endif  // VKLOCO_SENSOR_COLOR_VERTEX_GLSL
