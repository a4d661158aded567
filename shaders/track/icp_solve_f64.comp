#version 460
// The ICP solve in double (icp_solve.glsl), on devices with shaderFloat64.
#extension GL_GOOGLE_include_directive : require
#define SOLVE_REAL double
#define SOLVE_IN_DOUBLE
#include "icp_solve.glsl"
