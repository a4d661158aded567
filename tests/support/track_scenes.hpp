#pragma once
// Distorted WFOV renders of test shapes for the tracker's tests.

#include <Eigen/Geometry>
#include <cmath>

#include "support/shapes.hpp"
#include "vkloco/camera/calibration.hpp"
#include "vkloco/render/depth_renderer.hpp"
#include "track/camera_levels.hpp"

namespace vkloco::test {

inline Eigen::Isometry3d pose(double x, double y, double z, double rx_deg, double ry_deg, double rz_deg) {
  const double d = M_PI / 180.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  T.linear() = (Eigen::AngleAxisd(rz_deg * d, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(ry_deg * d, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rx_deg * d, Eigen::Vector3d::UnitX()))
                  .toRotationMatrix();
  return T;
}

struct TrackScene {
  camera::Intrinsics intrinsics;
  track::CameraLevels cameras;
  gpu::Context context;

  static TrackScene create(const gpu::Context& context) {
    const camera::Intrinsics in =
        camera::read_calibration(VKLOCO_ASSETS_DIR "/calibrations/azure_kinect_wfov_2x2binned.json").depth;
    return {in, track::CameraLevels::create(context, in, 3), context};
  }

  // The depth image (metres) of `shape` at `c_T_o`.
  std::vector<float> render_depth(const Shape& shape, const Eigen::Isometry3d& c_T_o) const {
    render::DepthRenderer renderer = render::DepthRenderer::create(context, intrinsics, cameras.rays(0));
    renderer.add_mesh(shape.positions, shape.indices);
    const std::vector<render::MeshInstance> instances{{.mesh = 0, .c_T_o = c_T_o}};
    return renderer.render(instances).depth_m;
  }
};

}  // namespace vkloco::test
