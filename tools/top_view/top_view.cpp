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

}  // namespace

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
  polyline(scene.reference_w, kReference);
  polyline(scene.trajectory_w, kTrajectory);
  for (const Eigen::Vector3d& p : scene.keyframes_w) cv::circle(image, to_px(p), 4, kKeyframe, cv::FILLED, cv::LINE_AA);
  for (const Eigen::Vector3d& p : scene.temporary_keyframes_w) {
    cv::circle(image, to_px(p), 4, kTemporaryKeyframe, cv::FILLED, cv::LINE_AA);
  }
  if (!scene.trajectory_w.empty()) {
    cv::drawMarker(image, to_px(scene.trajectory_w.front()), kText, cv::MARKER_SQUARE, 10, 1);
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
  legend("keyframes (" + std::to_string(scene.keyframes_w.size()) + ")", kKeyframe, true);
  legend("trajectory (" + std::to_string(scene.trajectory_w.size()) + " poses, square: start)", kTrajectory, false);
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
