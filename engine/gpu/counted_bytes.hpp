#pragma once
// A count of live device memory (private to engine/gpu): each Buffer and Image holds one
// for its allocation, so that the context knows the total of what is alive.

#include <atomic>
#include <cstdint>
#include <utility>

namespace vkloco::gpu {

// Device memory counted in its context's total for as long as it lives: the engine's own
// figure of its live allocations (memory_usage.hpp), for drivers without VK_EXT_memory_budget.
class CountedBytes {
 public:
  CountedBytes() = default;
  CountedBytes(std::atomic<std::uint64_t>& total, std::uint64_t bytes) : total_(&total), bytes_(bytes) {
    total += bytes;
  }
  CountedBytes(CountedBytes&& other) noexcept { swap(other); }
  CountedBytes& operator=(CountedBytes&& other) noexcept {
    CountedBytes(std::move(other)).swap(*this);
    return *this;
  }
  ~CountedBytes() {
    if (total_ != nullptr) *total_ -= bytes_;
  }

 private:
  void swap(CountedBytes& other) noexcept {
    std::swap(total_, other.total_);
    std::swap(bytes_, other.bytes_);
  }
  std::atomic<std::uint64_t>* total_ = nullptr;
  std::uint64_t bytes_ = 0;
};

}  // namespace vkloco::gpu
