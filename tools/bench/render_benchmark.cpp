// vkloco-bench-render: wall-clock time of one distorted depth render of the bobbin at
// 512 x 512 (Azure Kinect WFOV 2x2 binned) as a function of its subdivided triangle count:
// the crease subdivision that the lens needs (mesh::subdivide_creases) against uniform
// edge bounds. The device is VKLOCO_DEVICE's (default: the usual choice, lavapipe on a
// machine without a GPU). Each iteration records, submits and waits, as the tracker does
// per frame; lavapipe's timestamps can be wrong (shared/reference/lavapipe.md, pitfall 6),
// so the wall clock is the measure.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "vkloco/camera/calibration.hpp"
#include "vkloco/camera/camera_model.hpp"
#include "vkloco/camera/ray_table.hpp"
#include "vkloco/gpu/command_stream.hpp"
#include "vkloco/gpu/context.hpp"
#include "vkloco/gpu/driver_memory.hpp"
#include "vkloco/mesh/load_model.hpp"
#include "vkloco/mesh/subdivide.hpp"
#include "vkloco/render/depth_renderer.hpp"

namespace vkloco {
namespace {

constexpr double kMaxSagittaPx = 0.5;

struct Variant {
  std::string name;
  mesh::Mesh mesh;
};

struct Setup {
  gpu::Context context;
  camera::Intrinsics intrinsics;
  camera::RayTable rays;
};

const Setup& setup() {
  static const Setup instance = [] {
    const camera::Intrinsics intrinsics =
        camera::read_calibration(VKLOCO_ASSETS_DIR "/calibrations/azure_kinect_wfov_2x2binned.json").depth;
    return Setup{gpu::Context::create(), intrinsics, camera::RayTable(intrinsics)};
  }();
  return instance;
}

mesh::Model bobbin() { return mesh::load_model(VKLOCO_ASSETS_DIR "/models/bobbin.glb"); }

mesh::PixelProjection image_projection(const camera::Intrinsics& intrinsics) {
  return [model = camera::CameraModel<double>(intrinsics), w = intrinsics.width,
          h = intrinsics.height](const Eigen::Vector3d& p_c) -> std::optional<Eigen::Vector2d> {
    const auto uv = model.project(p_c);
    if (!uv || uv->x() < -0.5 || uv->y() < -0.5 || uv->x() > w - 0.5 || uv->y() > h - 0.5) return std::nullopt;
    return uv;
  };
}

Variant crease_variant(double nearest_distance_m) {
  const double max_crease_edge_m =
      mesh::max_crease_edge_for_sagitta(image_projection(setup().intrinsics), nearest_distance_m, kMaxSagittaPx);
  char name[64];
  std::snprintf(name, sizeof name, "crease_%.2fm_%.1fcm", nearest_distance_m, 100.0 * max_crease_edge_m);
  return {name, mesh::merge_meshes(mesh::subdivide_creases(bobbin(), {.max_crease_edge_m = max_crease_edge_m}))};
}

// The uniform bound whose triangle count is nearest `target`, by bisection on the bound's
// logarithm (the count falls in steps as edges stop being halved, and as 1 / L rather
// than 1 / L^2 on the bobbin's thin parts).
Variant uniform_variant(std::size_t target) {
  const mesh::Model model = bobbin();
  double short_m = 0.002, long_m = 1.0;
  mesh::Model best;
  double best_m = long_m;
  for (int step = 0; step < 14; ++step) {
    const double max_edge_m = std::sqrt(short_m * long_m);
    mesh::Model subdivided = mesh::subdivide_long_edges(model, {.max_edge_m = max_edge_m});
    const std::size_t count = mesh::triangle_count(subdivided);
    if (best.meshes.empty() || std::abs(std::log(double(count) / double(target))) <
                                   std::abs(std::log(double(mesh::triangle_count(best)) / double(target)))) {
      best = std::move(subdivided);
      best_m = max_edge_m;
    }
    (count > target ? short_m : long_m) = max_edge_m;
  }
  char name[64];
  std::snprintf(name, sizeof name, "uniform_%.1fcm", 100.0 * best_m);
  return {name, mesh::merge_meshes(best)};
}

// The bobbin upright, its axle 50 deg from the image's x axis: at 1.6 m as in the tracker
// tests (about a quarter of the valid pixels), at 0.8 m filling most of the view.
Eigen::Isometry3d bobbin_in_camera(double z_m) {
  const double a = 50.0 * M_PI / 180.0;
  Eigen::Matrix3d R;
  R.col(1) = Eigen::Vector3d(std::cos(a), 0, std::sin(a));
  R.col(2) = Eigen::Vector3d(0, -1, 0);
  R.col(0) = R.col(1).cross(R.col(2));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = Eigen::Vector3d(0.0, 0.15, z_m);
  return T;
}

void render_bobbin(benchmark::State& state, const mesh::Mesh& mesh, double z_m) {
  const Setup& s = setup();
  render::DepthRenderer renderer = render::DepthRenderer::create(s.context, s.intrinsics, s.rays);
  renderer.add_mesh(mesh.positions, mesh.indices);
  const std::vector<render::MeshInstance> instances{{.mesh = 0, .c_T_o = bobbin_in_camera(z_m)}};
  gpu::CommandStream stream = gpu::CommandStream::create(s.context);
  for (auto _ : state) {
    stream.begin();
    renderer.record(stream, instances);
    stream.submit_and_wait();
  }
  state.counters["triangles"] = double(mesh::triangle_count(mesh));
  const render::DepthFrame frame = renderer.download();
  std::size_t object_pixels = 0;
  for (const std::uint32_t id : frame.object_id) object_pixels += id != 0;
  state.counters["object_px"] = double(object_pixels);
}

// What a caller that needs the images on the host pays a frame (the perception's masks):
// render(), which reads them back in its one submission through buffers it keeps, against
// a recording of its own and download(), which copies each image through a staging
// buffer of its own in a submission of its own.
void render_and_read_back(benchmark::State& state, bool through_render) {
  const Setup& s = setup();
  render::DepthRenderer renderer = render::DepthRenderer::create(s.context, s.intrinsics, s.rays);
  const mesh::Mesh mesh = mesh::merge_meshes(bobbin());
  renderer.add_mesh(mesh.positions, mesh.indices);
  const std::vector<render::MeshInstance> instances{{.mesh = 0, .c_T_o = bobbin_in_camera(1.6)}};
  gpu::CommandStream stream = gpu::CommandStream::create(s.context);
  std::size_t object_pixels = 0;
  for (auto _ : state) {
    render::DepthFrame frame;
    if (through_render) {
      frame = renderer.render(instances);
    } else {
      stream.begin();
      renderer.record(stream, instances);
      stream.submit_and_wait();
      frame = renderer.download();
    }
    object_pixels = 0;
    for (const std::uint32_t id : frame.object_id) object_pixels += id != 0;
  }
  state.counters["object_px"] = double(object_pixels);
}

}  // namespace
}  // namespace vkloco

int main(int argc, char** argv) {
  vkloco::gpu::keep_driver_memory_mapped();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  using vkloco::Variant;
  std::vector<Variant> variants{vkloco::crease_variant(0.25), vkloco::crease_variant(0.5)};
  for (const std::size_t target : {2'000u, 10'000u, 50'000u, 100'000u, 200'000u}) {
    variants.push_back(vkloco::uniform_variant(target));
  }
  benchmark::AddCustomContext("device", vkloco::setup().context.device().name);
  for (const Variant& variant : variants) {
    for (const double z_m : {1.6, 0.8}) {
      char name[96];
      std::snprintf(name, sizeof name, "render_bobbin/%s/z%.1fm", variant.name.c_str(), z_m);
      benchmark::RegisterBenchmark(name, [&variant, z_m](benchmark::State& state) {
        vkloco::render_bobbin(state, variant.mesh, z_m);
      })->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
    }
  }
  for (const bool through_render : {true, false}) {
    benchmark::RegisterBenchmark(through_render ? "read_back/render" : "read_back/record_then_download",
                                 [through_render](benchmark::State& state) {
                                   vkloco::render_and_read_back(state, through_render);
                                 })
        ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
