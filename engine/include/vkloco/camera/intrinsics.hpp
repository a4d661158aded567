#pragma once
// Intrinsic parameters of one camera: a pinhole, or the Brown-Conrady model with the
// rational radial term and the metric-radius limit, exactly as the Azure Kinect SDK
// (k4a) implements it. See shared/reference/azure_kinect.md.

#include <array>
#include <string_view>

namespace vkloco::camera {

// The lens model of a camera: ideal pinhole or Brown-Conrady (rational radial, as the
// Azure Kinect SDK's).
enum class LensModel { pinhole, brown_conrady };

// The model's name in calibration.json: "pinhole" or "brown_conrady".
std::string_view to_string(LensModel model);

// The model named `name`; throws vkloco::Error listing the valid names otherwise.
LensModel parse_lens_model(std::string_view name);

// The k4a SDK treats a metric radius that was not estimated (<= 1e-4) as 1.7, about a
// 120 deg field of view; see effective_metric_radius().
inline constexpr double kUnsetMetricRadiusLimit = 1e-4;
inline constexpr double kDefaultMetricRadius = 1.7;

// Pixel coordinates put pixel centres at integers (OpenCV). Width, height and the
// focal lengths have no meaningful default and must be set; the distortion defaults to
// none. Distortion terms and the metric radius are in normalized (z = 1) units.
struct Intrinsics {
  LensModel model = LensModel::brown_conrady;
  int width = 0;  // pixels
  int height = 0;
  double fx = 0.0;  // pixels
  double fy = 0.0;
  double cx = 0.0;  // pixels
  double cy = 0.0;
  std::array<double, 6> k{};  // k1..k6: radial numerator k1..k3, denominator k4..k6
  double p1 = 0.0;            // tangential terms
  double p2 = 0.0;
  double codx = 0.0;  // centre of distortion; 0 for every Azure Kinect
  double cody = 0.0;
  double metric_radius = 0.0;  // largest valid normalized radius; <= 1e-4 means 1.7

  bool operator==(const Intrinsics&) const = default;  // field by field
};

// Throws vkloco::Error naming the field as `<name>.<field>` and its value when a
// parameter is not finite, a size or focal length is not positive, the metric radius is
// negative, or a pinhole carries distortion terms.
void validate(const Intrinsics& intrinsics, std::string_view name = "intrinsics");

// The normalized radius beyond which projection is invalid: metric_radius, or 1.7 where
// it is unset (<= 1e-4) as in the SDK. Meaningless for a pinhole.
double effective_metric_radius(const Intrinsics& intrinsics);

// The same camera imaged at width x height: focal lengths scale with the size, and the
// principal point moves as pixel centres do (they sit at integers, so the new pixel i
// covers old pixels [i s - 0.5, (i + 1) s - 0.5) for a scale 1 / s): cx' = (cx + 0.5) *
// width / intrinsics.width - 0.5 (same for y). Normalized distortion terms stay. Throws
// vkloco::Error when the size is not positive.
Intrinsics resized(const Intrinsics& intrinsics, int width, int height);

// The intrinsics of pyramid level `level` (0 = full resolution): resized() to an image
// halved per level. Throws vkloco::Error when the image size is not divisible by 2^level
// or level < 0.
Intrinsics intrinsics_at_level(const Intrinsics& intrinsics, int level);

}  // namespace vkloco::camera
