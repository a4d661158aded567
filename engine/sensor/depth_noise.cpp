#include "vkloco/sensor/depth_noise.hpp"

#include <cassert>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "counter_random.hpp"
#include "vkloco/error.hpp"

namespace vkloco::sensor {
namespace {

// The draws of one pixel (CounterRandom streams).
enum Stream : std::uint32_t { kDropout = 0, kEdge = 1, kMixFraction = 2, kEdgeDropout = 3, kNoise = 4 /* and 5 */ };

void require(bool ok, const char* option, double value, const char* expected) {
  if (!ok) {
    char got[32];
    std::snprintf(got, sizeof got, "%g", value);
    throw Error(std::string("depth noise option ") + option + " must be " + expected + ", got " + got);
  }
}

// The depth of the 4-neighbour across the strongest discontinuity at pixel (u, v), 0 for
// a neighbour without a return, NaN when no neighbour differs by more than the jump.
// Neighbours outside the illuminated disc do not count: the disc's rim is no surface edge.
float edge_partner(std::span<const float> depth, std::span<const std::uint8_t> valid, int width,
                   int height, int u, int v, float jump_m) {
  const float z = depth[std::size_t(v) * std::size_t(width) + std::size_t(u)];
  float partner = std::numeric_limits<float>::quiet_NaN();
  float largest = jump_m;
  const int du[4] = {-1, 1, 0, 0};
  const int dv[4] = {0, 0, -1, 1};
  for (int k = 0; k < 4; ++k) {
    const int nu = u + du[k];
    const int nv = v + dv[k];
    if (nu < 0 || nv < 0 || nu >= width || nv >= height) continue;
    const std::size_t j = std::size_t(nv) * std::size_t(width) + std::size_t(nu);
    if (!valid[j]) continue;
    const float n = depth[j];
    const float difference = n > 0.0f ? std::abs(n - z) : std::numeric_limits<float>::infinity();
    if (difference > largest) {
      largest = difference;
      partner = n;
    }
  }
  return partner;
}

std::uint16_t quantize(double depth_m, double depth_scale) {
  const double units = std::round(depth_m / depth_scale);
  if (!(units >= 1.0 && units <= 65535.0)) return 0;
  return static_cast<std::uint16_t>(units);
}

}  // namespace

DepthNoiseOptions noise_free(const DepthNoiseOptions& range) {
  DepthNoiseOptions options = range;
  options.sigma_at_1m_m = 0.0;
  options.dropout_probability = 0.0;
  options.mixed_pixel_probability = 0.0;
  options.edge_dropout_probability = 0.0;
  return options;
}

void validate(const DepthNoiseOptions& o) {
  require(o.min_depth_m >= 0.0 && std::isfinite(o.min_depth_m), "min_depth_m", o.min_depth_m, ">= 0");
  require(o.max_depth_m > o.min_depth_m && std::isfinite(o.max_depth_m), "max_depth_m", o.max_depth_m,
          "finite and > min_depth_m");
  require(o.sigma_at_1m_m >= 0.0 && o.sigma_at_1m_m < 1.0, "sigma_at_1m_m", o.sigma_at_1m_m, "in [0, 1) m");
  require(o.sigma_exponent >= 0.0 && o.sigma_exponent <= 4.0, "sigma_exponent", o.sigma_exponent, "in [0, 4]");
  require(o.edge_jump_m > 0.0 && std::isfinite(o.edge_jump_m), "edge_jump_m", o.edge_jump_m, "> 0");
  for (const auto& [name, p] : {std::pair{"dropout_probability", o.dropout_probability},
                                std::pair{"mixed_pixel_probability", o.mixed_pixel_probability},
                                std::pair{"edge_dropout_probability", o.edge_dropout_probability}}) {
    require(p >= 0.0 && p <= 1.0, name, p, "in [0, 1]");
  }
}

double depth_sigma_m(const DepthNoiseOptions& options, double depth_m) {
  return options.sigma_at_1m_m * std::pow(depth_m, options.sigma_exponent);
}

std::vector<std::uint16_t> measure_depth(const DepthNoiseInput& input, const camera::RayTable& rays,
                                         const DepthNoiseOptions& options, double depth_scale) {
  const int width = rays.width();
  const int height = rays.height();
  assert(input.exact_depth_m.size() == std::size_t(width) * std::size_t(height));
  const CounterRandom random(input.seed, input.frame);
  const auto valid = rays.validity();
  const auto jump = static_cast<float>(options.edge_jump_m);
  std::vector<std::uint16_t> out(input.exact_depth_m.size(), 0);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const std::size_t i = std::size_t(v) * std::size_t(width) + std::size_t(u);
      double z = input.exact_depth_m[i];
      if (!valid[i] || !(z > 0.0)) continue;
      if (random.uniform(i, kDropout) < options.dropout_probability) continue;
      const float partner = edge_partner(input.exact_depth_m, valid, width, height, u, v, jump);
      if (!std::isnan(partner)) {
        if (random.uniform(i, kEdge) < options.mixed_pixel_probability) {
          if (!(partner > 0.0f)) continue;  // no second surface to mix with: too little signal
          z += (double(partner) - z) * random.uniform(i, kMixFraction);
        } else if (random.uniform(i, kEdgeDropout) < options.edge_dropout_probability) {
          continue;
        }
      }
      z += depth_sigma_m(options, z) * random.normal(i, kNoise);
      if (z < options.min_depth_m || z > options.max_depth_m) continue;
      out[i] = quantize(z, depth_scale);
    }
  }
  return out;
}

}  // namespace vkloco::sensor
