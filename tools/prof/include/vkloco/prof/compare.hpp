#pragma once
// `vkloco-prof compare`: two reports region by region, with a verdict that noise cannot
// trip. A region has regressed only if its median grew by more than the threshold AND by
// more than its own spread (the larger p95 - median of the two runs): lavapipe on a loaded
// machine varies by tens of percent from frame to frame, and a fixed threshold alone
// would flag that. Nor does a change smaller than kFloorOfFrame of the base's frame time
// count: a 0.1 ms copy measured 0.05 ms slower in a rerun of the same code under
// another load, and that cannot move the frame.

#include <string>
#include <vector>

#include "vkloco/prof/report.hpp"

namespace vkloco::prof {

// The smallest change that counts, as a fraction of the base run's median frame time.
inline constexpr double kFloorOfFrame = 0.01;

enum class Verdict { unchanged, regressed, improved, added, removed };

// "unchanged", "regressed", "improved", "added" or "removed".
const char* to_string(Verdict verdict);

struct RegionComparison {
  std::string name;
  double base_median_ms = 0.0;
  double new_median_ms = 0.0;
  double change = 0.0;     // (new - base) / base; 0 when base is 0
  double spread_ms = 0.0;  // the larger p95 - median of the two runs
  Verdict verdict = Verdict::unchanged;
};

struct Comparison {
  std::vector<RegionComparison> regions;  // the frame's wall time first, as "frame"
  bool regressed() const;
};

// Compares every region of `base` with the one of the same name in `next`; `threshold`
// is a fraction (0.1 for 10 %). vkloco::Error for a threshold that is not in [0, 10].
Comparison compare(const Report& base, const Report& next, double threshold);

// The comparison as a terminal table.
std::string to_table(const Comparison& comparison, double threshold);

}  // namespace vkloco::prof
