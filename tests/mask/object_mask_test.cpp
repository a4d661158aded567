#include "vkloco/mask/object_mask.hpp"

#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include "support/error_of.hpp"

namespace vkloco::mask {
namespace {

constexpr int kWidth = 21;
constexpr int kHeight = 17;

std::vector<std::uint32_t> empty_ids() {
  return std::vector<std::uint32_t>(static_cast<std::size_t>(kWidth) * kHeight, 0);
}

std::size_t at(int u, int v) { return static_cast<std::size_t>(v) * kWidth + u; }

int masked_count(const Mask& mask) {
  return std::accumulate(mask.pixels.begin(), mask.pixels.end(), 0);
}

TEST(ObjectMask, SinglePixelWithoutMarginIsItself) {
  auto ids = empty_ids();
  ids[at(10, 8)] = 3;
  const Mask mask = object_mask(ids, kWidth, kHeight, 0);
  EXPECT_EQ(masked_count(mask), 1);
  EXPECT_EQ(mask.pixels[at(10, 8)], 1);
}

// The integer points of a disc of radius 2 (dx^2 + dy^2 <= 4), by hand: rows dy = 0: 5,
// dy = +-1: 3 each (dx^2 <= 3), dy = +-2: 1 each: 13.
TEST(ObjectMask, SinglePixelDilatesToTheDiscOfRadius2) {
  auto ids = empty_ids();
  ids[at(10, 8)] = 1;
  const Mask mask = object_mask(ids, kWidth, kHeight, 2);
  EXPECT_EQ(masked_count(mask), 13);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const int du = u - 10;
      const int dv = v - 8;
      EXPECT_EQ(mask.pixels[at(u, v)], du * du + dv * dv <= 4 ? 1 : 0) << u << "," << v;
    }
  }
}

// Radius 3: rows dy = 0: 7, +-1: 5 (dx^2 <= 8), +-2: 5 (dx^2 <= 5), +-3: 1: 29.
TEST(ObjectMask, SinglePixelDilatesToTheDiscOfRadius3) {
  auto ids = empty_ids();
  ids[at(10, 8)] = 1;
  EXPECT_EQ(masked_count(object_mask(ids, kWidth, kHeight, 3)), 29);
}

// A 3x4 block dilated by 1 (the plus-shaped disc): the block's 12 pixels, 3 more above
// and below, 4 more left and right; the corners stay: 12 + 6 + 8 = 26.
TEST(ObjectMask, RegionDilatesByTheMargin) {
  auto ids = empty_ids();
  for (int v = 5; v < 9; ++v) {
    for (int u = 4; u < 7; ++u) ids[at(u, v)] = 7;
  }
  const Mask mask = object_mask(ids, kWidth, kHeight, 1);
  EXPECT_EQ(masked_count(mask), 26);
  EXPECT_EQ(mask.pixels[at(3, 5)], 1);
  EXPECT_EQ(mask.pixels[at(3, 4)], 0);  // diagonal of the corner: distance sqrt(2) > 1
  EXPECT_EQ(mask.pixels[at(5, 9)], 1);
}

// Clipped at the border: a corner pixel with radius 2 keeps the quarter disc with dx, dy
// >= 0: rows dy = 0: 3, dy = 1: 2, dy = 2: 1: 6.
TEST(ObjectMask, DilationIsClippedAtTheImageBorder) {
  auto ids = empty_ids();
  ids[at(0, 0)] = 1;
  EXPECT_EQ(masked_count(object_mask(ids, kWidth, kHeight, 2)), 6);
}

TEST(ObjectMask, OnlyTheGivenIdsAreMasked) {
  auto ids = empty_ids();
  ids[at(2, 2)] = 1;
  ids[at(10, 8)] = 2;
  ids[at(18, 14)] = 3;
  const std::vector<std::uint32_t> only{2, 3};
  const Mask mask = object_mask(ids, kWidth, kHeight, 0, only);
  EXPECT_EQ(masked_count(mask), 2);
  EXPECT_EQ(mask.pixels[at(2, 2)], 0);
  EXPECT_EQ(mask.pixels[at(10, 8)], 1);
  EXPECT_EQ(mask.pixels[at(18, 14)], 1);
}

TEST(ObjectMask, DepthIsZeroedExactlyOnTheMask) {
  auto ids = empty_ids();
  for (int u = 3; u < 9; ++u) ids[at(u, 6)] = 5;
  const Mask mask = object_mask(ids, kWidth, kHeight, 2);

  io::DepthImage depth{kWidth, kHeight, {}};
  std::vector<float> depth_m;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    depth.pixels.push_back(static_cast<std::uint16_t>(1000 + i));
    depth_m.push_back(1.0f + 0.001f * static_cast<float>(i));
  }
  const io::DepthImage original = depth;
  const std::vector<float> original_m = depth_m;
  apply_mask(depth, mask);
  apply_mask(depth_m, mask);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const bool masked = mask.pixels[i] != 0;
    EXPECT_EQ(depth.pixels[i], masked ? 0 : original.pixels[i]) << i;
    EXPECT_EQ(depth_m[i], masked ? 0.0f : original_m[i]) << i;
  }
}

TEST(ObjectMask, ErrorsNameTheInputAndTheExpectation) {
  const auto ids = empty_ids();
  EXPECT_EQ(test::error_of([&] { object_mask(ids, kWidth, kHeight + 1, 0); }),
            "object mask: the id image must have 21x18 = 378 pixels, got 357");
  EXPECT_EQ(test::error_of([&] { object_mask(ids, kWidth, kHeight, -1); }),
            "object mask: margin_px must be >= 0, got -1");
  io::DepthImage depth{kWidth + 1, kHeight, std::vector<std::uint16_t>(22 * 17, 0)};
  const Mask mask = object_mask(ids, kWidth, kHeight, 0);
  EXPECT_EQ(test::error_of([&] { apply_mask(depth, mask); }),
            "apply mask: the depth image is 22x17, the mask 21x17; they must match");
}

}  // namespace
}  // namespace vkloco::mask
