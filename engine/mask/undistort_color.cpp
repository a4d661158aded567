#include "vkloco/mask/undistort_color.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

#include "vkloco/camera/camera_model.hpp"
#include "vkloco/error.hpp"

namespace vkloco::mask {

ColorUndistortion::ColorUndistortion(const camera::Intrinsics& color,
                                     const camera::Intrinsics& pinhole)
    : color_(color), pinhole_(pinhole) {
  camera::validate(pinhole, "pinhole");
  if (pinhole.model != camera::LensModel::pinhole) {
    throw Error("undistort colour: the target camera's model must be \"pinhole\", got \"" +
                std::string(camera::to_string(pinhole.model)) + "\"");
  }
  const camera::CameraModel<double> model(color);
  const double last_u = color.width - 1;
  const double last_v = color.height - 1;
  source_px_.assign(static_cast<std::size_t>(pinhole.width) * pinhole.height,
                    Eigen::Vector2f::Constant(std::numeric_limits<float>::quiet_NaN()));
  for (int v = 0; v < pinhole.height; ++v) {
    for (int u = 0; u < pinhole.width; ++u) {
      const Eigen::Vector2d ray((u - pinhole.cx) / pinhole.fx, (v - pinhole.cy) / pinhole.fy);
      const auto uv = model.project_normalized(ray);
      if (!uv) continue;
      // A pixel covers half a pixel around its centre, so the border pixels still own
      // the outer half pixel.
      if (uv->x() < -0.5 || uv->x() > last_u + 0.5 || uv->y() < -0.5 || uv->y() > last_v + 0.5) {
        continue;
      }
      source_px_[static_cast<std::size_t>(v) * pinhole.width + u] =
          Eigen::Vector2d(std::clamp(uv->x(), 0.0, last_u), std::clamp(uv->y(), 0.0, last_v))
              .cast<float>();
    }
  }
}

void check_color_image(const io::ColorImage& rgb, const camera::Intrinsics& color) {
  if (rgb.width != color.width || rgb.height != color.height) {
    throw Error("undistort colour: the image is " + std::to_string(rgb.width) + "x" +
                std::to_string(rgb.height) + ", the colour camera " +
                std::to_string(color.width) + "x" + std::to_string(color.height));
  }
  if (rgb.channels != 3 && rgb.channels != 4) {
    throw Error("undistort colour: the image must have 3 or 4 channels, got " +
                std::to_string(rgb.channels));
  }
  const auto channels = static_cast<std::size_t>(rgb.channels);
  if (rgb.pixels.size() != static_cast<std::size_t>(rgb.width) * rgb.height * channels) {
    throw Error("undistort colour: the image has " + std::to_string(rgb.pixels.size()) +
                " bytes, expected width * height * channels = " +
                std::to_string(static_cast<std::size_t>(rgb.width) * rgb.height * channels));
  }
}

io::ColorImage ColorUndistortion::apply(const io::ColorImage& rgb) const {
  check_color_image(rgb, color_);
  const std::size_t channels = static_cast<std::size_t>(rgb.channels);
  io::ColorImage out{pinhole_.width, pinhole_.height, rgb.channels,
                     std::vector<std::uint8_t>(source_px_.size() * channels, 0)};
  const auto sample = [&](int u, int v, std::size_t c) {
    return static_cast<float>(
        rgb.pixels[(static_cast<std::size_t>(v) * rgb.width + static_cast<std::size_t>(u)) *
                       channels +
                   c]);
  };
  for (std::size_t i = 0; i < source_px_.size(); ++i) {
    const Eigen::Vector2f& uv = source_px_[i];
    if (std::isnan(uv.x())) continue;
    const int u0 = std::min(static_cast<int>(uv.x()), std::max(rgb.width - 2, 0));
    const int v0 = std::min(static_cast<int>(uv.y()), std::max(rgb.height - 2, 0));
    const int u1 = std::min(u0 + 1, rgb.width - 1);
    const int v1 = std::min(v0 + 1, rgb.height - 1);
    const float a = uv.x() - static_cast<float>(u0);
    const float b = uv.y() - static_cast<float>(v0);
    for (std::size_t c = 0; c < channels; ++c) {
      const float top = (1.0f - a) * sample(u0, v0, c) + a * sample(u1, v0, c);
      const float bottom = (1.0f - a) * sample(u0, v1, c) + a * sample(u1, v1, c);
      const float value = std::clamp((1.0f - b) * top + b * bottom, 0.0f, 255.0f);
      out.pixels[i * channels + c] = static_cast<std::uint8_t>(std::lround(value));
    }
  }
  return out;
}

io::ColorImage undistort_color(const io::ColorImage& rgb, const camera::Intrinsics& color,
                               const camera::Intrinsics& pinhole) {
  return ColorUndistortion(color, pinhole).apply(rgb);
}

}  // namespace vkloco::mask
