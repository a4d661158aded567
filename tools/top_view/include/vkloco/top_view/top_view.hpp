#pragma once
// A map seen from above (the paper's Fig. 1, bottom): keyframes as dots, the camera's
// trajectory as a line, a reference trajectory in another colour, a scale bar and a legend,
// drawn with OpenCV; for an enriched map also its dense cloud (grey, darker higher up),
// machine outlines and waypoints with their tolerance circles. `vkloco slam`, `vkloco map
// show` and the mission report draw with it.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "vkloco/io/image.hpp"
#include "vkloco/mesh/mesh.hpp"

namespace vkloco::top_view {

// A closed outline on the floor, e.g. a machine's footprint, with its name beside it.
struct TopViewOutline {
  std::string label;
  std::vector<Eigen::Vector3d> polygon_w;
};

// A target position with the radius it must be reached within.
struct TopViewWaypoint {
  std::string label;
  Eigen::Vector3d position_w = Eigen::Vector3d::Zero();
  double tolerance_m = 0.0;
};

struct TopViewScene {
  std::string title;                             // top-left line, e.g. the sequence and mode
  std::vector<Eigen::Vector3d> trajectory_w;     // camera positions in time order (a line)
  std::string trajectory_label = "trajectory";
  std::vector<Eigen::Vector3d> keyframes_w;      // keyframe positions (dots)
  std::vector<Eigen::Vector3d> temporary_keyframes_w;  // a second layer of dots (map-localize)
  std::vector<Eigen::Vector3d> reference_w;      // e.g. ground truth aligned onto the map
  std::string reference_label = "ground truth";
  std::vector<Eigen::Vector3f> cloud_w;           // drawn beneath everything, one pixel each
  std::vector<TopViewOutline> outlines;
  std::string outlines_label = "machines";
  std::vector<TopViewWaypoint> waypoints;         // in order, joined by a thin line
};

struct TopViewOptions {
  int width_px = 800;
  int height_px = 800;
  // The map's up direction. The view looks down along it and shows the plane orthogonal to
  // it; unset: -y of the map (the first camera's, whose y points down), which shows its
  // x-z plane, x to the right and z up the image.
  std::optional<Eigen::Vector3d> up_w;
};

// The drawing as an RGB image. Everything is scaled to fit with a margin, the same scale on
// both axes; an empty scene gives a blank image with its title and legend. Throws
// vkloco::Error for a size below 64 x 64 pixels or an up direction of zero length.
io::ColorImage draw_top_view(const TopViewScene& scene, const TopViewOptions& options = {});

// A model's outline seen from above (its frame's z up): the convex hull of its vertices in
// the model's x-y plane, at z = 0, counter-clockwise; empty for a model without vertices.
std::vector<Eigen::Vector3d> model_footprint(const mesh::Model& model);

// The scale bar's length: the largest 1, 2 or 5 times a power of ten that is at most
// `max_length_m` (e.g. 0.37 -> 0.2); `max_length_m` must be > 0.
double scale_bar_length_m(double max_length_m);

}  // namespace vkloco::top_view
