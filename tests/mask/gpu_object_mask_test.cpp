#include "vkloco/mask/gpu_object_mask.hpp"

#include <cstddef>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "support/error_of.hpp"
#include "support/gpu_fixture.hpp"
#include "vkloco/mask/object_mask.hpp"

namespace vkloco::mask {
namespace {

class GpuObjectMaskTest : public test::GpuTest {};

// Sparse random ids 1..4 (about 3 % of the pixels, some in clusters), so that discs of
// every margin overlap, touch the border and leave gaps.
std::vector<std::uint32_t> random_ids(int width, int height, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<std::uint32_t> id(1, 4);
  std::vector<std::uint32_t> ids(static_cast<std::size_t>(width) * height, 0);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (unit(rng) < 0.02) ids[i] = id(rng);
    if (i > 0 && ids[i - 1] != 0 && unit(rng) < 0.5) ids[i] = ids[i - 1];
  }
  return ids;
}

int masked_count(const Mask& mask) { return std::accumulate(mask.pixels.begin(), mask.pixels.end(), 0); }

// 37 x 23: neither a multiple of a workgroup nor square, so that a swapped row and column
// or a lost tail shows.
TEST_F(GpuObjectMaskTest, RandomIdsGiveTheCpuMaskForEveryMarginAndIdSelection) {
  constexpr int kWidth = 37;
  constexpr int kHeight = 23;
  GpuObjectMask gpu = GpuObjectMask::create(context(), kWidth, kHeight);
  const std::vector<std::vector<std::uint32_t>> selections = {{}, {2}, {1, 3}, {4, 3, 2, 1}, {7}};
  for (const unsigned seed : {1u, 2u}) {
    const std::vector<std::uint32_t> ids = random_ids(kWidth, kHeight, seed);
    for (const int margin : {0, 1, 2, 3, 5, 8, 13}) {
      for (const auto& only_ids : selections) {
        const Mask expected = object_mask(ids, kWidth, kHeight, margin, only_ids);
        const Mask mask = gpu.compute(ids, margin, only_ids);
        ASSERT_EQ(mask.width, kWidth);
        ASSERT_EQ(mask.height, kHeight);
        EXPECT_EQ(mask.pixels, expected.pixels)
            << "seed " << seed << " margin " << margin << " ids " << only_ids.size();
      }
    }
  }
}

// The integer points with dx^2 + dy^2 <= 9: rows of 7, 2 x 5, 2 x 5, 2 x 1 = 29 (as the
// CPU reference's test counts them).
TEST_F(GpuObjectMaskTest, SinglePixelDilatesToTheDiscOfRadius3) {
  GpuObjectMask gpu = GpuObjectMask::create(context(), 21, 17);
  std::vector<std::uint32_t> ids(21 * 17, 0);
  ids[8 * 21 + 10] = 5;
  EXPECT_EQ(masked_count(gpu.compute(ids, 3)), 29);
  EXPECT_EQ(masked_count(gpu.compute(ids, 0)), 1);
  EXPECT_EQ(masked_count(gpu.compute(ids, 3, std::vector<std::uint32_t>{4})), 0);
}

TEST_F(GpuObjectMaskTest, MarginBeyondTheImageMasksEverythingAsTheCpuDoes) {
  GpuObjectMask gpu = GpuObjectMask::create(context(), 16, 12);
  std::vector<std::uint32_t> ids(16 * 12, 0);
  ids[0] = 1;
  for (const int margin : {20, 27, 28, 1000}) {
    EXPECT_EQ(gpu.compute(ids, margin).pixels, object_mask(ids, 16, 12, margin).pixels) << margin;
  }
}

TEST_F(GpuObjectMaskTest, DepthIsZeroedExactlyWhereTheCpuZeroesIt) {
  constexpr int kWidth = 64;
  constexpr int kHeight = 48;
  GpuObjectMask gpu = GpuObjectMask::create(context(), kWidth, kHeight);
  const std::vector<std::uint32_t> ids = random_ids(kWidth, kHeight, 3);
  std::vector<float> depth_m(ids.size());
  for (std::size_t i = 0; i < depth_m.size(); ++i) depth_m[i] = i % 7 == 0 ? 0.0f : 0.5f + 0.001f * float(i % 500);
  const std::vector<std::uint32_t> only_ids = {1, 2};
  std::vector<float> expected = depth_m;
  const Mask expected_mask = object_mask(ids, kWidth, kHeight, 4, only_ids);
  apply_mask(std::span<float>(expected), expected_mask);
  const Mask mask = gpu.apply(ids, 4, only_ids, depth_m);
  EXPECT_EQ(mask.pixels, expected_mask.pixels);
  EXPECT_EQ(depth_m, expected);
  EXPECT_GT(masked_count(mask), 0);
}

TEST_F(GpuObjectMaskTest, ErrorsNameTheInputAndTheExpectation) {
  GpuObjectMask gpu = GpuObjectMask::create(context(), 8, 6);
  const std::vector<std::uint32_t> ids(8 * 6, 0);
  std::vector<float> depth_m(47, 1.0f);
  EXPECT_EQ(test::error_of([&] { gpu.compute(std::vector<std::uint32_t>(47, 0), 1); }),
            "GPU object mask: the id image must have 8x6 = 48 pixels, got 47");
  EXPECT_EQ(test::error_of([&] { gpu.compute(ids, -1); }), "GPU object mask: margin_px must be >= 0, got -1");
  EXPECT_EQ(test::error_of([&] { gpu.apply(ids, 1, {}, depth_m); }),
            "GPU object mask: the depth has 47 pixels, the mask 8x6 = 48");
  EXPECT_EQ(test::error_of([&] { GpuObjectMask::create(context(), 0, 6); }),
            "GPU object mask: the image size must be positive, got 0x6");
}

}  // namespace
}  // namespace vkloco::mask
