#include "vkloco/slam_input/slam_input.hpp"

#include <opencv2/imgproc.hpp>

#include <string>
#include <utility>

#include "vkloco/error.hpp"
#include "vkloco/mask/rectify_depth.hpp"

namespace vkloco::slam_input {
namespace {

std::string size_text(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

void check_size(const char* what, int width, int height, const camera::Intrinsics& camera, const char* camera_name) {
  if (width != camera.width || height != camera.height) {
    throw Error(std::string("SLAM input: the ") + what + " image is " + size_text(width, height) + ", the " +
                camera_name + " camera is " + size_text(camera.width, camera.height));
  }
}

// The grey image of an RGB or RGBA image (OpenCV's BT.601 weights).
cv::Mat gray_of(const io::ColorImage& rgb) {
  if (rgb.channels != 3 && rgb.channels != 4) {
    throw Error("SLAM input: a colour image must have 3 or 4 channels, got " + std::to_string(rgb.channels));
  }
  // OpenCV reads the pixels in place; cvtColor writes a new image.
  const cv::Mat colour(rgb.height, rgb.width, rgb.channels == 3 ? CV_8UC3 : CV_8UC4,
                       const_cast<std::uint8_t*>(rgb.pixels.data()));
  cv::Mat gray;
  cv::cvtColor(colour, gray, rgb.channels == 3 ? cv::COLOR_RGB2GRAY : cv::COLOR_RGBA2GRAY);
  return gray;
}

}  // namespace

std::string_view to_string(Registration registration) {
  return registration == Registration::registered ? "registered" : "rectified";
}

bool is_registered(const camera::Calibration& calibration) {
  if (!calibration.color) return true;
  if (!(*calibration.color == calibration.depth)) return false;
  return !calibration.color_T_depth ||
         calibration.color_T_depth->matrix().isApprox(Eigen::Matrix4d::Identity(), 1e-9);
}

ImageSize default_rectified_size(const camera::Calibration& calibration) {
  if (!calibration.color) throw Error("SLAM input: the calibration has no colour camera to rectify into");
  ImageSize size{calibration.color->width, calibration.color->height};
  while (size.width > calibration.depth.width + calibration.depth.width / 4 && size.width % 2 == 0 &&
         size.height % 2 == 0) {
    size.width /= 2;
    size.height /= 2;
  }
  return size;
}

SlamInput::SlamInput(const camera::Calibration& calibration, Registration registration, camera::Intrinsics camera,
                     Eigen::Isometry3d c_T_depth)
    : calibration_(calibration), registration_(registration), camera_(std::move(camera)), c_T_depth_(c_T_depth) {}

SlamInput SlamInput::create(const camera::Calibration& calibration, const SlamInputOptions& options) {
  camera::validate(calibration.depth, "depth");
  if (!(calibration.depth_scale > 0.0)) {
    throw Error("SLAM input: depth_scale must be > 0 metres per unit, got " + std::to_string(calibration.depth_scale));
  }
  if (is_registered(calibration)) {
    return SlamInput(calibration, Registration::registered, calibration.color.value_or(calibration.depth),
                     Eigen::Isometry3d::Identity());
  }
  camera::validate(*calibration.color, "color");
  ImageSize size{options.rectified_width, options.rectified_height};
  if (size.width == 0 && size.height == 0) size = default_rectified_size(calibration);
  if (size.width <= 0 || size.height <= 0) {
    throw Error("SLAM input: the rectified size must be positive, got " + size_text(size.width, size.height));
  }
  const camera::Intrinsics pinhole = mask::undistorted_pinhole(*calibration.color, size.width, size.height);
  SlamInput input(calibration, Registration::rectified, pinhole,
                  calibration.color_T_depth.value_or(Eigen::Isometry3d::Identity()));
  input.depth_rays_.emplace(calibration.depth);
  input.color_undistortion_.emplace(*calibration.color, pinhole);
  return input;
}

slam::RgbdFrame SlamInput::make_frame(double depth_timestamp_s, const io::DepthImage& depth, double rgb_timestamp_s,
                                      const io::ColorImage& rgb) const {
  check_size("depth", depth.width, depth.height, calibration_.depth, "depth");
  const camera::Intrinsics& color = calibration_.color.value_or(calibration_.depth);
  check_size("colour", rgb.width, rgb.height, color, calibration_.color ? "colour" : "depth");
  slam::RgbdFrame frame;
  frame.timestamp_s = rgb_timestamp_s;
  frame.depth_offset_s = depth_timestamp_s - rgb_timestamp_s;
  const auto scale = float(calibration_.depth_scale);
  if (registration_ == Registration::registered) {
    frame.gray = gray_of(rgb);
    frame.depth_m.create(depth.height, depth.width, CV_32FC1);
    for (int v = 0; v < depth.height; ++v) {
      const std::uint16_t* in = &depth.pixels[std::size_t(v) * std::size_t(depth.width)];
      auto* out = frame.depth_m.ptr<float>(v);
      for (int u = 0; u < depth.width; ++u) out[u] = float(in[u]) * scale;
    }
    return frame;
  }
  std::vector<float> depth_m(depth.pixels.size());
  for (std::size_t i = 0; i < depth_m.size(); ++i) depth_m[i] = float(depth.pixels[i]) * scale;
  const mask::RectifiedDepth rectified = mask::rectify_depth_to_color(
      depth_m, *depth_rays_, *calibration_.color, c_T_depth_, camera_.width, camera_.height);
  frame.depth_m = cv::Mat(camera_.height, camera_.width, CV_32FC1,
                          const_cast<float*>(rectified.depth_m.data()))
                      .clone();
  frame.gray = gray_of(color_undistortion_->apply(rgb));
  return frame;
}

void require_color(const io::Sequence& sequence) {
  if (sequence.rgb.empty()) {
    throw Error(sequence.folder.string() +
                ": a depth-only sequence (no rgb.txt); the SLAM detects its features in colour images and needs "
                "rgb.txt and rgb/");
  }
}

SlamFrames slam_frames(const io::Sequence& sequence, std::size_t max_frames, double max_difference_s) {
  SlamFrames frames;
  for (const io::FramePair& pair : io::associate_frames(sequence, max_difference_s)) {
    if (max_frames != 0 && frames.pairs.size() == max_frames) break;
    if (pair.rgb) {
      frames.pairs.push_back(pair);
    } else {
      ++frames.without_rgb;
    }
  }
  return frames;
}

}  // namespace vkloco::slam_input
