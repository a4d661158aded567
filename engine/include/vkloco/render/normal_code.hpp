#pragma once
// The CPU twin of shaders/include/normal_code.glsl: a unit normal in one 32-bit word
// (octahedral projection, 16-bit signed-normalized per coordinate, about 1e-4 rad of
// error), 0 meaning "no normal". The renderer writes such codes, the tracker's pyramids
// keep them, and downloads and the CPU references decode them with these.

#include <Eigen/Core>
#include <cstdint>

namespace vkloco::render {

// The code of a unit normal; never 0.
std::uint32_t encode_normal(const Eigen::Vector3f& n);

// (n, 1) for a code, (0, 0, 0, 0) for 0.
Eigen::Vector4f decode_normal(std::uint32_t code);

}  // namespace vkloco::render
