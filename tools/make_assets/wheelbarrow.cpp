#include "mesh_builder.hpp"
#include "models.hpp"

namespace vkloco::assets {

namespace {

// Overall 170 x 68 x 66 cm (paper, Sec. V): x in [-0.85, 0.85], y in [-0.34, 0.34],
// z in [0, 0.66].
constexpr float kWheelRadius = 0.20f;
constexpr float kWheelX = 0.85f - kWheelRadius;
constexpr float kTrayTopZ = 0.66f;
constexpr float kTrayBottomZ = 0.43f;
constexpr float kWallThickness = 0.015f;
constexpr float kTubeRadius = 0.02f;

// A tray wall between the bottom edge (b0, b1) and the top edge (t0, t1), thickened
// horizontally towards the tray's inside so that the rim stays at kTrayTopZ.
void add_wall(MeshBuilder& tray, const Vector3f& b0, const Vector3f& b1, const Vector3f& t0, const Vector3f& t1) {
  const auto inward = [](const Vector3f& p) {
    Vector3f towards_centre(0.05f - p.x(), -p.y(), 0.0f);
    return Vector3f(p + kWallThickness * towards_centre.normalized());
  };
  tray.add_hexahedron({b0, b1, inward(b0), inward(b1), t0, t1, inward(t0), inward(t1)});
}

void add_tray(MeshBuilder& tray) {
  // Bottom 0.50 x 0.40 m, top 1.00 x 0.68 m: a trough that flares out.
  const Vector3f b[4] = {{-0.20f, -0.20f, kTrayBottomZ}, {0.30f, -0.20f, kTrayBottomZ},
                         {0.30f, 0.20f, kTrayBottomZ}, {-0.20f, 0.20f, kTrayBottomZ}};
  const Vector3f t[4] = {{-0.45f, -0.34f, kTrayTopZ}, {0.55f, -0.34f, kTrayTopZ},
                         {0.55f, 0.34f, kTrayTopZ}, {-0.45f, 0.34f, kTrayTopZ}};
  for (int i = 0; i < 4; ++i) add_wall(tray, b[i], b[(i + 1) % 4], t[i], t[(i + 1) % 4]);
  tray.add_box_between({-0.20f, -0.20f, kTrayBottomZ - kWallThickness}, {0.30f, 0.20f, kTrayBottomZ});
}

void add_frame(MeshBuilder& frame) {
  for (const float side : {-1.0f, 1.0f}) {
    const Vector3f grip_end(-0.85f, side * 0.28f, 0.56f);
    const Vector3f grip_start(-0.65f, side * 0.28f, 0.56f);
    const Vector3f fork(kWheelX, side * 0.07f, kWheelRadius);
    frame.add_bar(grip_end, grip_start, kTubeRadius, 8);  // horizontal grips
    frame.add_bar(grip_start, fork, kTubeRadius, 8);
    // Legs from the frame down to the floor, behind the tray's centre.
    const float t = (-0.30f - grip_start.x()) / (fork.x() - grip_start.x());
    const Vector3f on_frame = grip_start + t * (fork - grip_start);
    frame.add_bar(Vector3f(-0.35f, side * 0.24f, kTubeRadius), on_frame, kTubeRadius, 8);
    frame.add_box_between({-0.40f, side * 0.24f - 0.03f, 0.0f}, {-0.30f, side * 0.24f + 0.03f, 0.02f});
  }
}

}  // namespace

mesh::Model make_wheelbarrow() {
  MeshBuilder tray("tray", paint(0.10f, 0.45f, 0.20f));
  add_tray(tray);
  MeshBuilder frame("frame", paint(0.15f, 0.15f, 0.15f));
  add_frame(frame);
  // The wheel (tyre and hub) turns about y.
  Isometry3f on_axle = Isometry3f::Identity();
  on_axle.linear() = Eigen::AngleAxisf(-1.5707963f, Vector3f::UnitX()).toRotationMatrix();
  on_axle.translation() = Vector3f(kWheelX, 0.0f, kWheelRadius);
  MeshBuilder wheel("wheel", paint(0.05f, 0.05f, 0.05f));
  wheel.add_revolved(on_axle, {.inner_radius_m = 0.10f, .outer_radius_m = kWheelRadius,
                               .z_min_m = -0.04f, .z_max_m = 0.04f, .segments = 32});
  wheel.add_revolved(on_axle, {.outer_radius_m = 0.10f, .z_min_m = -0.025f, .z_max_m = 0.025f, .segments = 16});
  wheel.add_revolved(on_axle, {.outer_radius_m = 0.015f, .z_min_m = -0.08f, .z_max_m = 0.08f, .segments = 8});
  return {{tray.build(), frame.build(), wheel.build()}};
}

}  // namespace vkloco::assets
