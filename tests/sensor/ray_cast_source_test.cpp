// The synthetic Kinect's CPU ray-cast depth source (SensorOptions::depth_source): the
// exact depth of analytic scenes through the pinhole and the WFOV lens, noise-free when
// asked, the same bytes for any thread count, and the GPU render's depth away from edges.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "support/gpu_fixture.hpp"
#include "support/shapes.hpp"
#include "vkloco/camera/camera_model.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/sensor/scenario.hpp"
#include "vkloco/sensor/synthetic_kinect.hpp"

namespace vkloco::sensor {
namespace {

const camera::Calibration& calibration_named(const std::string& name) {
  static const camera::Calibration wfov =
      camera::read_calibration(VKLOCO_ASSETS_DIR "/calibrations/azure_kinect_wfov_2x2binned.json");
  static const camera::Calibration pinhole =
      camera::read_calibration(VKLOCO_ASSETS_DIR "/calibrations/pinhole_640x480.json");
  return name == "wfov" ? wfov : pinhole;
}

mesh::Model model_of(const test::Shape& shape) {
  mesh::Mesh m;
  m.name = "shape";
  m.positions = shape.positions;
  m.indices = shape.indices;
  mesh::compute_normals(m);
  return {{m}};
}

Eigen::Isometry3d pose(double x, double y, double z, double rx_deg, double ry_deg) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  T.linear() = (Eigen::AngleAxisd(ry_deg * M_PI / 180.0, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rx_deg * M_PI / 180.0, Eigen::Vector3d::UnitX())).toRotationMatrix();
  return T;
}

std::size_t index_of(const camera::Intrinsics& in, int u, int v) { return std::size_t(v) * std::size_t(in.width) + std::size_t(u); }

class RayCastSource : public test::GpuTest, public ::testing::WithParamInterface<std::string> {
 protected:
  const camera::Calibration& calibration() const { return calibration_named(GetParam()); }

  SyntheticKinect make(DepthSource source, const DepthNoiseOptions& noise = noise_free(), unsigned threads = 0) {
    return SyntheticKinect::create(context(), calibration(),
                                   {.noise = noise, .depth_source = source, .ray_cast_threads = threads, .color = false});
  }
};

// A 3 m square of two triangles, tilted 25 and -20 deg, 1 m ahead: the depth at each pixel is
// where that pixel's ray, the camera model's unprojection in double, meets the plane.
TEST_P(RayCastSource, GivesTheExactDepthOfATiltedPlane) {
  SyntheticKinect kinect = make(DepthSource::ray_cast);
  const std::uint32_t plane = kinect.add_model(model_of(test::make_plane(3.0f, 1)));
  const Eigen::Isometry3d c_T_plane = pose(0.05, -0.03, 1.0, 25, -20);
  const std::vector<Placement> scene{{.model = plane, .w_T_o = c_T_plane}};
  const SensorFrame frame = kinect.capture(0, Eigen::Isometry3d::Identity(), scene);

  const camera::Intrinsics& in = calibration().depth;
  const camera::CameraModel<double> model(in);
  const Eigen::Vector3d normal = c_T_plane.linear().col(2);
  const double offset_m = normal.dot(c_T_plane.translation());
  std::size_t hits = 0;
  double worst_m = 0.0, worst_px = 0.0;
  for (int v = 0; v < in.height; ++v) {
    for (int u = 0; u < in.width; ++u) {
      const float depth_m = frame.exact_depth_m[index_of(in, u, v)];
      if (depth_m == 0.0f) continue;
      const auto ray = model.unproject(Eigen::Vector2d(u, v));
      ASSERT_TRUE(ray.has_value()) << "depth at a pixel without a ray: " << u << ", " << v;
      const double analytic_m = offset_m / normal.dot(Eigen::Vector3d(ray->x(), ray->y(), 1.0));
      worst_m = std::max(worst_m, std::abs(depth_m - analytic_m));
      // The cast point seen through the forward model lands on its own pixel.
      const auto pixel = model.project(depth_m * Eigen::Vector3d(ray->x(), ray->y(), 1.0));
      ASSERT_TRUE(pixel.has_value());
      worst_px = std::max(worst_px, (*pixel - Eigen::Vector2d(u, v)).norm());
      ++hits;
    }
  }
  EXPECT_GT(hits, std::size_t(in.width) * std::size_t(in.height) / 3);
  EXPECT_LE(worst_m, 1e-5);
  EXPECT_LE(worst_px, 1e-3);
}

// A wall behind a cube: depth edges everywhere around the cube, where the noisy sensor
// mixes and drops pixels. Noise-free, every pixel in range is the exact depth, quantized.
TEST_P(RayCastSource, NoiseFreeFramesAreTheQuantizedExactDepthEverywhereInRange) {
  const DepthNoiseOptions range;
  for (const bool noisy : {false, true}) {
    SyntheticKinect kinect = make(DepthSource::ray_cast, noisy ? range : noise_free(range));
    const std::uint32_t wall = kinect.add_model(model_of(test::make_plane(6.0f, 1)));
    const std::uint32_t cube = kinect.add_model(model_of(test::make_box({0.2f, 0.2f, 0.2f}, 1)));
    const std::vector<Placement> scene{{.model = wall, .w_T_o = pose(0, 0, 2.0, 0, 0)},
                                       {.model = cube, .w_T_o = pose(0.05, 0, 0.9, 30, 40)}};
    const SensorFrame frame = kinect.capture(7, Eigen::Isometry3d::Identity(), scene);
    const double scale = calibration().depth_scale;
    std::size_t in_range = 0, exact = 0;
    for (std::size_t i = 0; i < frame.exact_depth_m.size(); ++i) {
      const double z = frame.exact_depth_m[i];
      if (z < range.min_depth_m || z > range.max_depth_m) {
        EXPECT_EQ(frame.depth.pixels[i], 0);
        continue;
      }
      ++in_range;
      exact += frame.depth.pixels[i] == std::uint16_t(std::round(z / scale));
    }
    EXPECT_GT(in_range, 100000u);
    if (noisy) {
      EXPECT_LT(exact, in_range * 9 / 10) << "the default options are noisy";
    } else {
      EXPECT_EQ(exact, in_range) << "noise-free: no noise, dropouts or mixed pixels";
    }
  }
}

TEST_P(RayCastSource, FramesAreTheSameBytesForAnyThreadCount) {
  const auto capture = [&](unsigned threads) {
    SyntheticKinect kinect = make(DepthSource::ray_cast, DepthNoiseOptions{}, threads);
    const std::uint32_t bobbin = kinect.add_model(mesh::load_model(VKLOCO_ASSETS_DIR "/models/bobbin.glb"));
    const std::uint32_t wall = kinect.add_model(model_of(test::make_plane(6.0f, 1)));
    const std::vector<Placement> scene{{.model = wall, .w_T_o = pose(0, 0, 2.5, 0, 0)},
                                       {.model = bobbin, .w_T_o = pose(0.0, 0.1, 1.6, 90, 50)}};
    return kinect.capture(3, Eigen::Isometry3d::Identity(), scene);
  };
  const SensorFrame one = capture(1);
  for (const unsigned threads : {2u, 5u}) {
    const SensorFrame many = capture(threads);
    ASSERT_EQ(many.exact_depth_m.size(), one.exact_depth_m.size());
    EXPECT_EQ(std::memcmp(many.exact_depth_m.data(), one.exact_depth_m.data(), one.exact_depth_m.size() * sizeof(float)),
              0)
        << threads << " threads";
    EXPECT_EQ(many.depth.pixels, one.depth.pixels) << threads << " threads";
  }
}

// The camera at eye_w looking at target_w, world z up (x right, y down, z forward).
Eigen::Isometry3d look_at(const Eigen::Vector3d& eye_w, const Eigen::Vector3d& target_w) {
  const Eigen::Vector3d z = (target_w - eye_w).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  Eigen::Isometry3d w_T_c = Eigen::Isometry3d::Identity();
  w_T_c.linear() << x, z.cross(x), z;
  w_T_c.translation() = eye_w;
  return w_T_c;
}

// Pixels within `radius` px of a geometric edge of `depth_m`: a 4-neighbour without
// depth, a jump over 1 cm (a silhouette), or a bend over 0.2 mm in the second difference
// across the pixel (a crease; a plane's own curvature in the image is microns).
std::vector<std::uint8_t> near_edges(const std::vector<float>& depth_m, int width, int height, int radius) {
  const auto at = [&](int u, int v) { return depth_m[std::size_t(v) * std::size_t(width) + std::size_t(u)]; };
  std::vector<std::uint8_t> edge(depth_m.size(), 0);
  for (int v = 1; v + 1 < height; ++v) {
    for (int u = 1; u + 1 < width; ++u) {
      const float z = at(u, v);
      const float l = at(u - 1, v), r = at(u + 1, v), t = at(u, v - 1), b = at(u, v + 1);
      const bool hole = z == 0 || l == 0 || r == 0 || t == 0 || b == 0;
      const float jump = std::max({std::abs(l - z), std::abs(r - z), std::abs(t - z), std::abs(b - z)});
      const float bend = std::max(std::abs(l + r - 2 * z), std::abs(t + b - 2 * z));
      edge[std::size_t(v) * std::size_t(width) + std::size_t(u)] = hole || jump > 0.01f || bend > 0.0002f;
    }
  }
  std::vector<std::uint8_t> near(edge.size(), 0);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      if (!edge[std::size_t(v) * std::size_t(width) + std::size_t(u)]) continue;
      for (int y = std::max(0, v - radius); y <= std::min(height - 1, v + radius); ++y) {
        for (int x = std::max(0, u - radius); x <= std::min(width - 1, u + radius); ++x) {
          near[std::size_t(y) * std::size_t(width) + std::size_t(x)] = 1;
        }
      }
    }
  }
  return near;
}

// The blocks as in their file, on a floor against a wall, 0.5 m away: both sources with
// the same unsubdivided models. Inside faces both are exact (ray-plane intersection); they
// differ only where the GPU's straight chords hand pixels to the wrong triangle across a
// silhouette or crease, and where rasterization rules and ray tests split edge pixels.
// Measured on lavapipe: none off the edges through the pinhole, where chords are the
// edges' true images; through the WFOV lens up to 1 cm within 2 px of the blocks' 10-30 cm
// edges (the lens bends them), none beyond.
TEST_P(RayCastSource, AgreesWithTheGpuRenderOfTheSameModelsAwayFromEdges) {
  const mesh::Model blocks = mesh::load_model(VKLOCO_ASSETS_DIR "/models/blocks.glb");
  const mesh::Model plane = model_of(test::make_plane(4.0f, 1));
  const std::vector<Eigen::Isometry3d> w_T_o{Eigen::Isometry3d::Identity(), pose(0, 0, 0, 180, 0),
                                             pose(0, 0.12, 0, -90, 0)};
  const Eigen::Isometry3d w_T_c = look_at({0.12, -0.33, 0.38}, {0.0, 0.0, 0.06});
  std::vector<SensorFrame> frames;
  for (const DepthSource source : {DepthSource::gpu_render, DepthSource::ray_cast}) {
    SyntheticKinect kinect = make(source);
    const std::vector<std::uint32_t> handles{kinect.add_model(blocks), kinect.add_model(plane), kinect.add_model(plane)};
    std::vector<Placement> scene;
    for (std::size_t m = 0; m < handles.size(); ++m) scene.push_back({.model = handles[m], .w_T_o = w_T_o[m]});
    frames.push_back(kinect.capture(0, w_T_c, scene));
  }
  const std::vector<float>& gpu = frames[0].exact_depth_m;
  const std::vector<float>& cpu = frames[1].exact_depth_m;
  const camera::Intrinsics& in = calibration().depth;
  const int edge_radius_px = in.model == camera::LensModel::pinhole ? 1 : 2;
  const std::vector<std::uint8_t> near = near_edges(cpu, in.width, in.height, edge_radius_px);
  std::size_t compared = 0, validity_differs = 0;
  double worst_m = 0.0;
  for (std::size_t i = 0; i < cpu.size(); ++i) {
    if (near[i]) continue;
    ++compared;
    if ((gpu[i] > 0) != (cpu[i] > 0)) ++validity_differs;
    if (gpu[i] > 0 && cpu[i] > 0) worst_m = std::max(worst_m, std::abs(double(gpu[i]) - double(cpu[i])));
  }
  EXPECT_GT(compared, cpu.size() / 2);
  EXPECT_EQ(validity_differs, 0u);
  EXPECT_LE(worst_m, 1e-5);
}

// The lab walk where the camera passes close to walls and machines, so that triangles
// reach behind it (frames 17 and 29 of `vkloco synth --scenario lab-walk`): the GPU
// render, which clips those triangles before distorting them, shows no surface that the
// ray caster on the unsubdivided lab does not. Before the clipping, a vertex behind the
// camera went out of the image on the wrong side, and its triangle's plane covered a
// third of the image 0.3-1 m in front of the true surfaces.
TEST_P(RayCastSource, TheGpuRenderShowsNoSurfaceWhereTrianglesReachBehindTheCamera) {
  const Scenario lab = make_scenario("lab-walk", VKLOCO_ASSETS_DIR "/models");
  for (const int frame : {17, 29}) {
    const ScenarioPoses poses = lab.poses_at(frame / 30.0);
    std::vector<SensorFrame> frames;
    for (const DepthSource source : {DepthSource::gpu_render, DepthSource::ray_cast}) {
      SyntheticKinect kinect = make(source);
      std::vector<Placement> scene;
      for (std::size_t m = 0; m < lab.models.size(); ++m) {
        scene.push_back({.model = kinect.add_model(lab.models[m].model, lab.models[m].original), .w_T_o = poses.w_T_o[m]});
      }
      frames.push_back(kinect.capture(std::uint64_t(frame), poses.w_T_c, scene));
    }
    const std::vector<float>& gpu = frames[0].exact_depth_m;
    const std::vector<float>& cpu = frames[1].exact_depth_m;
    const camera::Intrinsics& in = calibration().depth;
    const std::vector<std::uint8_t> near = near_edges(cpu, in.width, in.height, 2);
    std::size_t compared = 0, gpu_only = 0, cpu_only = 0, nearer = 0;
    for (std::size_t i = 0; i < cpu.size(); ++i) {
      if (near[i]) continue;
      ++compared;
      gpu_only += gpu[i] > 0 && cpu[i] == 0;
      cpu_only += cpu[i] > 0 && gpu[i] == 0;
      nearer += gpu[i] > 0 && cpu[i] > 0 && gpu[i] < cpu[i] - 0.01f;
    }
    EXPECT_GT(compared, cpu.size() / 5) << "frame " << frame;
    EXPECT_EQ(nearer, 0u) << "frame " << frame;
    EXPECT_LE(gpu_only + cpu_only, compared / 1000) << "frame " << frame << ": " << gpu_only << " pixels only the GPU has, "
                                                    << cpu_only << " only the ray caster";
  }
}

INSTANTIATE_TEST_SUITE_P(Camera, RayCastSource, ::testing::Values("pinhole", "wfov"),
                         [](const auto& param_info) { return param_info.param; });

}  // namespace
}  // namespace vkloco::sensor
