#pragma once
// Whether the tracker's own id render can stand in for a second render when the mask S is
// made at the objects' final poses (DESIGN.md, tracker step 7). The tracker draws every
// object at its predicted pose (track::Tracker::rendered_ids, rendered_pose) and ICP then
// moves it, usually by a pixel or two. If no point of an object's surface moved by more
// than e pixels in the image, its final silhouette lies within e of the drawn one, so the
// drawn ids dilated by margin + e (mask::object_mask, GpuObjectMask) cover the final
// silhouette with the full margin. RenderReuse bounds e from points of each surface
// projected through the real (distorted) camera model at both poses, and says whether to
// reuse the render, with which dilation, or to render again.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "vkloco/camera/camera_model.hpp"
#include "vkloco/camera/intrinsics.hpp"

namespace vkloco::mask {

// When the id render at the predicted poses may stand in for one at the final poses.
struct RenderReuseOptions {
  // The mask's margin around the silhouettes at the final poses, pixels. The render is
  // reused while the extra dilation it needs is at most this margin ("within the
  // dilation"): the reused mask is then at most twice as wide a ring as asked for, a few
  // thousand pixels of depth for a large object; a second render is cheaper than more.
  int margin_px = 8;
  // The depth range the id render was drawn in (TrackerOptions::sensor_min_m and
  // sensor_max_m): parts outside it are not in the ids.
  double near_m = 0.25;
  double far_m = 2.88;
  // The surface is cut into triangles no longer than this, whose corners are projected.
  // The bound adds an estimate for their insides that grows with their size squared
  // (render_reuse.cpp): with 4 cm, 0.05 px for a correction of 2 px at 0.6 m, 0.7 px for
  // the margin's 8 px at 0.4 m. The bobbin, 10260 points and 20444 triangles up to 11.5 cm
  // as the tracker draws it, becomes 16562 points and 33048 cells, projected in about
  // 1 ms per frame on this machine's CPU (2 cm: 105232 cells, 3 ms).
  double max_cell_m = 0.04;
};

// One object of the id render: its model (RenderReuse::add_model) and its poses.
struct ObjectMotion {
  std::uint32_t model = 0;
  std::optional<Eigen::Isometry3d> rendered_c_T_o;  // nullopt: not in the render
  Eigen::Isometry3d final_c_T_o = Eigen::Isometry3d::Identity();
};

// How far one object's surface moved in the image between its rendered and its final
// pose.
struct ObjectDisplacement {
  // Every part of the surface that the final pose shows in the image (within the range)
  // was drawn at the rendered pose: inside the image, within the range, never beyond the
  // metric radius. Otherwise the ids lack what the final silhouette gains, however
  // little the pose moved.
  bool drawn = false;
  // The largest image motion of those parts' cell corners between the two poses, pixels
  // (infinite when not drawn), and an estimate of how much more a point inside a cell
  // can move (render_reuse.cpp).
  double max_corner_px = 0.0;
  double interpolation_px = 0.0;
};

// Whether to reuse the tracker's id render for the mask, and what to dilate it by.
struct ReuseDecision {
  bool reuse = false;
  // What to dilate by: margin_px + extra_px on the reused ids, or margin_px on a second
  // render at the final poses.
  int dilation_px = 0;
  // The bound on every object's silhouette motion, whole pixels: 0 when no pose moved,
  // else ceil(largest max_corner_px + the slack of render_reuse.cpp).
  int extra_px = 0;
  std::vector<ObjectDisplacement> objects;  // in the order given to decide()
};

// Bounds how far each object's silhouette moved between the tracker's render and the
// final poses, and decides whether that render can make the mask.
class RenderReuse {
 public:
  // Set-up for the depth camera the id render was drawn through. Throws vkloco::Error for
  // invalid intrinsics, a negative margin, an empty range or a cell size that is not > 0.
  static RenderReuse create(const camera::Intrinsics& depth_camera, const RenderReuseOptions& options = {});

  // Tiles a model's surface (object frame, metres, three indices per triangle; the mesh
  // the render draws, or any surface that contains it) and returns its handle. Throws
  // vkloco::Error for an empty mesh or indices out of range.
  std::uint32_t add_model(std::span<const Eigen::Vector3f> positions_m, std::span<const std::uint32_t> triangle_indices);

  // How far the model's surface moved in the image between the two poses; with no
  // rendered pose, drawn is true only if the final pose shows nothing of it.
  ObjectDisplacement displacement(std::uint32_t model, const std::optional<Eigen::Isometry3d>& rendered_c_T_o,
                                  const Eigen::Isometry3d& final_c_T_o) const;

  // The decision for a whole id render: `objects` must list every object it holds, with
  // its final pose (an object hidden behind another is covered by the other's dilated
  // ids, which must then be as wide). Reuse when each object was drawn and
  // extra_px <= margin_px.
  ReuseDecision decide(std::span<const ObjectMotion> objects) const;

  // The options it was made with.
  const RenderReuseOptions& options() const { return options_; }

 private:
  struct Surface {
    std::vector<Eigen::Vector3d> points_o;
    std::vector<std::array<std::uint32_t, 3>> cells;
    double cell_m = 0.0;  // its longest cell side
  };
  RenderReuse(const camera::Intrinsics& depth_camera, const RenderReuseOptions& options);

  camera::CameraModel<double> camera_;
  RenderReuseOptions options_;
  std::vector<Surface> surfaces_;
};

}  // namespace vkloco::mask
