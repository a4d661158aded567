#include "vkloco/top_view/top_view.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "vkloco/error.hpp"

namespace vkloco::top_view {
namespace {

// Colours in RGB order: the image is handed to io as RGB.
const cv::Scalar kBackground(255, 255, 255);
const cv::Scalar kGrid(232, 232, 232);
const cv::Scalar kText(40, 40, 40);
const cv::Scalar kTrajectory(20, 90, 200);
const cv::Scalar kKeyframe(230, 120, 0);
const cv::Scalar kTemporaryKeyframe(150, 60, 200);
const cv::Scalar kReference(30, 160, 60);
const cv::Scalar kOutline(200, 30, 30);
const cv::Scalar kWaypoint(210, 40, 160);

constexpr int kMarginPx = 48;
constexpr double kFontScale = 0.45;

// The plane orthogonal to `up`: e1 to the right of the image, e2 up it. For up = -y this is
// x and z, a view from above that is not mirrored (x, z, -y is right-handed).
struct Plane {
  Eigen::Vector3d e1;
  Eigen::Vector3d e2;
};

Plane plane_of(const Eigen::Vector3d& up_w) {
  const Eigen::Vector3d up = up_w.normalized();
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX() - up.x() * up;
  if (e1.norm() < 1e-6) e1 = Eigen::Vector3d::UnitZ() - up.z() * up;
  e1.normalize();
  return {e1, up.cross(e1)};
}

// The cloud as one pixel per point, grey from light at its lowest to dark 2.5 m higher,
// the highest point of a pixel winning: walls and machines stand out from the floor.
const cv::Scalar kCloudLow(205, 205, 205);

template <typename ToPx>
void draw_cloud(cv::Mat& image, const std::vector<Eigen::Vector3f>& cloud_w, const Eigen::Vector3d& up_w, const ToPx& to_px) {
  if (cloud_w.empty()) return;
  const Eigen::Vector3f up = up_w.normalized().cast<float>();
  float lowest = std::numeric_limits<float>::infinity();
  for (const Eigen::Vector3f& p : cloud_w) lowest = std::min(lowest, p.dot(up));
  cv::Mat height(image.size(), CV_32FC1, cv::Scalar(-1.0f));
  for (const Eigen::Vector3f& p : cloud_w) {
    const cv::Point px = to_px(p.cast<double>());
    if (px.x < 0 || px.y < 0 || px.x >= image.cols || px.y >= image.rows) continue;
    float& h = height.at<float>(px);
    h = std::max(h, std::min(2.5f, p.dot(up) - lowest));
  }
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const float h = height.at<float>(v, u);
      if (h < 0.0f) continue;
      const auto grey = static_cast<std::uint8_t>(205.0f - 45.0f * h);
      image.at<cv::Vec3b>(v, u) = cv::Vec3b(grey, grey, grey);
    }
  }
}

}  // namespace

std::vector<Eigen::Vector3d> model_footprint(const mesh::Model& model) {
  std::vector<cv::Point2f> xy;
  for (const mesh::Mesh& m : model.meshes) {
    for (const Eigen::Vector3f& p : m.positions) xy.emplace_back(p.x(), p.y());
  }
  if (xy.empty()) return {};
  std::vector<cv::Point2f> hull;
  cv::convexHull(xy, hull, /*clockwise=*/false);
  std::vector<Eigen::Vector3d> out;
  for (const cv::Point2f& p : hull) out.emplace_back(p.x, p.y, 0.0);
  return out;
}

double scale_bar_length_m(double max_length_m) {
  const double decade = std::pow(10.0, std::floor(std::log10(max_length_m)));
  for (const double step : {5.0, 2.0, 1.0}) {
    if (step * decade <= max_length_m * (1.0 + 1e-9)) return step * decade;
  }
  return decade;
}

io::ColorImage draw_top_view(const TopViewScene& scene, const TopViewOptions& options) {
  if (options.width_px < 64 || options.height_px < 64) {
    throw Error("top view: the image must be at least 64x64 pixels, got " + std::to_string(options.width_px) + "x" +
                std::to_string(options.height_px));
  }
  const Eigen::Vector3d up = options.up_w.value_or(-Eigen::Vector3d::UnitY());
  if (!(up.norm() > 1e-9)) throw Error("top view: the up direction must not be zero");
  const Plane plane = plane_of(up);
  const auto to_plane = [&](const Eigen::Vector3d& p) { return Eigen::Vector2d(p.dot(plane.e1), p.dot(plane.e2)); };

  // The extent of everything drawn, at least 1 m across so that a still camera is no blur.
  Eigen::Vector2d low = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d high = -low;
  for (const auto* layer : {&scene.trajectory_w, &scene.keyframes_w, &scene.temporary_keyframes_w, &scene.reference_w}) {
    for (const Eigen::Vector3d& p : *layer) {
      low = low.cwiseMin(to_plane(p));
      high = high.cwiseMax(to_plane(p));
    }
  }
  const auto extend = [&](const Eigen::Vector3d& p) {
    low = low.cwiseMin(to_plane(p));
    high = high.cwiseMax(to_plane(p));
  };
  for (const Eigen::Vector3f& p : scene.cloud_w) extend(p.cast<double>());
  for (const TopViewOutline& o : scene.outlines) {
    for (const Eigen::Vector3d& p : o.polygon_w) extend(p);
  }
  for (const TopViewWaypoint& w : scene.waypoints) extend(w.position_w);
  if (!std::isfinite(low.x())) low = high = Eigen::Vector2d::Zero();
  const Eigen::Vector2d centre = 0.5 * (low + high);
  const Eigen::Vector2d extent = (high - low).cwiseMax(Eigen::Vector2d::Constant(1.0));
  const double usable_w = options.width_px - 2 * kMarginPx;
  const double usable_h = options.height_px - 2 * kMarginPx - 24;  // room for the title
  const double px_per_m = std::min(usable_w / extent.x(), usable_h / extent.y());
  const auto to_px = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d q = to_plane(p) - centre;
    return cv::Point(int(std::lround(0.5 * options.width_px + px_per_m * q.x())),
                     int(std::lround(0.5 * options.height_px + 12 - px_per_m * q.y())));
  };

  cv::Mat image(options.height_px, options.width_px, CV_8UC3, kBackground);
  // A grid at the scale bar's spacing.
  const double bar_m = scale_bar_length_m(0.25 * usable_w / px_per_m);
  {
    const double x0 = std::floor((centre.x() - 0.5 * options.width_px / px_per_m) / bar_m) * bar_m;
    const double y0 = std::floor((centre.y() - 0.5 * options.height_px / px_per_m) / bar_m) * bar_m;
    for (double x = x0; (x - centre.x()) * px_per_m < 0.5 * options.width_px; x += bar_m) {
      const int u = int(std::lround(0.5 * options.width_px + px_per_m * (x - centre.x())));
      cv::line(image, {u, 0}, {u, options.height_px - 1}, kGrid, 1);
    }
    for (double y = y0; (y - centre.y()) * px_per_m < 0.5 * options.height_px + 12; y += bar_m) {
      const int v = int(std::lround(0.5 * options.height_px + 12 - px_per_m * (y - centre.y())));
      cv::line(image, {0, v}, {options.width_px - 1, v}, kGrid, 1);
    }
  }
  const auto polyline = [&](const std::vector<Eigen::Vector3d>& points, const cv::Scalar& colour) {
    std::vector<cv::Point> px;
    px.reserve(points.size());
    for (const Eigen::Vector3d& p : points) px.push_back(to_px(p));
    if (px.size() >= 2) cv::polylines(image, px, false, colour, 2, cv::LINE_AA);
    if (px.size() == 1) cv::circle(image, px.front(), 2, colour, cv::FILLED, cv::LINE_AA);
  };
  draw_cloud(image, scene.cloud_w, up, to_px);
  polyline(scene.reference_w, kReference);
  polyline(scene.trajectory_w, kTrajectory);
  for (const Eigen::Vector3d& p : scene.keyframes_w) cv::circle(image, to_px(p), 4, kKeyframe, cv::FILLED, cv::LINE_AA);
  for (const Eigen::Vector3d& p : scene.temporary_keyframes_w) {
    cv::circle(image, to_px(p), 4, kTemporaryKeyframe, cv::FILLED, cv::LINE_AA);
  }
  if (!scene.trajectory_w.empty()) {
    cv::drawMarker(image, to_px(scene.trajectory_w.front()), kText, cv::MARKER_SQUARE, 10, 1);
  }
  for (const TopViewOutline& o : scene.outlines) {
    std::vector<cv::Point> px;
    for (const Eigen::Vector3d& p : o.polygon_w) px.push_back(to_px(p));
    if (px.empty()) continue;
    cv::polylines(image, px, true, kOutline, 2, cv::LINE_AA);
    const cv::Point top_left = *std::min_element(px.begin(), px.end(), [](const cv::Point& a, const cv::Point& b) {
      return a.y != b.y ? a.y < b.y : a.x < b.x;
    });
    cv::putText(image, o.label, top_left + cv::Point(0, -6), cv::FONT_HERSHEY_SIMPLEX, kFontScale, kOutline, 1,
                cv::LINE_AA);
  }
  std::vector<cv::Point> waypoint_px;
  for (const TopViewWaypoint& w : scene.waypoints) waypoint_px.push_back(to_px(w.position_w));
  if (waypoint_px.size() >= 2) cv::polylines(image, waypoint_px, false, kWaypoint, 1, cv::LINE_AA);
  for (std::size_t i = 0; i < scene.waypoints.size(); ++i) {
    const TopViewWaypoint& w = scene.waypoints[i];
    cv::drawMarker(image, waypoint_px[i], kWaypoint, cv::MARKER_CROSS, 10, 2);
    cv::circle(image, waypoint_px[i], std::max(2, int(std::lround(w.tolerance_m * px_per_m))), kWaypoint, 1, cv::LINE_AA);
    cv::putText(image, w.label, waypoint_px[i] + cv::Point(8, -8), cv::FONT_HERSHEY_SIMPLEX, kFontScale, kWaypoint, 1,
                cv::LINE_AA);
  }

  cv::putText(image, scene.title, {10, 20}, cv::FONT_HERSHEY_SIMPLEX, kFontScale, kText, 1, cv::LINE_AA);
  // Legend, bottom left.
  int legend_y = options.height_px - 14;
  const auto legend = [&](const std::string& label, const cv::Scalar& colour, bool dot) {
    if (dot) {
      cv::circle(image, {18, legend_y - 4}, 4, colour, cv::FILLED, cv::LINE_AA);
    } else {
      cv::line(image, {10, legend_y - 4}, {26, legend_y - 4}, colour, 2, cv::LINE_AA);
    }
    cv::putText(image, label, {32, legend_y}, cv::FONT_HERSHEY_SIMPLEX, kFontScale, kText, 1, cv::LINE_AA);
    legend_y -= 18;
  };
  if (!scene.reference_w.empty()) legend(scene.reference_label, kReference, false);
  if (!scene.temporary_keyframes_w.empty()) {
    legend("temporary keyframes (" + std::to_string(scene.temporary_keyframes_w.size()) + ")", kTemporaryKeyframe, true);
  }
  if (!scene.waypoints.empty()) {
    legend("waypoints (" + std::to_string(scene.waypoints.size()) + ", circles: tolerance)", kWaypoint, false);
  }
  if (!scene.outlines.empty()) legend(scene.outlines_label + " (" + std::to_string(scene.outlines.size()) + ")", kOutline, false);
  if (!scene.cloud_w.empty()) legend("dense cloud (" + std::to_string(scene.cloud_w.size()) + " points)", kCloudLow, true);
  if (!scene.keyframes_w.empty()) legend("keyframes (" + std::to_string(scene.keyframes_w.size()) + ")", kKeyframe, true);
  if (!scene.trajectory_w.empty()) {
    legend(scene.trajectory_label + " (" + std::to_string(scene.trajectory_w.size()) + " poses, square: start)",
           kTrajectory, false);
  }
  // Scale bar, bottom right.
  const int bar_px = int(std::lround(bar_m * px_per_m));
  const int right = options.width_px - 16;
  const int bottom = options.height_px - 18;
  cv::line(image, {right - bar_px, bottom}, {right, bottom}, kText, 2);
  cv::line(image, {right - bar_px, bottom - 5}, {right - bar_px, bottom + 5}, kText, 1);
  cv::line(image, {right, bottom - 5}, {right, bottom + 5}, kText, 1);
  char label[32];
  if (bar_m >= 1.0) {
    std::snprintf(label, sizeof label, "%.0f m", bar_m);
  } else if (bar_m >= 0.01) {
    std::snprintf(label, sizeof label, "%.0f cm", 100.0 * bar_m);
  } else {
    std::snprintf(label, sizeof label, "%.0f mm", 1000.0 * bar_m);
  }
  int baseline = 0;
  const cv::Size text = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, kFontScale, 1, &baseline);
  cv::putText(image, label, {right - bar_px / 2 - text.width / 2, bottom - 8}, cv::FONT_HERSHEY_SIMPLEX, kFontScale,
              kText, 1, cv::LINE_AA);

  io::ColorImage out{.width = options.width_px, .height = options.height_px, .channels = 3, .pixels = {}};
  out.pixels.assign(image.data, image.data + image.total() * image.elemSize());
  return out;
}

}  // namespace vkloco::top_view
