#version 460
// Shades the textured scene for the synthetic colour camera: glTF base colour times the
// texture (sRGB texels), Lambert lighting from one distant light plus ambient, sRGB out.
#extension GL_GOOGLE_include_directive : require
#include "sensor_color_layout.h"

layout(std140, set = 0, binding = 0) readonly buffer Uniforms { ColorUniforms u; };
layout(set = 0, binding = 1) uniform sampler2D base_color_texture;
layout(push_constant) uniform Push { ColorDrawPush draw; };

layout(location = 0) noperspective in vec3 position_c_over_z;
layout(location = 1) noperspective in vec3 normal_c_over_z;
layout(location = 2) noperspective in vec2 uv_over_z;
layout(location = 3) noperspective in float inverse_z;

layout(location = 0) out vec4 color;

vec3 srgb_to_linear(vec3 c) {
  return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045)));
}

vec3 linear_to_srgb(vec3 c) {
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, greaterThan(c, vec3(0.0031308)));
}

// Bilinear with repeat by hand: the engine's samplers are nearest and clamp to the edge,
// and tiled UVs run far beyond [0, 1].
vec3 texture_bilinear_repeat(vec2 uv) {
  ivec2 size = textureSize(base_color_texture, 0);
  vec2 p = uv * vec2(size) - 0.5;
  ivec2 i0 = ivec2(floor(p));
  vec2 f = p - vec2(i0);
  ivec2 a = (i0 % size + size) % size;
  ivec2 b = (a + 1) % size;
  vec3 c00 = texelFetch(base_color_texture, a, 0).rgb;
  vec3 c10 = texelFetch(base_color_texture, ivec2(b.x, a.y), 0).rgb;
  vec3 c01 = texelFetch(base_color_texture, ivec2(a.x, b.y), 0).rgb;
  vec3 c11 = texelFetch(base_color_texture, b, 0).rgb;
  return mix(mix(c00, c10, f.x), mix(c01, c11, f.x), f.y);
}

void main() {
  float z = 1.0 / inverse_z;
  vec3 p_c = position_c_over_z * z;
  vec3 n_c = normalize(normal_c_over_z * z);
  if (dot(n_c, p_c) > 0.0) n_c = -n_c;  // two-sided: the side the camera sees
  vec3 albedo = draw.base_color.rgb;
  if (draw.light_c.w > 0.5) albedo *= srgb_to_linear(texture_bilinear_repeat(uv_over_z * z));
  float diffuse = max(dot(n_c, draw.light_c.xyz), 0.0);
  vec3 lit = albedo * (u.lighting.x + u.lighting.y * diffuse);
  color = vec4(linear_to_srgb(clamp(lit, 0.0, 1.0)), 1.0);
}
