#version 460
// The self-check's render: triangles given in normalized device coordinates.
layout(location = 0) in vec2 position_ndc;

void main() { gl_Position = vec4(position_ndc, 0.5, 1.0); }
