#pragma once
// Place recognition over keyframes: which stored keyframes look like a query image, from
// their ORB descriptors. It proposes; the SLAM verifies each candidate geometrically
// before it closes a loop or relocalizes.
//
// A bag of binary words in the manner of DBoW2 (Galvez-Lopez and Tardos, T-RO 2012): a
// vocabulary tree of k-majority clusters, TF-IDF weights, an inverted file and the L1
// score. Debian packages no DBoW2 and no vocabulary, so the index trains its own from the
// descriptors it holds, again whenever they have doubled since the last training.
// README.md, "Place recognition", has the measurement that chose this over FLANN LSH
// voting (tools/bench/place_recognition_benchmark.cpp).

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "vkloco/slam/map.hpp"

namespace vkloco::slam {

// A stored keyframe proposed for a query, with its similarity score.
struct PlaceCandidate {
  KeyframeId keyframe = 0;
  double score = 0.0;  // larger is more similar; comparable within one query only
};

// The vocabulary tree's shape and training of a PlaceIndex.
struct PlaceIndexOptions {
  int branching = 10;  // k: children per vocabulary node (DBoW2's ORB vocabulary: 10)
  int depth = 5;       // L: at most branching^depth words
  // A node with fewer training descriptors stays a word: a word must be seen often
  // enough to be the same texture again, and a small map's vocabulary then stays small.
  std::size_t min_split_descriptors = 40;
  // The vocabulary is clustered from at most this many of the stored descriptors (an
  // even sample); all of them are then quantized with it. Bounds the retraining time.
  std::size_t max_training_descriptors = 100000;
  int max_iterations = 8;  // k-majority rounds per node
};

// The keyframes' bag-of-words index: add, remove and query (see above).
class PlaceIndex {
 public:
  PlaceIndex();
  // vkloco::Error naming the option when branching < 2, depth < 1, max_iterations < 1 or
  // max_training_descriptors is 0.
  explicit PlaceIndex(const PlaceIndexOptions& options);
  ~PlaceIndex();
  // Movable, not copyable: it owns the vocabulary and the inverted file.
  PlaceIndex(PlaceIndex&&) noexcept;
  PlaceIndex& operator=(PlaceIndex&&) noexcept;  // the same by assignment

  // Adds a keyframe's descriptors. Ids must be new (vkloco::Error otherwise). Retrains
  // the vocabulary (and re-quantizes every keyframe) when the stored descriptors have
  // doubled since the last training, so an add is usually cheap and now and then not.
  void add(KeyframeId keyframe, std::span<const Descriptor> descriptors);
  // Removes keyframes (forget_temporary()); unknown ids are ignored. The vocabulary stays.
  void remove(std::span<const KeyframeId> keyframes);
  // The keyframes it holds.
  std::size_t size() const;

  // Up to `max_candidates` keyframes most similar to the query, best first (ties by
  // ascending id); only keyframes that share a word with the query, and none in
  // `excluded` (e.g. the query's own neighbours). Deterministic: the same sequence of
  // adds and removes and the same query always give the same list.
  std::vector<PlaceCandidate> query(std::span<const Descriptor> descriptors,
                                    std::size_t max_candidates,
                                    std::span<const KeyframeId> excluded = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vkloco::slam
