#pragma once
// The Azure Kinect's depth measurement errors, applied to an exact rendered depth image:
// working range, the illuminated disc, depth-dependent noise, random dropouts and mixed
// ("flying") pixels at depth discontinuities, then uint16 quantization. Every random
// draw is a function of (seed, frame, pixel), so the result never depends on threads.

#include <cstdint>
#include <span>
#include <vector>

#include "vkloco/camera/ray_table.hpp"

namespace vkloco::sensor {

// The Azure Kinect's depth errors: its range, noise growing with depth, dropouts and
// mixed pixels at depth edges.
struct DepthNoiseOptions {
  // Working range on z; WFOV 2x2 binned (Microsoft hardware specification).
  double min_depth_m = 0.25;
  double max_depth_m = 2.88;
  // Random error: sigma(z) = sigma_at_1m_m * (z / 1 m)^sigma_exponent. A ToF pixel's
  // noise falls with the returned signal, which falls with z^2; the quadratic law keeps
  // the far end (12 mm at 2.88 m) inside the specification's 17 mm. 0 disables noise.
  double sigma_at_1m_m = 0.0015;
  double sigma_exponent = 2.0;
  // Share of valid pixels lost at random (low signal, saturation, filtered outliers).
  double dropout_probability = 0.01;
  // A pixel is at a depth edge when a 4-neighbour's depth differs by more than this, or
  // the neighbour has no return. Such a pixel mixes both surfaces' light: with
  // mixed_pixel_probability it reads a depth uniformly between the two (or is dropped
  // when the neighbour returned nothing), otherwise it is dropped with
  // edge_dropout_probability (the SDK filters most flying pixels).
  double edge_jump_m = 0.05;
  double mixed_pixel_probability = 0.3;
  double edge_dropout_probability = 0.5;
};

// The exact depth within the working range of `range` (its min_depth_m and max_depth_m):
// no random error, no dropouts, no mixed or dropped edge pixels. Only the uint16
// quantization to depth_scale remains.
DepthNoiseOptions noise_free(const DepthNoiseOptions& range = {});

// Throws vkloco::Error naming the option when a value is out of its range (negative
// sigma, probabilities outside [0, 1], min_depth_m >= max_depth_m, ...).
void validate(const DepthNoiseOptions& options);

// The standard deviation the law above gives at depth z, metres.
double depth_sigma_m(const DepthNoiseOptions& options, double depth_m);

// What a frame is made of: the exact depth (metres along z, 0 = nothing) of a
// rays.width() x rays.height() image, and the frame's identity for the random draws.
struct DepthNoiseInput {
  std::span<const float> exact_depth_m;
  std::uint64_t seed = 0;
  std::uint64_t frame = 0;
};

// The measured depth in units of depth_scale, 0 where there is no measurement: outside
// the ray table's valid disc, outside the range, dropped, or beyond uint16.
std::vector<std::uint16_t> measure_depth(const DepthNoiseInput& input, const camera::RayTable& rays,
                                         const DepthNoiseOptions& options, double depth_scale);

}  // namespace vkloco::sensor
