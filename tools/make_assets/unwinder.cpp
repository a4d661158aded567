#include "mesh_builder.hpp"
#include "models.hpp"

namespace vkloco::assets {

namespace {

// The slot: 50 cm between the inner faces of the side frames (issue 3), 5 cm of play on
// each side of the 40 cm bobbin.
constexpr float kSlotHalfWidth = 0.25f;
constexpr float kFrameThickness = 0.08f;
constexpr float kSlotBackX = -0.90f;   // the back portal
constexpr float kSlotFrontX = 0.50f;   // the open end the bobbin is rolled in from
constexpr float kPlateHeight = 0.35f;  // solid lower side plates
constexpr float kRailHeight = 0.90f;   // top rail, below the rims' top so the robot can push
constexpr float kPortalHeight = 1.80f;
constexpr float kPortalHalfWidth = 0.60f;

void add_side_frame(MeshBuilder& frame, float side) {
  const float y_in = side * kSlotHalfWidth;
  const float y_out = side * (kSlotHalfWidth + kFrameThickness);
  const auto between = [&](float x0, float x1, float z0, float z1) {
    frame.add_box_between({x0, std::min(y_in, y_out), z0}, {x1, std::max(y_in, y_out), z1});
  };
  between(kSlotBackX, kSlotFrontX, 0.0f, kPlateHeight);
  for (const float x : {kSlotBackX, -0.20f, kSlotFrontX - kFrameThickness}) {
    between(x, x + kFrameThickness, kPlateHeight, kRailHeight);
  }
  between(kSlotBackX, kSlotFrontX, kRailHeight - kFrameThickness, kRailHeight);
}

void add_portal(MeshBuilder& frame) {
  const float x0 = kSlotBackX - 0.10f;
  for (const float side : {-1.0f, 1.0f}) {
    const float y0 = side * kPortalHalfWidth;
    frame.add_box_between({x0, std::min(y0, y0 + side * 0.10f), 0.0f},
                          {kSlotBackX, std::max(y0, y0 + side * 0.10f), kPortalHeight});
  }
  frame.add_box_between({x0, -kPortalHalfWidth - 0.10f, kPortalHeight - 0.12f},
                        {kSlotBackX, kPortalHalfWidth + 0.10f, kPortalHeight});
  // The unwinding head that takes the bobbin's axle: a drive housing on the portal beam.
  frame.add_box_between({x0 - 0.25f, -0.20f, 1.20f}, {x0, 0.20f, kPortalHeight - 0.12f});
}

}  // namespace

mesh::Model make_unwinder() {
  MeshBuilder frame("frame", paint(0.92f, 0.72f, 0.08f));
  add_side_frame(frame, -1.0f);
  add_side_frame(frame, 1.0f);
  add_portal(frame);
  // A chock across the slot floor: a rim of radius 0.665 m touches it when the axle is at
  // x = 0 (the rim passes x = -0.351 m at the chock's height of 0.10 m).
  MeshBuilder chock("chock", paint(0.08f, 0.08f, 0.08f));
  chock.add_box_between({-0.50f, -kSlotHalfWidth, 0.0f}, {-0.352f, kSlotHalfWidth, 0.10f});
  MeshBuilder cabinet("control_cabinet", paint(0.62f, 0.64f, 0.66f));
  cabinet.add_box_between({-0.80f, 0.70f, 0.0f}, {-0.20f, 1.10f, 1.60f});
  cabinet.add_box_between({-0.60f, 0.60f, 1.10f}, {-0.40f, 0.70f, 1.40f});  // the operator panel
  return {{frame.build(), chock.build(), cabinet.build()}};
}

}  // namespace vkloco::assets
