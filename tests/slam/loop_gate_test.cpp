// A verified loop is kept only within the drift of the walk between its keyframes: a
// floor pattern that repeats every 2 m gives a consistent PnP at the wrong place.
#include "loop_gate.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace vkloco::slam {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(LoopGate, KeepsTheDriftOfALongWalk) {
  EXPECT_TRUE(plausible_loop(0.05, 1.0 * kDeg, 26.0));   // the lab's loop, a few centimetres
  EXPECT_TRUE(plausible_loop(0.9, 8.0 * kDeg, 26.0));    // 3.5 % of the walk
  EXPECT_TRUE(plausible_loop(0.2, 4.0 * kDeg, 0.0));     // the floor: noise of a short loop
}

TEST(LoopGate, RefusesTheFloorPatternsPeriod) {
  EXPECT_FALSE(plausible_loop(2.0, 0.5 * kDeg, 26.0));   // one tile of 2 m over
  EXPECT_FALSE(plausible_loop(0.5, 0.0, 5.0));           // too far for 5 m of walk
}

TEST(LoopGate, RefusesATurnBeyondDrift) {
  EXPECT_FALSE(plausible_loop(0.1, 90.0 * kDeg, 26.0));  // the pattern's quarter turn
  EXPECT_TRUE(plausible_loop(0.1, 9.0 * kDeg, 26.0));
}

TEST(LoopGate, GrowsWithTheGatesShares) {
  const LoopGate strict{.shift_m = 0.1, .shift_per_path = 0.0, .turn_rad = 1.0 * kDeg, .turn_rad_per_path_m = 0.0};
  EXPECT_FALSE(plausible_loop(0.2, 0.0, 100.0, strict));
  EXPECT_TRUE(plausible_loop(0.09, 0.5 * kDeg, 100.0, strict));
}

}  // namespace
}  // namespace vkloco::slam
