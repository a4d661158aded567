#pragma once
// The bit count of a 64-bit word, the core of every Hamming distance between ORB
// descriptors.

#include <cstdint>

namespace vkloco::slam {

// The parallel-sum method: the baseline x86-64 that Debian builds for has no popcnt
// instruction, and std::popcount there is a library call (__popcountdi2) that dominated
// descriptor matching under perf.
inline int bit_count(std::uint64_t v) {
  v = v - ((v >> 1) & 0x5555555555555555ULL);
  v = (v & 0x3333333333333333ULL) + ((v >> 2) & 0x3333333333333333ULL);
  v = (v + (v >> 4)) & 0x0f0f0f0f0f0f0f0fULL;
  return static_cast<int>((v * 0x0101010101010101ULL) >> 56);
}

}  // namespace vkloco::slam
