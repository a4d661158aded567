// The fixed-order workgroup reduction of DESIGN.md (tracker step 5): each subgroup adds
// its values with subgroupAdd, one shared-memory slot per subgroup, one barrier, then
// invocation k adds slot row k in subgroup order. No atomics and a fixed order, so the
// result is bit-reproducible on a given device; one barrier only, because workgroup
// barriers are what costs on lavapipe (reference/lavapipe.md, pitfall 4).
//
// Define REDUCTION_WIDTH (values per invocation, <= REDUCTION_WORKGROUP_SIZE) before
// including; the workgroup must be REDUCTION_WORKGROUP_SIZE x 1 x 1 and subgroups at
// least 4 wide (engine/gpu refuses devices with narrower ones).
#ifndef VKLOCO_REDUCTION_GLSL
#define VKLOCO_REDUCTION_GLSL

#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_EXT_control_flow_attributes : require

#ifndef REDUCTION_WIDTH
#error "define REDUCTION_WIDTH before including reduction.glsl"
#endif

#define REDUCTION_WORKGROUP_SIZE 256
#define REDUCTION_MAX_SUBGROUPS (REDUCTION_WORKGROUP_SIZE / 4)

shared float reduction_slots[REDUCTION_WIDTH][REDUCTION_MAX_SUBGROUPS];

// Sums `values` over the workgroup. Afterwards invocation k (k < REDUCTION_WIDTH) holds
// the workgroup's total of value k, which reduction_total(k) returns; the return value
// in other invocations is undefined. Every invocation of the workgroup must call it.
float workgroup_reduce(float values[REDUCTION_WIDTH]) {
  [[unroll]] for (int k = 0; k < REDUCTION_WIDTH; ++k) {
    float subgroup_total = subgroupAdd(values[k]);
    if (subgroupElect()) reduction_slots[k][gl_SubgroupID] = subgroup_total;
  }
  barrier();
  float total = 0.0;
  uint k = gl_LocalInvocationIndex;
  if (k < REDUCTION_WIDTH) {
    for (uint s = 0; s < gl_NumSubgroups; ++s) total += reduction_slots[k][s];
  }
  return total;
}

#endif
