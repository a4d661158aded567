#include "vkloco/render/normal_code.hpp"

#include <algorithm>
#include <cmath>

namespace vkloco::render {
namespace {

float sign_not_zero(float v) { return v >= 0.0f ? 1.0f : -1.0f; }

// GLSL's packSnorm2x16 for one component.
std::uint32_t snorm16(float v) {
  return std::uint32_t(std::uint16_t(std::int16_t(std::lround(std::clamp(v, -1.0f, 1.0f) * 32767.0f))));
}

}  // namespace

std::uint32_t encode_normal(const Eigen::Vector3f& n) {
  const float l1 = std::abs(n.x()) + std::abs(n.y()) + std::abs(n.z());
  float x = n.x() / l1, y = n.y() / l1;
  if (n.z() < 0.0f) {
    const float folded_x = (1.0f - std::abs(y)) * sign_not_zero(x);
    const float folded_y = (1.0f - std::abs(x)) * sign_not_zero(y);
    x = folded_x, y = folded_y;
  }
  const std::uint32_t code = snorm16(x) | (snorm16(y) << 16);
  return code == 0u ? 1u : code;
}

Eigen::Vector4f decode_normal(std::uint32_t code) {
  if (code == 0) return Eigen::Vector4f::Zero();
  const auto snorm = [](std::uint32_t bits) {
    return std::clamp(float(std::int16_t(std::uint16_t(bits))) / 32767.0f, -1.0f, 1.0f);
  };
  Eigen::Vector3f n(snorm(code & 0xffffu), snorm(code >> 16), 0.0f);
  n.z() = 1.0f - std::abs(n.x()) - std::abs(n.y());
  if (n.z() < 0.0f) {
    const float x = n.x(), y = n.y();
    n.x() = (1.0f - std::abs(y)) * sign_not_zero(x);
    n.y() = (1.0f - std::abs(x)) * sign_not_zero(y);
  }
  n.normalize();
  return {n.x(), n.y(), n.z(), 1.0f};
}

}  // namespace vkloco::render
