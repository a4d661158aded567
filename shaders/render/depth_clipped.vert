#version 460
// Distorted depth rendering (DESIGN.md, tracker step 3) of the chunks that reach beyond
// what the camera can project (render/view_chunks.hpp), first stage: the vertex in the
// camera frame; depth_clipped.geom clips and projects.
#extension GL_GOOGLE_include_directive : require
#include "render_layout.h"

layout(push_constant) uniform Push { DrawPush draw; };

layout(location = 0) in vec3 position_o;
layout(location = 0) out vec3 position_c;

void main() { position_c = (draw.c_T_o * vec4(position_o, 1.0)).xyz; }
