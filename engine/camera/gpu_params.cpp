#include "vkloco/camera/camera_model.hpp"
#include "vkloco/camera/ray_table.hpp"

namespace vkloco::camera {

shader_layout::CameraParams to_gpu_params(const Intrinsics& intrinsics) {
  validate(intrinsics);
  const auto f = [](double value) { return static_cast<float>(value); };
  const bool pinhole = intrinsics.model == LensModel::pinhole;
  const auto& k = intrinsics.k;
  shader_layout::CameraParams params{};
  params.focal_principal = {f(intrinsics.fx), f(intrinsics.fy), f(intrinsics.cx),
                            f(intrinsics.cy)};
  params.radial_k1234 = {f(k[0]), f(k[1]), f(k[2]), f(k[3])};
  params.radial_k56_tangent = {f(k[4]), f(k[5]), f(intrinsics.p1), f(intrinsics.p2)};
  // A pinhole has no metric radius; camera.glsl does not read it for one.
  params.cod_radius = {f(intrinsics.codx), f(intrinsics.cody),
                       pinhole ? 0.0f : f(effective_metric_radius(intrinsics)), 0.0f};
  params.size_model = {intrinsics.width, intrinsics.height,
                       pinhole ? VKLOCO_CAMERA_MODEL_PINHOLE : VKLOCO_CAMERA_MODEL_BROWN_CONRADY,
                       0};
  return params;
}

std::vector<Eigen::Vector2f> to_gpu_rays(const RayTable& rays) {
  std::vector<Eigen::Vector2f> out(rays.rays().begin(), rays.rays().end());
  const auto valid = rays.validity();
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (!valid[i]) out[i] = Eigen::Vector2f::Constant(static_cast<float>(VKLOCO_INVALID_RAY));
  }
  return out;
}

}  // namespace vkloco::camera
