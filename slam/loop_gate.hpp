#pragma once
// Whether a verified loop is one the map can have drifted into: what a repeating texture
// (a floor pattern every 2 m, a row of identical shelves) cannot pass.

#include <numbers>

namespace vkloco::slam {

// The drift a loop may undo: a floor, plus a share of the path walked between the two
// keyframes, as a tracker that drifts by a few percent builds up. The lab's 26 m loop
// closes with a correction of a few centimetres (README); the floor's texture repeats
// every 2 m, where place recognition and PnP find a consistent, wrong place.
struct LoopGate {
  double shift_m = 0.25;
  double shift_per_path = 0.03;
  double turn_rad = 5.0 * std::numbers::pi / 180.0;
  double turn_rad_per_path_m = 0.2 * std::numbers::pi / 180.0;
};

// True when a loop that moves the newer keyframe by `shift_m` and turns it by `turn_rad`,
// `path_m` of walk after the older one, is within the drift the gate allows.
inline bool plausible_loop(double shift_m, double turn_rad, double path_m, const LoopGate& gate = {}) {
  return shift_m <= gate.shift_m + gate.shift_per_path * path_m &&
         turn_rad <= gate.turn_rad + gate.turn_rad_per_path_m * path_m;
}

}  // namespace vkloco::slam
