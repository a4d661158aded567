#include <numbers>

#include "mesh_builder.hpp"
#include "models.hpp"
#include "textures.hpp"

namespace vkloco::assets {

namespace {

constexpr float kLength = 8.0f;
constexpr float kInnerRadius = 2.0f;  // 2 m headroom on the centre line, 4 m of floor
constexpr float kSkin = 0.05f;
constexpr float kRibDepth = 0.12f;
constexpr float kRibThickness = 0.06f;
constexpr float kRibSpacing = 1.0f;
constexpr int kShellSegments = 32;  // over the half turn

// Revolved sections about the fuselage's axis x, the half above the floor (local angle 0
// at +y, pi at -y, through +z).
Isometry3f on_fuselage_axis(float x) {
  Isometry3f pose = Isometry3f::Identity();
  // local z -> +x, local x -> +y, local y -> +z
  pose.linear() << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  pose.translation() = Vector3f(x, 0.0f, 0.0f);
  return pose;
}

RevolvedSection half_ring(float inner, float outer, float z0, float z1, int segments) {
  return {.inner_radius_m = inner, .outer_radius_m = outer, .z_min_m = z0, .z_max_m = z1,
          .angle_begin_rad = 0.0f, .angle_end_rad = std::numbers::pi_v<float>, .segments = segments};
}

}  // namespace

mesh::Model make_fuselage() {
  MeshBuilder shell("shell", paint(0.78f, 0.80f, 0.82f));
  shell.add_revolved(on_fuselage_axis(0.0f), half_ring(kInnerRadius, kInnerRadius + kSkin, 0.0f, kLength, kShellSegments));
  // The far end is closed by a bulkhead; the near end (x = 0) stays open.
  shell.add_revolved(on_fuselage_axis(kLength), half_ring(0.0f, kInnerRadius + kSkin, 0.0f, kSkin, kShellSegments));
  MeshBuilder ribs("ribs", paint(0.45f, 0.50f, 0.58f));
  // The entrance frame, then ribs every metre.
  ribs.add_revolved(on_fuselage_axis(0.0f), half_ring(kInnerRadius - 1.5f * kRibDepth, kInnerRadius, 0.0f, 0.10f, kShellSegments));
  for (float x = kRibSpacing; x < kLength - 0.5f * kRibSpacing; x += kRibSpacing) {
    ribs.add_revolved(on_fuselage_axis(x - kRibThickness / 2.0f),
                      half_ring(kInnerRadius - kRibDepth, kInnerRadius, 0.0f, kRibThickness, kShellSegments));
  }
  // A textured floor, so that the SLAM finds features inside.
  mesh::Material floor_material = paint(1.0f, 1.0f, 1.0f);
  floor_material.texture = blob_texture(256, 120, 7);
  MeshBuilder floor("floor", floor_material);
  floor.set_uv_tile_m(1.0f);
  floor.add_box_between({0.0f, -kInnerRadius, -0.04f}, {kLength, kInnerRadius, 0.0f});
  return {{shell.build(), ribs.build(), floor.build()}};
}

}  // namespace vkloco::assets
