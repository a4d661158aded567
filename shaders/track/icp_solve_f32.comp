#version 460
// The ICP solve in float (icp_solve.glsl), on devices without shaderFloat64.
#extension GL_GOOGLE_include_directive : require
#define SOLVE_REAL float
#include "icp_solve.glsl"
