#pragma once
// Place recognition over keyframes: which stored keyframes look like a query image, from
// their ORB descriptors. It proposes; the SLAM verifies each candidate geometrically
// before it closes a loop or relocalizes.

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "vkloco/slam/map.hpp"

namespace vkloco::slam {

struct PlaceCandidate {
  KeyframeId keyframe = 0;
  double score = 0.0;  // larger is more similar; comparable within one query only
};

class PlaceIndex {
 public:
  PlaceIndex();
  ~PlaceIndex();
  PlaceIndex(PlaceIndex&&) noexcept;
  PlaceIndex& operator=(PlaceIndex&&) noexcept;

  // Adds a keyframe's descriptors. Ids must be new (vkloco::Error otherwise).
  void add(KeyframeId keyframe, std::span<const Descriptor> descriptors);
  // Removes keyframes (forget_temporary()); unknown ids are ignored.
  void remove(std::span<const KeyframeId> keyframes);
  std::size_t size() const;

  // Up to `max_candidates` keyframes most similar to the query, best first; keyframes in
  // `excluded` (e.g. the query's own neighbours) are never returned. Deterministic: the
  // same index and query always give the same list.
  std::vector<PlaceCandidate> query(std::span<const Descriptor> descriptors,
                                    std::size_t max_candidates,
                                    std::span<const KeyframeId> excluded = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vkloco::slam
