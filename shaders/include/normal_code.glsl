// A unit normal in one 32-bit word: octahedral projection, 16-bit signed-normalized per
// coordinate (about 1e-4 rad of error). 0 means "no normal". One word instead of a vec4
// because CPU drivers write and read buffers lane by lane and component by component
// (reference/lavapipe.md); GPUs gain the bandwidth. engine/track/pyramid.cpp decodes it
// the same way for downloads.
#ifndef VKLOCO_NORMAL_CODE_GLSL
#define VKLOCO_NORMAL_CODE_GLSL

vec2 sign_not_zero(vec2 v) { return vec2(v.x >= 0.0 ? 1.0 : -1.0, v.y >= 0.0 ? 1.0 : -1.0); }

uint encode_normal(vec3 n) {
  vec2 p = n.xy / (abs(n.x) + abs(n.y) + abs(n.z));
  if (n.z < 0.0) p = (1.0 - abs(p.yx)) * sign_not_zero(p);
  uint code = packSnorm2x16(p);
  // Code 0 is (0, 0, 1), a normal straight away from the camera; keep 0 for "none".
  return code == 0u ? 1u : code;
}

// (n, 1) for a code, (0, 0, 0, 0) for 0.
vec4 decode_normal(uint code) {
  if (code == 0u) return vec4(0.0);
  vec2 p = unpackSnorm2x16(code);
  vec3 n = vec3(p, 1.0 - abs(p.x) - abs(p.y));
  if (n.z < 0.0) n.xy = (1.0 - abs(n.yx)) * sign_not_zero(n.xy);
  return vec4(normalize(n), 1.0);
}

#endif
