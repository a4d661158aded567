#include <cmath>
#include <numbers>

#include "mesh_builder.hpp"
#include "models.hpp"
#include "vkloco/error.hpp"

namespace vkloco::assets {

namespace {

// Overall: 1.33 m diameter, 0.40 m between the outer faces of the rims (paper, Sec. V).
constexpr float kRimOuterRadius = 0.665f;
constexpr float kRimDepth = 0.05f;        // radial
constexpr float kRimThickness = 0.04f;    // axial
constexpr float kOuterFaceY = 0.20f;
constexpr float kRimCentreY = kOuterFaceY - kRimThickness / 2.0f;
constexpr float kHubRadius = 0.09f;
constexpr float kHubThickness = 0.07f;
// Round bars thick enough (3 cm) to show in a 512 px wide-angle depth image at 2 m.
constexpr float kSpokeRadius = 0.015f;
constexpr float kAxleRadius = 0.03f;
constexpr float kAxleHalfLength = 0.23f;  // 3 cm beyond each rim's outer face
constexpr int kRimSegments = 48;

// Maps the local z axis of a revolved section onto the bobbin's rolling axis y.
Isometry3f on_axle(float y) {
  Isometry3f pose = Isometry3f::Identity();
  pose.linear() = Eigen::AngleAxisf(-std::numbers::pi_v<float> / 2.0f, Vector3f::UnitX()).toRotationMatrix();
  pose.translation() = Vector3f(0.0f, y, 0.0f);
  return pose;
}

}  // namespace

mesh::Model make_bobbin(const BobbinOptions& options) {
  if (options.spokes < 3 || options.spokes > 64) {
    throw Error("--spokes must be between 3 and 64, got " + std::to_string(options.spokes));
  }
  MeshBuilder rims("rims", paint(0.12f, 0.22f, 0.45f));
  MeshBuilder spokes("spokes", paint(0.7f, 0.7f, 0.72f));
  MeshBuilder hub("hub_and_axle", paint(0.25f, 0.25f, 0.27f));
  for (const float side : {-1.0f, 1.0f}) {
    const float y = side * kRimCentreY;
    rims.add_revolved(on_axle(y), {.inner_radius_m = kRimOuterRadius - kRimDepth,
                                   .outer_radius_m = kRimOuterRadius,
                                   .z_min_m = -kRimThickness / 2.0f,
                                   .z_max_m = kRimThickness / 2.0f,
                                   .segments = kRimSegments});
    hub.add_revolved(on_axle(y), {.outer_radius_m = kHubRadius,
                                  .z_min_m = -kHubThickness / 2.0f,
                                  .z_max_m = kHubThickness / 2.0f,
                                  .segments = 24});
    for (int k = 0; k < options.spokes; ++k) {
      // Spoke k points at angle 2 pi k / N from +x towards +z, the same on both rims.
      const float angle = 2.0f * std::numbers::pi_v<float> * static_cast<float>(k) /
                          static_cast<float>(options.spokes);
      const Vector3f direction(std::cos(angle), 0.0f, std::sin(angle));
      // From inside the hub to inside the rim, so the joints have no gaps.
      spokes.add_bar(Vector3f(0.0f, y, 0.0f) + 0.8f * kHubRadius * direction,
                     Vector3f(0.0f, y, 0.0f) + (kRimOuterRadius - 0.6f * kRimDepth) * direction,
                     kSpokeRadius, 8);
    }
  }
  hub.add_revolved(on_axle(0.0f), {.outer_radius_m = kAxleRadius,
                                   .z_min_m = -kAxleHalfLength,
                                   .z_max_m = kAxleHalfLength,
                                   .segments = 16});
  return {{rims.build(), spokes.build(), hub.build()}};
}

mesh::Material paint(float r, float g, float b) {
  mesh::Material material;
  material.base_color = {r, g, b, 1.0f};
  return material;
}

}  // namespace vkloco::assets
