#pragma once
// A vocabulary tree of binary words (Nister and Stewenius, CVPR 2006, with DBoW2's
// k-majority clustering for binary descriptors): each node's children are the k-majority
// clusters of the descriptors that reached it, and a descriptor's word is the leaf it
// reaches by descending to the nearest child, in Hamming distance, at every level.

#include <array>
#include <bit>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "vkloco/slam/map.hpp"
#include "vkloco/slam/place_recognition.hpp"

namespace vkloco::slam {

// A 256-bit ORB descriptor as four words, for popcount Hamming distances.
using DescriptorBits = std::array<std::uint64_t, 4>;

DescriptorBits to_bits(const Descriptor& descriptor);

inline int hamming_distance(const DescriptorBits& a, const DescriptorBits& b) {
  return std::popcount(a[0] ^ b[0]) + std::popcount(a[1] ^ b[1]) +
         std::popcount(a[2] ^ b[2]) + std::popcount(a[3] ^ b[3]);
}

class VocabularyTree {
 public:
  // Clusters `descriptors` into at most branching^depth words. A node becomes a word
  // when it is at `depth`, holds fewer than `min_split_descriptors` descriptors, or its
  // descriptors are all equal. Deterministic (its random seeding is a fixed-seed
  // generator of its own). The options' training sample size is the caller's business.
  static VocabularyTree train(std::span<const DescriptorBits> descriptors,
                              const PlaceIndexOptions& options);

  std::uint32_t word_of(const DescriptorBits& descriptor) const;
  std::uint32_t word_count() const { return word_count_; }

  // One node of the tree; public for the trainer in vocabulary_tree.cpp.
  struct Node {
    DescriptorBits centre{};
    std::uint32_t first_child = 0;  // children are contiguous in the node list
    std::uint32_t child_count = 0;  // 0: a leaf
    std::uint32_t word = 0;         // a leaf's word
  };

 private:
  VocabularyTree(std::vector<Node> nodes, std::uint32_t word_count)
      : nodes_(std::move(nodes)), word_count_(word_count) {}

  std::vector<Node> nodes_;  // nodes_[0] is the root
  std::uint32_t word_count_ = 0;
};

}  // namespace vkloco::slam
