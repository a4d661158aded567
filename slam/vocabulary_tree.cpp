#include "vocabulary_tree.hpp"

#include <algorithm>
#include <cstring>
#include <limits>

namespace vkloco::slam {
namespace {

// SplitMix64 (Steele et al., OOPSLA 2014): the standard library's distributions differ
// between implementations, and the vocabulary must not.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  // In [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

using Members = std::vector<std::uint32_t>;

int nearest_centre(const DescriptorBits& descriptor, std::span<const DescriptorBits> centres) {
  int best = 0;
  int best_distance = std::numeric_limits<int>::max();
  for (std::size_t c = 0; c < centres.size(); ++c) {
    const int distance = hamming_distance(descriptor, centres[c]);
    if (distance < best_distance) {
      best_distance = distance;
      best = static_cast<int>(c);
    }
  }
  return best;
}

// k-means++ seeding (Arthur and Vassilvitskii, SODA 2007), as DBoW2 seeds its clusters:
// fewer centres than k when the members hold fewer distinct descriptors.
std::vector<DescriptorBits> seed_centres(std::span<const DescriptorBits> all, const Members& members,
                                         int k, Random& random) {
  std::vector<DescriptorBits> centres{all[members[random.next() % members.size()]]};
  std::vector<double> squared(members.size(), std::numeric_limits<double>::max());
  while (centres.size() < static_cast<std::size_t>(k)) {
    double total = 0.0;
    for (std::size_t i = 0; i < members.size(); ++i) {
      const double d = hamming_distance(all[members[i]], centres.back());
      squared[i] = std::min(squared[i], d * d);
      total += squared[i];
    }
    if (total == 0.0) break;
    double threshold = random.uniform() * total;
    std::size_t chosen = 0;
    while (chosen + 1 < members.size() && (threshold -= squared[chosen]) >= 0.0) ++chosen;
    centres.push_back(all[members[chosen]]);
  }
  return centres;
}

// Bitwise majority of each cluster (a bit is set when more than half its members set it),
// the binary descriptors' mean in DBoW2.
std::vector<DescriptorBits> majority_centres(std::span<const DescriptorBits> all,
                                             const std::vector<Members>& clusters) {
  constexpr std::uint64_t kLowBitOfEachByte = 0x0101010101010101ULL;
  std::vector<DescriptorBits> centres(clusters.size());
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    // ones[w][s] counts, in byte lanes, bits s, s+8, ..., s+56 of word w: 32 additions per
    // descriptor instead of 256, flushed before a lane (255 at most) can overflow. The
    // counting was most of the training time.
    std::array<std::uint32_t, 256> ones{};
    std::array<std::array<std::uint64_t, 8>, 4> lanes{};
    const auto flush = [&] {
      for (int w = 0; w < 4; ++w) {
        for (int s = 0; s < 8; ++s) {
          for (int byte = 0; byte < 8; ++byte) {
            ones[w * 64 + byte * 8 + s] += static_cast<std::uint32_t>((lanes[w][s] >> (8 * byte)) & 0xffU);
          }
          lanes[w][s] = 0;
        }
      }
    };
    std::size_t pending = 0;
    for (std::uint32_t member : clusters[c]) {
      for (int w = 0; w < 4; ++w) {
        for (int s = 0; s < 8; ++s) lanes[w][s] += (all[member][w] >> s) & kLowBitOfEachByte;
      }
      if (++pending == 255) {
        flush();
        pending = 0;
      }
    }
    flush();
    for (int bit = 0; bit < 256; ++bit) {
      if (2 * ones[bit] > clusters[c].size()) centres[c][bit / 64] |= std::uint64_t{1} << (bit % 64);
    }
  }
  return centres;
}

// Assigns every member to its nearest centre; true when an assignment changed.
bool assign(std::span<const DescriptorBits> all, const Members& members,
            std::span<const DescriptorBits> centres, std::vector<int>& assignment) {
  bool changed = false;
  for (std::size_t i = 0; i < members.size(); ++i) {
    const int c = nearest_centre(all[members[i]], centres);
    changed = changed || c != assignment[i];
    assignment[i] = c;
  }
  return changed;
}

struct Clusters {
  std::vector<DescriptorBits> centres;
  std::vector<Members> members;
};

// k-majority: Lloyd's iterations with Hamming distance and bitwise-majority centres.
// Empty clusters are dropped, so fewer than k may come back.
Clusters k_majority(std::span<const DescriptorBits> all, const Members& members, int k,
                    int max_iterations, Random& random) {
  std::vector<DescriptorBits> centres = seed_centres(all, members, k, random);
  std::vector<int> assignment(members.size(), -1);
  std::vector<Members> clusters;
  for (int iteration = 0;; ++iteration) {
    const bool changed = assign(all, members, centres, assignment);
    clusters.assign(centres.size(), {});
    for (std::size_t i = 0; i < members.size(); ++i) clusters[assignment[i]].push_back(members[i]);
    if (!changed || iteration == max_iterations) break;
    centres = majority_centres(all, clusters);
  }
  Clusters result;
  for (std::size_t c = 0; c < centres.size(); ++c) {
    if (clusters[c].empty()) continue;
    result.centres.push_back(centres[c]);
    result.members.push_back(std::move(clusters[c]));
  }
  return result;
}

class Trainer {
 public:
  Trainer(std::span<const DescriptorBits> all, const PlaceIndexOptions& options)
      : all_(all), options_(options) {}

  // Depth first; each node's children are appended together so that they stay contiguous.
  void split(std::uint32_t node, const Members& members, int level) {
    if (level < options_.depth && members.size() >= options_.min_split_descriptors &&
        members.size() > static_cast<std::size_t>(options_.branching)) {
      Clusters clusters = k_majority(all_, members, options_.branching, options_.max_iterations, random_);
      if (clusters.centres.size() > 1) {
        const auto first = static_cast<std::uint32_t>(nodes.size());
        nodes[node].first_child = first;
        nodes[node].child_count = static_cast<std::uint32_t>(clusters.centres.size());
        for (const DescriptorBits& centre : clusters.centres) nodes.push_back({.centre = centre});
        for (std::uint32_t c = 0; c < clusters.centres.size(); ++c) {
          split(first + c, clusters.members[c], level + 1);
        }
        return;
      }
    }
    nodes[node].word = word_count++;
  }

  std::vector<VocabularyTree::Node> nodes{1};
  std::uint32_t word_count = 0;

 private:
  std::span<const DescriptorBits> all_;
  PlaceIndexOptions options_;
  Random random_{0x5eedULL};
};

}  // namespace

DescriptorBits to_bits(const Descriptor& descriptor) {
  DescriptorBits bits;
  static_assert(sizeof(bits) == sizeof(descriptor));
  std::memcpy(bits.data(), descriptor.data(), sizeof(bits));
  return bits;
}

VocabularyTree VocabularyTree::train(std::span<const DescriptorBits> descriptors,
                                     const PlaceIndexOptions& options) {
  Trainer trainer(descriptors, options);
  Members all(descriptors.size());
  for (std::uint32_t i = 0; i < all.size(); ++i) all[i] = i;
  trainer.split(0, all, 0);
  return VocabularyTree(std::move(trainer.nodes), trainer.word_count);
}

std::uint32_t VocabularyTree::word_of(const DescriptorBits& descriptor) const {
  const Node* node = &nodes_[0];
  while (node->child_count > 0) {
    std::uint32_t best = node->first_child;
    int best_distance = std::numeric_limits<int>::max();
    for (std::uint32_t c = node->first_child; c < node->first_child + node->child_count; ++c) {
      const int distance = hamming_distance(descriptor, nodes_[c].centre);
      if (distance < best_distance) {
        best_distance = distance;
        best = c;
      }
    }
    node = &nodes_[best];
  }
  return node->word;
}

}  // namespace vkloco::slam
