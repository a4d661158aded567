#include "features.hpp"

#include "bit_count.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "vkloco/error.hpp"

namespace vkloco::slam {
namespace {

// The image is cut into cells of this size, and each gets its share of the features.
constexpr int kDetectionCellPx = 40;
// FAST thresholds: the usual one, and a lower one for cells of little texture.
constexpr int kFastThreshold = 20;
constexpr int kLowFastThreshold = 7;

cv::Ptr<cv::ORB> make_orb(int features, int fast_threshold) {
  return cv::ORB::create(features, static_cast<float>(kOrbScaleFactor), kOrbLevels,
                         /*edgeThreshold=*/19, /*firstLevel=*/0, /*WTA_K=*/2,
                         cv::ORB::HARRIS_SCORE, /*patchSize=*/31, fast_threshold);
}

// Keeps at most `target` keypoints, the strongest of each grid cell first, so that every
// textured region contributes: cells are visited round-robin, best response first.
std::vector<cv::KeyPoint> spread(std::vector<cv::KeyPoint> keypoints, int width, int height,
                                 std::size_t target) {
  if (keypoints.size() <= target) return keypoints;
  const int cells_x = (width + kDetectionCellPx - 1) / kDetectionCellPx;
  const int cells_y = (height + kDetectionCellPx - 1) / kDetectionCellPx;
  std::vector<std::vector<cv::KeyPoint>> cells(static_cast<std::size_t>(cells_x * cells_y));
  for (const cv::KeyPoint& k : keypoints) {
    const int cx = std::clamp(static_cast<int>(k.pt.x) / kDetectionCellPx, 0, cells_x - 1);
    const int cy = std::clamp(static_cast<int>(k.pt.y) / kDetectionCellPx, 0, cells_y - 1);
    cells[static_cast<std::size_t>(cy * cells_x + cx)].push_back(k);
  }
  for (auto& cell : cells) {
    std::stable_sort(cell.begin(), cell.end(), [](const cv::KeyPoint& a, const cv::KeyPoint& b) {
      return a.response > b.response;
    });
  }
  std::vector<cv::KeyPoint> kept;
  kept.reserve(target);
  for (std::size_t rank = 0; kept.size() < target; ++rank) {
    bool any = false;
    for (const auto& cell : cells) {
      if (rank >= cell.size()) continue;
      any = true;
      kept.push_back(cell[rank]);
      if (kept.size() == target) break;
    }
    if (!any) break;
  }
  return kept;
}

float depth_at(const cv::Mat& depth_m, const cv::Point2f& pt, double min_m, double max_m) {
  const int u = static_cast<int>(std::lround(pt.x));
  const int v = static_cast<int>(std::lround(pt.y));
  if (u < 0 || v < 0 || u >= depth_m.cols || v >= depth_m.rows) return 0.0f;
  const float z = depth_m.at<float>(v, u);
  if (!std::isfinite(z) || z < min_m || z > max_m) return 0.0f;
  return z;
}

// z in the grey image's camera of the point seen along `ray` (x/z, y/z, 1), from depth
// taken after the camera moved by depth_T_gray: the point is found by the fixed point
// z -> depth at the pixel of depth_T_gray * (ray z), which one step past the rotation-only
// start reaches to well under a millimetre for the millimetres a camera moves in 20 ms.
float depth_moved(const camera::CameraModel<double>& model, const cv::Mat& depth_m, const Eigen::Vector3d& ray,
                  const Eigen::Isometry3d& depth_T_gray, double min_m, double max_m) {
  const Eigen::Vector3d turned = depth_T_gray.linear() * ray;
  if (!(turned.z() > 0.0)) return 0.0f;
  const auto start_px = model.project(turned);
  if (!start_px) return 0.0f;
  double z = depth_at(depth_m, cv::Point2f(float(start_px->x()), float(start_px->y())), 0.0, 1e9);
  if (z <= 0.0) return 0.0f;
  // The depth at the pixel is z of the point at the depth's instant: turned.z() z + t.z().
  z = (z - depth_T_gray.translation().z()) / turned.z();
  const auto px = model.project(turned * z + depth_T_gray.translation());
  if (!px) return 0.0f;
  const double observed = depth_at(depth_m, cv::Point2f(float(px->x()), float(px->y())), 0.0, 1e9);
  if (observed <= 0.0) return 0.0f;
  z = (observed - depth_T_gray.translation().z()) / turned.z();
  return z >= min_m && z <= max_m ? float(z) : 0.0f;
}

}  // namespace

FeatureExtractor::FeatureExtractor(const camera::Intrinsics& camera, const FeatureOptions& options)
    : model_(camera),
      options_(options),
      // Detect more than needed, then spread: ORB's own limit keeps the strongest only.
      orb_(make_orb(options.max_features * 2, kFastThreshold)),
      orb_low_threshold_(make_orb(options.max_features * 2, kLowFastThreshold)) {
  if (options.max_features < 50) {
    throw Error("SLAM: orb_features must be at least 50, got " +
                std::to_string(options.max_features));
  }
}

std::vector<Feature> FeatureExtractor::extract(const cv::Mat& gray, const cv::Mat& depth_m,
                                               const Eigen::Isometry3d& depth_T_gray) const {
  const bool moved = depth_T_gray.matrix() != Eigen::Matrix4d::Identity();
  std::vector<cv::KeyPoint> keypoints;
  orb_->detect(gray, keypoints);
  // A dull image (a white wall, a dark room) still needs its features: fall back to the
  // low threshold for the whole image rather than track nothing.
  if (keypoints.size() < static_cast<std::size_t>(options_.max_features)) {
    orb_low_threshold_->detect(gray, keypoints);
  }
  keypoints = spread(std::move(keypoints), gray.cols, gray.rows,
                     static_cast<std::size_t>(options_.max_features));
  cv::Mat descriptors;
  orb_->compute(gray, keypoints, descriptors);

  std::vector<Feature> features;
  features.reserve(keypoints.size());
  for (std::size_t i = 0; i < keypoints.size(); ++i) {
    const cv::KeyPoint& k = keypoints[i];
    const auto ray = model_.unproject(Eigen::Vector2d(k.pt.x, k.pt.y));
    if (!ray) continue;
    Feature f;
    f.uv_px = Eigen::Vector2f(k.pt.x, k.pt.y);
    f.xy = ray->cast<float>();
    f.depth_m = moved ? depth_moved(model_, depth_m, Eigen::Vector3d(ray->x(), ray->y(), 1.0), depth_T_gray,
                                    options_.min_depth_m, options_.max_depth_m)
                      : depth_at(depth_m, k.pt, options_.min_depth_m, options_.max_depth_m);
    f.octave = k.octave;
    f.angle_deg = k.angle;
    std::memcpy(f.descriptor.data(), descriptors.ptr<std::uint8_t>(static_cast<int>(i)),
                f.descriptor.size());
    features.push_back(f);
  }
  return features;
}

FeatureGrid::FeatureGrid(const std::vector<Feature>& features, double fx, double fy, double cx,
                         double cy)
    : features_(&features), fx_(fx), fy_(fy), cx_(cx), cy_(cy) {
  if (features.empty()) return;
  int max_x = 0, max_y = 0;
  min_cell_x_ = min_cell_y_ = 1 << 30;
  max_x = max_y = -(1 << 30);
  std::vector<Eigen::Vector2i> cell_of(features.size());
  for (std::size_t i = 0; i < features.size(); ++i) {
    const Eigen::Vector2i c(static_cast<int>(std::floor((fx * features[i].xy.x() + cx) / kCellPx)),
                            static_cast<int>(std::floor((fy * features[i].xy.y() + cy) / kCellPx)));
    cell_of[i] = c;
    min_cell_x_ = std::min(min_cell_x_, c.x());
    min_cell_y_ = std::min(min_cell_y_, c.y());
    max_x = std::max(max_x, c.x());
    max_y = std::max(max_y, c.y());
  }
  cells_x_ = max_x - min_cell_x_ + 1;
  cells_y_ = max_y - min_cell_y_ + 1;
  cells_.assign(static_cast<std::size_t>(cells_x_ * cells_y_), {});
  for (std::size_t i = 0; i < features.size(); ++i) {
    const int index = (cell_of[i].y() - min_cell_y_) * cells_x_ + (cell_of[i].x() - min_cell_x_);
    cells_[static_cast<std::size_t>(index)].push_back(static_cast<int>(i));
  }
}

void FeatureGrid::candidates(const Eigen::Vector2d& uv, double radius_px, int min_octave,
                             int max_octave, std::vector<int>& out) const {
  out.clear();
  if (cells_.empty()) return;
  const int x0 = std::max(static_cast<int>(std::floor((uv.x() - radius_px) / kCellPx)), min_cell_x_);
  const int x1 = std::min(static_cast<int>(std::floor((uv.x() + radius_px) / kCellPx)),
                          min_cell_x_ + cells_x_ - 1);
  const int y0 = std::max(static_cast<int>(std::floor((uv.y() - radius_px) / kCellPx)), min_cell_y_);
  const int y1 = std::min(static_cast<int>(std::floor((uv.y() + radius_px) / kCellPx)),
                          min_cell_y_ + cells_y_ - 1);
  const double r2 = radius_px * radius_px;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      for (int i : cells_[static_cast<std::size_t>((y - min_cell_y_) * cells_x_ + (x - min_cell_x_))]) {
        const Feature& f = (*features_)[static_cast<std::size_t>(i)];
        if (f.octave < min_octave || f.octave > max_octave) continue;
        const double du = fx_ * f.xy.x() + cx_ - uv.x();
        const double dv = fy_ * f.xy.y() + cy_ - uv.y();
        if (du * du + dv * dv <= r2) out.push_back(i);
      }
    }
  }
  std::sort(out.begin(), out.end());
}

int descriptor_distance(const Descriptor& a, const Descriptor& b) {
  int distance = 0;
  for (std::size_t i = 0; i < a.size(); i += 8) {
    std::uint64_t x = 0, y = 0;
    std::memcpy(&x, a.data() + i, 8);
    std::memcpy(&y, b.data() + i, 8);
    distance += bit_count(x ^ y);
  }
  return distance;
}

}  // namespace vkloco::slam
