#include "vkloco/camera/intrinsics.hpp"

#include <cmath>
#include <string>

#include "vkloco/number_text.hpp"
#include "vkloco/error.hpp"

namespace vkloco::camera {
namespace {

[[noreturn]] void fail(std::string_view name, std::string_view field, std::string_view expected,
                       const std::string& got) {
  throw Error(std::string(name) + "." + std::string(field) + " must be " +
              std::string(expected) + ", got " + got);
}

void check_finite(double value, std::string_view name, std::string_view field) {
  if (!std::isfinite(value)) fail(name, field, "finite", number_text(value));
}

void check_positive(double value, std::string_view name, std::string_view field) {
  check_finite(value, name, field);
  if (value <= 0.0) fail(name, field, "> 0", number_text(value));
}

void check_positive(int value, std::string_view name, std::string_view field) {
  if (value <= 0) fail(name, field, "> 0", std::to_string(value));
}

// Field names follow calibration.json ("k[3]", "p[0]" is p1, "cod[1]" is cody), so an
// error in a file points at the text the user has to change.
void check_distortion_finite(const Intrinsics& intrinsics, std::string_view name) {
  for (std::size_t i = 0; i < intrinsics.k.size(); ++i)
    check_finite(intrinsics.k[i], name, "k[" + std::to_string(i) + "]");
  check_finite(intrinsics.p1, name, "p[0]");
  check_finite(intrinsics.p2, name, "p[1]");
  check_finite(intrinsics.codx, name, "cod[0]");
  check_finite(intrinsics.cody, name, "cod[1]");
  check_finite(intrinsics.metric_radius, name, "metric_radius");
  if (intrinsics.metric_radius < 0.0)
    fail(name, "metric_radius", ">= 0", number_text(intrinsics.metric_radius));
}

// A pinhole with distortion terms would silently ignore them; that is a mistake in the
// calibration, not something to guess around.
void check_pinhole_has_no_distortion(const Intrinsics& intrinsics, std::string_view name) {
  const auto check_zero = [&](double value, const std::string& field) {
    if (value != 0.0) fail(name, field, "0 for a pinhole camera", number_text(value));
  };
  for (std::size_t i = 0; i < intrinsics.k.size(); ++i)
    check_zero(intrinsics.k[i], "k[" + std::to_string(i) + "]");
  check_zero(intrinsics.p1, "p[0]");
  check_zero(intrinsics.p2, "p[1]");
  check_zero(intrinsics.codx, "cod[0]");
  check_zero(intrinsics.cody, "cod[1]");
  check_zero(intrinsics.metric_radius, "metric_radius");
}

}  // namespace

std::string_view to_string(LensModel model) {
  return model == LensModel::pinhole ? "pinhole" : "brown_conrady";
}

LensModel parse_lens_model(std::string_view name) {
  if (name == "pinhole") return LensModel::pinhole;
  if (name == "brown_conrady") return LensModel::brown_conrady;
  throw Error("unknown camera model \"" + std::string(name) +
              "\", expected one of: pinhole, brown_conrady");
}

void validate(const Intrinsics& intrinsics, std::string_view name) {
  check_positive(intrinsics.width, name, "width");
  check_positive(intrinsics.height, name, "height");
  check_positive(intrinsics.fx, name, "fx");
  check_positive(intrinsics.fy, name, "fy");
  check_finite(intrinsics.cx, name, "cx");
  check_finite(intrinsics.cy, name, "cy");
  check_distortion_finite(intrinsics, name);
  if (intrinsics.model == LensModel::pinhole) check_pinhole_has_no_distortion(intrinsics, name);
}

double effective_metric_radius(const Intrinsics& intrinsics) {
  return intrinsics.metric_radius <= kUnsetMetricRadiusLimit ? kDefaultMetricRadius
                                                             : intrinsics.metric_radius;
}

Intrinsics resized(const Intrinsics& intrinsics, int width, int height) {
  if (width <= 0 || height <= 0) {
    throw Error("a camera can only be resized to a positive size, got " + std::to_string(width) + "x" +
                std::to_string(height));
  }
  const double scale_x = double(width) / intrinsics.width, scale_y = double(height) / intrinsics.height;
  Intrinsics result = intrinsics;
  result.width = width;
  result.height = height;
  result.fx = intrinsics.fx * scale_x;
  result.fy = intrinsics.fy * scale_y;
  result.cx = (intrinsics.cx + 0.5) * scale_x - 0.5;
  result.cy = (intrinsics.cy + 0.5) * scale_y - 0.5;
  return result;
}

Intrinsics intrinsics_at_level(const Intrinsics& intrinsics, int level) {
  if (level < 0 || level > 30)
    throw Error("pyramid level must be in [0, 30], got " + std::to_string(level));
  const int factor = 1 << level;
  if (intrinsics.width % factor != 0 || intrinsics.height % factor != 0)
    throw Error("a " + std::to_string(intrinsics.width) + "x" +
                std::to_string(intrinsics.height) + " image cannot be halved " +
                std::to_string(level) + " times: width and height must be divisible by " +
                std::to_string(factor));
  return resized(intrinsics, intrinsics.width >> level, intrinsics.height >> level);
}

}  // namespace vkloco::camera
