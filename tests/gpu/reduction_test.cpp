// The two-pass fixed-order reduction of DESIGN.md (tracker step 5).
#include <gtest/gtest.h>

#include <bit>
#include <random>

#include "support/gpu_fixture.hpp"
#include "vkloco/gpu/sum_reduction.hpp"

namespace vkloco::gpu {
namespace {

using Reduction = test::GpuTest;

std::vector<float> random_values(std::size_t count, float lo, float hi, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uniform(lo, hi);
  std::vector<float> values(count);
  for (float& v : values) v = uniform(rng);
  return values;
}

double double_sum(const std::vector<float>& values) {
  double sum = 0.0;
  for (float v : values) sum += v;
  return sum;
}

float gpu_sum(const Context& context, const SumReduction& sum) {
  CommandStream stream = CommandStream::create(context);
  stream.begin();
  sum.record(stream);
  stream.submit_and_wait();
  return sum.result();
}

TEST_F(Reduction, SumOf262144FloatsMatchesDoubleAndIsBitIdenticalOver10Runs) {
  constexpr std::uint32_t kCount = 512 * 512;
  // Signed values make cancellation, and so the order of additions, matter.
  const std::vector<float> values = random_values(kCount, -1.0f, 1.5f, 42);
  Buffer input = Buffer::create(context(), kCount * sizeof(float), BufferKind::device);
  input.upload_span(std::span<const float>(values));
  const SumReduction sum = SumReduction::create(context(), input, kCount);
  const double expected = double_sum(values);
  const float first = gpu_sum(context(), sum);
  // float accumulation over 262144 terms of |v| <= 1.5: well below 1e-5 of the absolute sum.
  double absolute = 0.0;
  for (float v : values) absolute += std::abs(v);
  EXPECT_NEAR(first, expected, 1e-6 * absolute);
  for (int run = 1; run < 10; ++run) {
    EXPECT_EQ(std::bit_cast<std::uint32_t>(gpu_sum(context(), sum)), std::bit_cast<std::uint32_t>(first))
        << "run " << run;
  }
}

TEST_F(Reduction, HandlesCountsThatAreNotMultiplesOfTheWorkgroup) {
  for (std::uint32_t count : {1u, 255u, 257u, 33333u}) {
    const std::vector<float> values = random_values(count, 0.0f, 1.0f, count);
    Buffer input = Buffer::create(context(), count * sizeof(float), BufferKind::device);
    input.upload_span(std::span<const float>(values));
    const SumReduction sum = SumReduction::create(context(), input, count);
    EXPECT_NEAR(gpu_sum(context(), sum), double_sum(values), 1e-6 * double(count)) << count;
  }
}

}  // namespace
}  // namespace vkloco::gpu
