#include "vkloco/slam/place_recognition.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "vkloco/error.hpp"
#include "vocabulary_tree.hpp"

namespace vkloco::slam {
namespace {

// A word of an image and its TF-IDF weight. A bag is sorted by word, its weights sum to
// 1 (L1), so that DBoW2's L1 score 1 - |a - b|_1 / 2 is the sum of min(a_w, b_w) over
// the words both share: the inverted file visits only those.
struct WordWeight {
  std::uint32_t word = 0;
  float weight = 0.0f;
};
using Bag = std::vector<WordWeight>;

struct Posting {
  std::uint32_t slot = 0;  // the keyframe's position in Impl::entries
  float weight = 0.0f;
};

struct WordCount {
  std::uint32_t word = 0;
  std::uint32_t count = 0;
};

// How often each word occurs among `descriptors`, sorted by word.
std::vector<WordCount> count_words(const VocabularyTree& tree,
                                   std::span<const DescriptorBits> descriptors) {
  std::vector<std::uint32_t> words(descriptors.size());
  std::transform(descriptors.begin(), descriptors.end(), words.begin(),
                 [&](const DescriptorBits& d) { return tree.word_of(d); });
  std::sort(words.begin(), words.end());
  std::vector<WordCount> counts;
  for (std::uint32_t word : words) {
    if (counts.empty() || counts.back().word != word) counts.push_back({word, 0});
    ++counts.back().count;
  }
  return counts;
}

// Term frequency times inverse document frequency, L1-normalized.
Bag weigh(const std::vector<WordCount>& counts, const std::vector<double>& idf) {
  Bag bag;
  bag.reserve(counts.size());
  double total = 0.0;
  for (const WordCount& c : counts) total += c.count * idf[c.word];
  for (const WordCount& c : counts) {
    bag.push_back({c.word, static_cast<float>(c.count * idf[c.word] / total)});
  }
  return bag;
}

std::vector<DescriptorBits> bits_of(std::span<const Descriptor> descriptors) {
  std::vector<DescriptorBits> bits(descriptors.size());
  std::transform(descriptors.begin(), descriptors.end(), bits.begin(),
                 [](const Descriptor& d) { return to_bits(d); });
  return bits;
}

void check(const PlaceIndexOptions& options) {
  const auto fail = [](const std::string& what) {
    throw Error("PlaceIndexOptions: " + what);
  };
  if (options.branching < 2) fail("branching must be >= 2, got " + std::to_string(options.branching));
  if (options.depth < 1) fail("depth must be >= 1, got " + std::to_string(options.depth));
  if (options.max_iterations < 1) {
    fail("max_iterations must be >= 1, got " + std::to_string(options.max_iterations));
  }
  if (options.max_training_descriptors < 1) fail("max_training_descriptors must be >= 1, got 0");
}

}  // namespace

struct PlaceIndex::Impl {
  struct Entry {
    KeyframeId id = 0;
    std::vector<DescriptorBits> descriptors;  // kept for the next training
    Bag bag;
  };

  PlaceIndexOptions options;
  std::vector<Entry> entries;  // in insertion order
  std::unordered_map<KeyframeId, std::uint32_t> slot_of;
  std::optional<VocabularyTree> tree;
  std::vector<double> idf;                     // per word
  std::vector<std::vector<Posting>> inverted;  // per word, by ascending slot
  std::size_t stored_descriptors = 0;
  std::size_t trained_on = 0;  // stored_descriptors at the last training

  void add(KeyframeId id, std::vector<DescriptorBits> descriptors);
  void remove(std::span<const KeyframeId> ids);
  void train();
  void index_entry(std::uint32_t slot);
  std::vector<PlaceCandidate> query(std::span<const Descriptor> descriptors,
                                    std::size_t max_candidates,
                                    std::span<const KeyframeId> excluded) const;
};

void PlaceIndex::Impl::add(KeyframeId id, std::vector<DescriptorBits> descriptors) {
  if (slot_of.contains(id)) {
    throw Error("PlaceIndex::add: keyframe " + std::to_string(id) + " is already in the index");
  }
  const auto slot = static_cast<std::uint32_t>(entries.size());
  stored_descriptors += descriptors.size();
  entries.push_back({.id = id, .descriptors = std::move(descriptors), .bag = {}});
  slot_of.emplace(id, slot);
  // Doubling keeps the total training time within a small multiple of the last one's,
  // however the map grows, while the vocabulary follows what the map has seen.
  if (stored_descriptors > 0 && (!tree || stored_descriptors >= 2 * trained_on)) {
    train();
  } else if (tree) {
    entries[slot].bag = weigh(count_words(*tree, entries[slot].descriptors), idf);
    index_entry(slot);
  }
}

void PlaceIndex::Impl::train() {
  const std::size_t step = (stored_descriptors + options.max_training_descriptors - 1) /
                           options.max_training_descriptors;
  std::vector<DescriptorBits> sample;
  sample.reserve(stored_descriptors / step + 1);
  std::size_t index = 0;
  for (const Entry& entry : entries) {
    for (const DescriptorBits& d : entry.descriptors) {
      if (index++ % step == 0) sample.push_back(d);
    }
  }
  tree = VocabularyTree::train(sample, options);

  std::vector<std::vector<WordCount>> counts(entries.size());
  std::vector<std::uint32_t> keyframes_with_word(tree->word_count(), 0);
  for (std::size_t slot = 0; slot < entries.size(); ++slot) {
    counts[slot] = count_words(*tree, entries[slot].descriptors);
    for (const WordCount& c : counts[slot]) ++keyframes_with_word[c.word];
  }
  // DBoW2's ln(N / n_w), with N + 1 so that a word every keyframe has still counts a
  // little and a one-keyframe index still ranks; n_w >= 1 for words no keyframe has.
  idf.resize(tree->word_count());
  const double n = static_cast<double>(entries.size()) + 1.0;
  for (std::size_t w = 0; w < idf.size(); ++w) {
    idf[w] = std::log(n / std::max<std::uint32_t>(keyframes_with_word[w], 1));
  }
  inverted.assign(tree->word_count(), {});
  for (std::uint32_t slot = 0; slot < entries.size(); ++slot) {
    entries[slot].bag = weigh(counts[slot], idf);
    index_entry(slot);
  }
  trained_on = stored_descriptors;
}

void PlaceIndex::Impl::index_entry(std::uint32_t slot) {
  for (const WordWeight& w : entries[slot].bag) inverted[w.word].push_back({slot, w.weight});
}

void PlaceIndex::Impl::remove(std::span<const KeyframeId> ids) {
  const std::unordered_set<KeyframeId> gone(ids.begin(), ids.end());
  std::erase_if(entries, [&](const Entry& entry) { return gone.contains(entry.id); });
  slot_of.clear();
  stored_descriptors = 0;
  for (auto& postings : inverted) postings.clear();
  for (std::uint32_t slot = 0; slot < entries.size(); ++slot) {
    slot_of.emplace(entries[slot].id, slot);
    stored_descriptors += entries[slot].descriptors.size();
    index_entry(slot);
  }
}

std::vector<PlaceCandidate> PlaceIndex::Impl::query(std::span<const Descriptor> descriptors,
                                                    std::size_t max_candidates,
                                                    std::span<const KeyframeId> excluded) const {
  if (!tree || descriptors.empty() || max_candidates == 0) return {};
  const Bag bag = weigh(count_words(*tree, bits_of(descriptors)), idf);
  std::vector<double> scores(entries.size(), 0.0);
  for (const WordWeight& w : bag) {
    for (const Posting& p : inverted[w.word]) scores[p.slot] += std::min(w.weight, p.weight);
  }
  const std::unordered_set<KeyframeId> skip(excluded.begin(), excluded.end());
  std::vector<PlaceCandidate> candidates;
  for (std::uint32_t slot = 0; slot < entries.size(); ++slot) {
    if (scores[slot] > 0.0 && !skip.contains(entries[slot].id)) {
      candidates.push_back({entries[slot].id, scores[slot]});
    }
  }
  const auto better = [](const PlaceCandidate& a, const PlaceCandidate& b) {
    return a.score != b.score ? a.score > b.score : a.keyframe < b.keyframe;
  };
  const std::size_t kept = std::min(max_candidates, candidates.size());
  std::partial_sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(kept),
                    candidates.end(), better);
  candidates.resize(kept);
  return candidates;
}

PlaceIndex::PlaceIndex() : PlaceIndex(PlaceIndexOptions{}) {}

PlaceIndex::PlaceIndex(const PlaceIndexOptions& options) : impl_(std::make_unique<Impl>()) {
  check(options);
  impl_->options = options;
}

PlaceIndex::~PlaceIndex() = default;
PlaceIndex::PlaceIndex(PlaceIndex&&) noexcept = default;
PlaceIndex& PlaceIndex::operator=(PlaceIndex&&) noexcept = default;

void PlaceIndex::add(KeyframeId keyframe, std::span<const Descriptor> descriptors) {
  impl_->add(keyframe, bits_of(descriptors));
}

void PlaceIndex::remove(std::span<const KeyframeId> keyframes) { impl_->remove(keyframes); }

std::size_t PlaceIndex::size() const { return impl_->entries.size(); }

std::vector<PlaceCandidate> PlaceIndex::query(std::span<const Descriptor> descriptors,
                                              std::size_t max_candidates,
                                              std::span<const KeyframeId> excluded) const {
  return impl_->query(descriptors, max_candidates, excluded);
}

}  // namespace vkloco::slam
