// The depth measurement model on exact synthetic depth images, without a GPU.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "vkloco/camera/calibration.hpp"
#include "vkloco/error.hpp"
#include "vkloco/sensor/depth_noise.hpp"

namespace vkloco::sensor {
namespace {

using ::testing::HasSubstr;

const camera::Calibration& wfov() {
  static const camera::Calibration c =
      camera::read_calibration(VKLOCO_ASSETS_DIR "/calibrations/azure_kinect_wfov_2x2binned.json");
  return c;
}

const camera::RayTable& wfov_rays() {
  static const camera::RayTable rays(wfov().depth);
  return rays;
}

std::vector<float> constant_depth(float depth_m) {
  return std::vector<float>(std::size_t(wfov().depth.width) * std::size_t(wfov().depth.height), depth_m);
}

struct Statistics {
  double mean_m = 0.0;
  double std_m = 0.0;
  std::size_t valid = 0;
};

// Over the valid pixels of the disc, in metres.
Statistics statistics(const std::vector<std::uint16_t>& measured) {
  Statistics s;
  double sum = 0.0, sum2 = 0.0;
  for (std::uint16_t d : measured) {
    if (d == 0) continue;
    const double z = d * wfov().depth_scale;
    sum += z;
    sum2 += z * z;
    ++s.valid;
  }
  s.mean_m = sum / double(s.valid);
  s.std_m = std::sqrt(sum2 / double(s.valid) - s.mean_m * s.mean_m);
  return s;
}

std::vector<std::uint16_t> measure(const std::vector<float>& depth, const DepthNoiseOptions& options,
                                   std::uint64_t seed = 1, std::uint64_t frame = 0) {
  return measure_depth({.exact_depth_m = depth, .seed = seed, .frame = frame}, wfov_rays(), options,
                       wfov().depth_scale);
}

TEST(DepthNoise, StandardDeviationFollowsTheQuadraticLawAt1mAnd2m) {
  // ~200k samples per depth: the std estimate is good to about 0.5 %; 1 mm quantization
  // adds 1/12 mm^2 of variance. A linear law would give 3 mm at 2 m, not 6 mm.
  const DepthNoiseOptions options;
  for (const double z : {1.0, 2.0}) {
    const Statistics s = statistics(measure(constant_depth(float(z)), options));
    const double expected = std::sqrt(std::pow(depth_sigma_m(options, z), 2) + 1e-6 / 12.0);
    EXPECT_NEAR(s.std_m, expected, 0.03 * expected) << "at " << z << " m";
    EXPECT_NEAR(s.mean_m, z, 0.0002) << "noise must be unbiased";
  }
  EXPECT_DOUBLE_EQ(depth_sigma_m(options, 1.0), 0.0015);
  EXPECT_DOUBLE_EQ(depth_sigma_m(options, 2.0), 0.006);
}

TEST(DepthNoise, SettableSigmaIsHonoured) {
  const DepthNoiseOptions options{.sigma_at_1m_m = 0.004, .sigma_exponent = 1.0};
  const Statistics s = statistics(measure(constant_depth(2.0f), options));
  EXPECT_NEAR(s.std_m, 0.008, 0.03 * 0.008);
}

TEST(DepthNoise, DropoutRateMatchesTheProbability) {
  const DepthNoiseOptions options{.dropout_probability = 0.05};
  const std::size_t disc = wfov_rays().valid_pixel_count();
  const Statistics s = statistics(measure(constant_depth(1.0f), options));
  const double dropped = 1.0 - double(s.valid) / double(disc);
  // Binomial with n = 206k: the standard error of the rate is 0.05 %.
  EXPECT_NEAR(dropped, 0.05, 0.003);
}

TEST(DepthNoise, InvalidOutsideTheDiscAndOutsideTheRange) {
  const DepthNoiseOptions options{.dropout_probability = 0.0};
  const std::vector<std::uint16_t> measured = measure(constant_depth(1.0f), options);
  const auto valid = wfov_rays().validity();
  for (std::size_t i = 0; i < measured.size(); ++i) {
    if (!valid[i]) {
      ASSERT_EQ(measured[i], 0) << "pixel " << i << " lies outside the illuminated disc";
    }
  }
  for (const float z : {0.2f, 3.0f}) {
    const std::vector<std::uint16_t> out_of_range = measure(constant_depth(z), options);
    EXPECT_EQ(std::count(out_of_range.begin(), out_of_range.end(), 0), long(out_of_range.size())) << z << " m";
  }
  const DepthNoiseOptions wider{.min_depth_m = 0.1, .max_depth_m = 5.0, .dropout_probability = 0.0};
  EXPECT_EQ(statistics(measure(constant_depth(3.0f), wider)).valid, wfov_rays().valid_pixel_count());
}

TEST(DepthNoise, SameSeedSameBytesOtherSeedOrFrameDiffers) {
  const std::vector<float> depth = constant_depth(1.5f);
  const DepthNoiseOptions options;
  EXPECT_EQ(measure(depth, options, 7, 3), measure(depth, options, 7, 3));
  EXPECT_NE(measure(depth, options, 7, 3), measure(depth, options, 8, 3));
  EXPECT_NE(measure(depth, options, 7, 3), measure(depth, options, 7, 4));
}

// A 1 m plane with a square step to 2 m in the middle: the only depth edges.
std::vector<float> step_depth(int* edge_pixels) {
  const int w = wfov().depth.width, h = wfov().depth.height;
  std::vector<float> depth(std::size_t(w) * std::size_t(h), 2.0f);
  for (int v = 200; v < 300; ++v) {
    for (int u = 200; u < 300; ++u) depth[std::size_t(v * w + u)] = 1.0f;
  }
  *edge_pixels = 4 * 100 * 2;  // both sides of the square's outline
  return depth;
}

bool at_step_edge(int u, int v) {
  const auto inside = [](int x, int y) { return x >= 200 && x < 300 && y >= 200 && y < 300; };
  for (const auto& [du, dv] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
    if (inside(u, v) != inside(u + du, v + dv)) return true;
  }
  return false;
}

TEST(DepthNoise, MixedPixelsAppearOnlyAtDepthEdges) {
  int edge_pixels = 0;
  const std::vector<float> depth = step_depth(&edge_pixels);
  const DepthNoiseOptions options{.dropout_probability = 0.0};
  const std::vector<std::uint16_t> measured = measure(depth, options);
  const int w = wfov().depth.width;
  int mixed = 0, dropped_at_edges = 0;
  for (int v = 0; v < wfov().depth.height; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = std::size_t(v * w + u);
      if (!wfov_rays().is_valid(u, v)) continue;
      const double exact = depth[i];
      const double z = measured[i] * wfov().depth_scale;
      const bool is_edge = at_step_edge(u, v);
      if (measured[i] == 0) {
        ASSERT_TRUE(is_edge) << "dropped away from an edge at " << u << ", " << v;
        ++dropped_at_edges;
        continue;
      }
      // 6 sigma of the law at the true depth, plus quantization.
      const bool far_from_truth = std::abs(z - exact) > 6.0 * depth_sigma_m(options, exact) + 0.001;
      if (far_from_truth) {
        ASSERT_TRUE(is_edge) << "a value between the surfaces away from an edge at " << u << ", " << v;
        EXPECT_GT(z, 1.0);
        EXPECT_LT(z, 2.0);
        ++mixed;
      }
    }
  }
  // With p_mixed 0.3 and p_drop 0.5 about 30 % of the 800 edge pixels mix (most of them
  // visibly), 35 % drop.
  EXPECT_GT(mixed, edge_pixels / 6);
  EXPECT_NEAR(dropped_at_edges, 0.35 * edge_pixels, 0.08 * edge_pixels);
}

TEST(DepthNoise, QuantizesWithTheDepthScale) {
  const DepthNoiseOptions exact{.sigma_at_1m_m = 0.0, .dropout_probability = 0.0};
  const std::vector<std::uint16_t> mm = measure_depth({.exact_depth_m = constant_depth(1.2344f)}, wfov_rays(), exact, 0.001);
  const std::vector<std::uint16_t> tum = measure_depth({.exact_depth_m = constant_depth(1.2344f)}, wfov_rays(), exact, 1.0 / 5000);
  const std::size_t centre = 256 * 512 + 256;
  EXPECT_EQ(mm[centre], 1234);
  EXPECT_EQ(tum[centre], 6172);
}

TEST(DepthNoise, RejectsOptionsOutOfRange) {
  const auto message = [](const DepthNoiseOptions& o) {
    try {
      validate(o);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message({.sigma_at_1m_m = -1.0}), HasSubstr("sigma_at_1m_m must be in [0, 1) m, got -1"));
  EXPECT_THAT(message({.dropout_probability = 1.5}), HasSubstr("dropout_probability must be in [0, 1], got 1.5"));
  EXPECT_THAT(message({.min_depth_m = 3.0, .max_depth_m = 2.0}), HasSubstr("max_depth_m must be finite and > min_depth_m"));
  EXPECT_EQ(message({}), "no error");
}

}  // namespace
}  // namespace vkloco::sensor
