// The GPU pyramid against its CPU reference on distorted renders.
#include <gtest/gtest.h>

#include "support/gpu_fixture.hpp"
#include "support/shapes.hpp"
#include "support/track_scenes.hpp"
#include "track/pyramid.hpp"

namespace vkloco::track {
namespace {

using Pyramid = test::GpuTest;

TEST_F(Pyramid, GpuLevelsMatchTheCpuReference) {
  const test::TrackScene scene = test::TrackScene::create(context());
  const test::Shape box = test::make_box({0.4f, 0.3f, 0.35f}, 12);
  const std::vector<float> depth = scene.render_depth(box, test::pose(0.1, -0.05, 0.9, 25, 35, 5));
  const PyramidKernels kernels = PyramidKernels::create(context());
  GpuPyramid gpu = GpuPyramid::create(context(), kernels, scene.cameras);
  gpu.depth(0).upload_span(std::span<const float>(depth));
  gpu::CommandStream stream = gpu::CommandStream::create(context());
  stream.begin();
  gpu.record(stream);
  stream.submit_and_wait();
  const std::vector<PyramidLevel> cpu = build_pyramid(depth, scene.cameras);
  for (int l = 0; l < 3; ++l) {
    SCOPED_TRACE(l);
    const PyramidLevel g = gpu.download(l);
    const PyramidLevel& c = cpu[std::size_t(l)];
    ASSERT_EQ(g.width, c.width);
    std::size_t valid_normals = 0;
    for (std::size_t i = 0; i < c.depth_m.size(); ++i) {
      ASSERT_EQ(g.depth_m[i], c.depth_m[i]) << i;
      ASSERT_EQ(g.vertices[i].w(), c.vertices[i].w()) << i;
      ASSERT_LE((g.vertices[i] - c.vertices[i]).norm(), 1e-6f) << i;
      ASSERT_EQ(g.normals[i].w(), c.normals[i].w()) << i;
      // The GPU stores normals in 16-bit octahedral codes (about 1e-4 rad).
      ASSERT_LE((g.normals[i] - c.normals[i]).norm(), 3e-4f) << i;
      valid_normals += c.normals[i].w() != 0.0f;
    }
    EXPECT_GT(valid_normals, 100u >> l);
  }
}

TEST_F(Pyramid, ARectangleLimitsTheWorkAndMatchesTheCpuReference) {
  const test::TrackScene scene = test::TrackScene::create(context());
  const test::Shape box = test::make_box({0.4f, 0.3f, 0.35f}, 12);
  const std::vector<float> depth = scene.render_depth(box, test::pose(0.1, -0.05, 0.9, 25, 35, 5));
  const PyramidKernels kernels = PyramidKernels::create(context());
  GpuPyramid gpu = GpuPyramid::create(context(), kernels, scene.cameras);
  gpu.depth(0).upload_span(std::span<const float>(depth));
  const PixelRect rect{201, 150, 377, 333};  // odd corners: levels round outwards
  gpu::CommandStream stream = gpu::CommandStream::create(context());
  stream.begin();
  stream.fill(gpu.normals(1), 0);  // what lies outside the rectangle must stay untouched
  stream.barrier(gpu::Stage::transfer, gpu::Stage::compute);
  gpu.record(stream, rect);
  stream.submit_and_wait();
  const std::vector<PyramidLevel> cpu = build_pyramid(depth, scene.cameras, {}, rect);
  for (int l = 0; l < 3; ++l) {
    SCOPED_TRACE(l);
    const PyramidLevel g = gpu.download(l);
    const PyramidLevel& c = cpu[std::size_t(l)];
    const PixelRect r = level_rect(rect, l, c.width, c.height);
    std::size_t valid = 0;
    for (int y = r.y0; y < r.y1; ++y) {
      for (int x = r.x0; x < r.x1; ++x) {
        const std::size_t i = std::size_t(y) * std::size_t(c.width) + std::size_t(x);
        ASSERT_EQ(g.depth_m[i], c.depth_m[i]) << x << "," << y;
        ASSERT_EQ(g.normals[i].w(), c.normals[i].w()) << x << "," << y;
        ASSERT_LE((g.normals[i] - c.normals[i]).norm(), 3e-4f);
        valid += c.normals[i].w() != 0.0f;
      }
    }
    EXPECT_GT(valid, 50u);
  }
  const PyramidLevel level1 = gpu.download(1);
  EXPECT_EQ(level1.normals[0].w(), 0.0f);
}

TEST_F(Pyramid, DownsamplingDoesNotBlendSurfacesAcrossADepthJump) {
  const test::TrackScene scene = test::TrackScene::create(context());
  // A 2 x 2 block with a near and a far surface keeps the near one.
  std::vector<float> depth(512 * 512, 0.0f);
  depth[0] = 1.0f, depth[1] = 1.02f, depth[512] = 2.0f, depth[513] = 0.0f;
  const std::vector<PyramidLevel> cpu = build_pyramid(depth, scene.cameras);
  EXPECT_FLOAT_EQ(cpu[1].depth_m[0], 1.01f);
}

TEST_F(Pyramid, NormalsOfAPlaneFacingTheCameraPointAtIt) {
  const test::TrackScene scene = test::TrackScene::create(context());
  const test::Shape plane = test::make_plane(1.0f, 40);
  const std::vector<float> depth = scene.render_depth(plane, test::pose(0, 0, 1.0, 0, 0, 0));
  const std::vector<PyramidLevel> cpu = build_pyramid(depth, scene.cameras);
  const PyramidLevel& l0 = cpu[0];
  const std::size_t centre = 256 * 512 + 256;
  ASSERT_EQ(l0.normals[centre].w(), 1.0f);
  EXPECT_NEAR(l0.normals[centre].z(), -1.0f, 1e-3f);
}

}  // namespace
}  // namespace vkloco::track
