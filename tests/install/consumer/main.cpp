// Uses one public API of each installed library and checks its answer against geometry
// worked out here: vkloco::engine's camera model on the installed default calibration,
// vkloco::slam's ground-plane fit (Open3D inside) on an analytic floor, vkloco::control's
// floor poses.
#include <cmath>
#include <cstdio>
#include <numbers>

#include "vkloco/camera/calibration.hpp"
#include "vkloco/camera/camera_model.hpp"
#include "vkloco/control/pose2.hpp"
#include "vkloco/error.hpp"
#include "vkloco/slam/ground_plane.hpp"

namespace {

bool check(bool ok, const char* what) {
  std::printf("%s %s\n", ok ? "ok  " : "FAIL", what);
  return ok;
}

// A point 2 m ahead, projected through the distorted WFOV model and unprojected again.
bool camera_round_trip(const char* calibration_file) {
  const vkloco::camera::Calibration calibration = vkloco::camera::read_calibration(calibration_file);
  const vkloco::camera::CameraModel<double> model(calibration.depth);
  const Eigen::Vector3d p_c(0.4, -0.3, 2.0);
  const auto uv = model.project(p_c);
  if (!uv) return check(false, "engine: the point projects into the depth camera");
  const auto xy = model.unproject(*uv);
  return check(xy && (*xy - p_c.head<2>() / p_c.z()).norm() < 1e-6,
               "engine: project then unproject returns the ray within 1e-6");
}

// The floor z = -1.2 m, 1 cm grid over 0.6 x 0.6 m, must come back as that plane.
bool floor_fit() {
  vkloco::slam::DenseCloud cloud;
  cloud.voxel_m = 0.01;
  for (int i = 0; i < 60; ++i) {
    for (int j = 0; j < 60; ++j) {
      cloud.points_w.emplace_back(0.01f * float(i), 0.01f * float(j), -1.2f);
      cloud.normals_w.emplace_back(0.0f, 0.0f, 1.0f);
    }
  }
  const vkloco::slam::GroundPlane floor = vkloco::slam::fit_ground_plane(cloud, Eigen::Vector3d::UnitZ());
  return check(floor.normal_w.z() > 1.0 - 1e-9 && std::abs(floor.offset_m - 1.2) < 1e-6,
               "slam: the floor z = -1.2 m is fitted within 1e-6 m");
}

// b given in a's frame, composed into the map and taken back out.
bool floor_poses() {
  const vkloco::control::Pose2 a{1.0, 2.0, std::numbers::pi / 2};
  const vkloco::control::Pose2 b{0.5, 0.0, 0.25};
  const vkloco::control::Pose2 b_in_map = vkloco::control::compose(a, b);
  const vkloco::control::Pose2 back = vkloco::control::relative(a, b_in_map);
  return check(std::abs(b_in_map.x_m - 1.0) < 1e-12 && std::abs(b_in_map.y_m - 2.5) < 1e-12 &&
                   std::abs(back.x_m - b.x_m) < 1e-12 && std::abs(back.yaw_rad - b.yaw_rad) < 1e-12,
               "control: compose places b at (1, 2.5) and relative takes it back");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: vkloco_consumer CALIBRATION.json\n");
    return 2;
  }
  try {
    const bool camera = camera_round_trip(argv[1]);
    const bool floor = floor_fit();
    const bool poses = floor_poses();
    return camera && floor && poses ? 0 : 1;
  } catch (const vkloco::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
