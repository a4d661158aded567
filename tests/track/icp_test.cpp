// One ICP step on the GPU against its CPU reference, the solve, and convergence of the
// coarse-to-fine loop on distorted renders.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "support/gpu_fixture.hpp"
#include "support/shapes.hpp"
#include "support/track_scenes.hpp"
#include "track/gpu_icp.hpp"
#include "track_layout.h"
#include "track/icp.hpp"

namespace vkloco::track {
namespace {

using Icp = test::GpuTest;

struct TwoFrames {
  std::vector<float> model_depth;     // rendered at the guess
  std::vector<float> captured_depth;  // rendered at the truth
};

TwoFrames render_pair(const test::TrackScene& scene, const test::Shape& shape,
                      const Eigen::Isometry3d& guess, const Eigen::Isometry3d& truth) {
  return {scene.render_depth(shape, guess), scene.render_depth(shape, truth)};
}

TEST_F(Icp, GpuStepMatchesTheCpuReferenceAtEveryLevel) {
  const test::TrackScene scene = test::TrackScene::create(context());
  const test::Shape box = test::make_box({0.4f, 0.3f, 0.35f}, 12);
  const Eigen::Isometry3d truth = test::pose(0.1, -0.05, 0.9, 25, 35, 5);
  const Eigen::Isometry3d guess = test::pose(0.115, -0.04, 0.91, 26, 33, 6);
  const TwoFrames frames = render_pair(scene, box, guess, truth);
  const PyramidKernels pyramid_kernels = PyramidKernels::create(context());
  GpuPyramid model = GpuPyramid::create(context(), pyramid_kernels, scene.cameras);
  GpuPyramid captured = GpuPyramid::create(context(), pyramid_kernels, scene.cameras);
  model.depth(0).upload_span(std::span<const float>(frames.model_depth));
  captured.depth(0).upload_span(std::span<const float>(frames.captured_depth));
  const IcpKernels kernels = IcpKernels::create(context());
  const gpu::Buffer results = gpu::Buffer::create(context(), ICP_RESULT_FLOATS * sizeof(float), gpu::BufferKind::readback);
  GpuIcp icp = GpuIcp::create(context(), kernels, scene.cameras, model, captured, results, 0);
  // The model's pixels gathered from a rectangle that cuts through the box: the steps must
  // see exactly the pixels inside it.
  const PixelRect model_rect0{120, 90, 300, 330};
  gpu::CommandStream stream = gpu::CommandStream::create(context());
  stream.begin();
  model.record(stream);
  captured.record(stream);
  icp.record_model_points(stream, model_rect0);
  stream.submit_and_wait();
  const PyramidLevel model0 = model.download(0);
  int expected_pixels = 0;
  for (int y = model_rect0.y0; y < model_rect0.y1; ++y) {
    for (int x = model_rect0.x0; x < model_rect0.x1; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(model0.width) + std::size_t(x);
      expected_pixels += model0.vertices[i].w() != 0.0f && model0.normals[i].w() != 0.0f ? 1 : 0;
    }
  }
  EXPECT_GT(expected_pixels, 1000);
  EXPECT_EQ(icp.model_pixels(), expected_pixels);
  const Eigen::Isometry3d step = test::pose(0.002, -0.001, 0.003, 0.3, -0.2, 0.1);
  for (int l = 0; l < 3; ++l) {
    SCOPED_TRACE(l);
    const camera::Intrinsics& at = scene.cameras.intrinsics(l);
    const PixelRect all{0, 0, at.width, at.height};
    const PixelRect rect = level_rect(model_rect0, l, at.width, at.height);
    icp.set_frame(l, all, {});
    icp.set_step(step, IcpOptions{}.robust_min_scale_m, true);
    stream.begin();
    icp.record(stream, l);
    stream.submit_and_wait();
    const IcpStep gpu = icp.step();
    const IcpStep cpu = associate_and_reduce(model.download(l), captured.download(l), at, step, rect, all, {});
    const IcpSums& gpu_sums = gpu.sums;
    const IcpSums& cpu_sums = cpu.sums;
    EXPECT_GT(cpu_sums[28], 100.0f);
    // The data-driven scale: the same histogram's median, up to the float rounding of
    // a residual that falls on a bin's edge.
    EXPECT_GT(cpu.robust_scale_m, IcpOptions{}.robust_min_scale_m);
    EXPECT_NEAR(gpu.robust_scale_m, cpu.robust_scale_m, 1e-3 * cpu.robust_scale_m);
    // Rounding of a projected pixel or a gate may flip a handful of correspondences.
    EXPECT_NEAR(gpu_sums[28], cpu_sums[28], 2e-3 * cpu_sums[28]);
    for (int k = 0; k < 28; ++k) {
      const float scale = std::max(std::abs(cpu_sums[std::size_t(k)]), 1e-3f * cpu_sums[28]);
      EXPECT_NEAR(gpu_sums[std::size_t(k)], cpu_sums[std::size_t(k)], 5e-3 * scale) << "sum " << k;
    }
  }
}

// One full-frame step at level 0 between two renders of a box 1 cm and 1 deg apart,
// recorded with the pyramids and the gathering of the model's pixels.
struct FullFrameStep {
  explicit FullFrameStep(const gpu::Context& context)
      : scene(test::TrackScene::create(context)),
        pyramid_kernels(PyramidKernels::create(context)),
        model(GpuPyramid::create(context, pyramid_kernels, scene.cameras)),
        captured(GpuPyramid::create(context, pyramid_kernels, scene.cameras)),
        kernels(IcpKernels::create(context)),
        results(gpu::Buffer::create(context, ICP_RESULT_FLOATS * sizeof(float), gpu::BufferKind::readback)),
        icp(GpuIcp::create(context, kernels, scene.cameras, model, captured, results, 0)),
        stream(gpu::CommandStream::create(context)) {
    const test::Shape box = test::make_box({0.4f, 0.3f, 0.35f}, 12);
    const TwoFrames frames = render_pair(scene, box, test::pose(0.1, 0, 1.0, 20, 30, 0), test::pose(0.11, 0, 1.0, 21, 31, 0));
    model.depth(0).upload_span(std::span<const float>(frames.model_depth));
    captured.depth(0).upload_span(std::span<const float>(frames.captured_depth));
    stream.begin();
    model.record(stream);
    captured.record(stream);
    icp.record_model_points(stream, kAll);
    stream.barrier(gpu::Stage::compute, gpu::Stage::compute);
    icp.record(stream, 0);
  }
  static constexpr PixelRect kAll{0, 0, 512, 512};
  test::TrackScene scene;
  PyramidKernels pyramid_kernels;
  GpuPyramid model, captured;
  IcpKernels kernels;
  gpu::Buffer results;
  GpuIcp icp;
  gpu::CommandStream stream;
};

TEST_F(Icp, AFixedRobustScaleIsTheOneTheStepUses) {
  FullFrameStep f(context());
  const IcpOptions fixed{.robust = RobustKernel::huber, .robust_scale_m = 0.004};
  f.icp.set_frame(0, FullFrameStep::kAll, fixed);
  f.icp.set_step(Eigen::Isometry3d::Identity(), fixed.robust_min_scale_m, true);
  f.stream.submit_and_wait();
  EXPECT_FLOAT_EQ(float(f.icp.step().robust_scale_m), 0.004f);
  const IcpStep cpu = associate_and_reduce(f.model.download(0), f.captured.download(0), f.scene.cameras.intrinsics(0),
                                           Eigen::Isometry3d::Identity(), FullFrameStep::kAll, FullFrameStep::kAll, fixed);
  EXPECT_DOUBLE_EQ(cpu.robust_scale_m, 0.004);
  EXPECT_NEAR(f.icp.step().sums[21], cpu.sums[21], 5e-3 * std::abs(cpu.sums[21]) + 1e-3);
}

TEST(IcpScale, HistogramQuantilesAreWithinABinOfTheTrueOnes) {
  // Residuals over five decades, as a step far from and one near the minimum give them.
  std::vector<double> abs_r;
  for (int i = 1; i <= 999; ++i) abs_r.push_back(2e-6 * std::pow(1.012, i));
  std::vector<double> sorted = abs_r;
  std::nth_element(sorted.begin(), sorted.begin() + 499, sorted.end());
  const double truth = sorted[499];
  EXPECT_NEAR(histogram_quantile(abs_r, 0.5), truth, 0.1 * truth);
  std::nth_element(sorted.begin(), sorted.begin() + 799, sorted.end());
  EXPECT_NEAR(histogram_quantile(abs_r, 0.8), sorted[799], 0.1 * sorted[799]);
  EXPECT_EQ(histogram_quantile({}, 0.5), 0.0);
  // Exact zeros (a render compared with itself) fall into the first bin: far below 1 um.
  const std::vector<double> zeros(100, 0.0);
  EXPECT_LT(histogram_quantile(zeros, 0.5), 1e-6);
}

TEST(IcpScale, TukeyAndHuberFactorsAreTheirNinetyFivePercentEfficiencyConstants) {
  EXPECT_DOUBLE_EQ(robust_kernel_factor(RobustKernel::tukey), 4.6851);
  EXPECT_DOUBLE_EQ(robust_kernel_factor(RobustKernel::huber), 1.345);
  EXPECT_DOUBLE_EQ(robust_kernel_factor(RobustKernel::none), 0.0);
}

TEST_F(Icp, TheSameStepIsBitIdenticalWhenRunAgain) {
  FullFrameStep f(context());
  f.icp.set_frame(0, FullFrameStep::kAll, {});
  f.icp.set_step(Eigen::Isometry3d::Identity(), IcpOptions{}.robust_min_scale_m, true);
  f.stream.submit_and_wait();
  const IcpSums first = f.icp.step().sums;
  for (int run = 0; run < 5; ++run) {
    f.stream.submit_and_wait();
    EXPECT_EQ(std::memcmp(f.icp.step().sums.data(), first.data(), sizeof first), 0) << run;
  }
}

TEST_F(Icp, ConstraintRatioIsNearZeroForAPlaneAndClearForABox) {
  const test::TrackScene scene = test::TrackScene::create(context());
  const auto ratio_of = [&](const test::Shape& shape, const Eigen::Isometry3d& pose, double radius_m) {
    const std::vector<PyramidLevel> levels = build_pyramid(scene.render_depth(shape, pose), scene.cameras);
    const PixelRect all{0, 0, levels[0].width, levels[0].height};
    const IcpSums sums = associate_and_reduce(levels[0], levels[0], scene.cameras.intrinsics(0),
                                              Eigen::Isometry3d::Identity(), all, all, {}).sums;
    return constraint_ratio(to_normal_equations(sums), pose.translation(), radius_m);
  };
  // A plane leaves two translations and a rotation free; a box pins all six, near or far.
  EXPECT_LT(ratio_of(test::make_plane(0.8f, 20), test::pose(0, 0, 1.0, 10, 20, 0), 0.57), 1e-4);
  const test::Shape box = test::make_box({0.4f, 0.3f, 0.35f}, 12);
  EXPECT_GT(ratio_of(box, test::pose(0.1, -0.05, 0.9, 25, 35, 5), 0.31), 0.02);
  EXPECT_GT(ratio_of(box, test::pose(0.3, -0.1, 2.5, 25, 35, 5), 0.31), 0.02);
}

TEST_F(Icp, ConstraintRatioLeavesOutTheRollOfABodyOfRevolutionAboutItsAxisWhenAsked) {
  const test::TrackScene scene = test::TrackScene::create(context());
  // A drum seen from ahead and above: its mantle and one end pin five directions, nothing
  // pins its roll about its own axis.
  const test::Shape drum = test::make_cylinder(0.3f, 0.4f, 128, 8);
  const Eigen::Isometry3d pose = test::pose(0.05, 0.0, 1.2, 40, 0, 10);
  const std::vector<PyramidLevel> levels = build_pyramid(scene.render_depth(drum, pose), scene.cameras);
  const PixelRect all{0, 0, levels[0].width, levels[0].height};
  const NormalEquations equations = to_normal_equations(
      associate_and_reduce(levels[0], levels[0], scene.cameras.intrinsics(0), Eigen::Isometry3d::Identity(), all, all, {})
          .sums);
  const double radius_m = std::hypot(0.3, 0.2);
  const double all_six = constraint_ratio(equations, pose.translation(), radius_m);
  const Eigen::Vector3d axis_c = pose.linear() * Eigen::Vector3d::UnitY();
  const double without_roll = constraint_ratio(equations, pose.translation(), radius_m, axis_c);
  EXPECT_LT(all_six, 1e-3);
  EXPECT_GT(without_roll, 0.005);
  // Leaving out a rotation across the axis does not help: the roll is still in what remains.
  const Eigen::Vector3d across_c = axis_c.cross(Eigen::Vector3d::UnitZ()).normalized();
  EXPECT_LT(constraint_ratio(equations, pose.translation(), radius_m, across_c), 1e-3);
}

TEST(IcpSolve, Se3ExpOfASmallTwistIsARigidMotion) {
  Eigen::Matrix<double, 6, 1> xi;
  xi << 0.01, -0.02, 0.03, 0.1, -0.05, 0.2;
  const Eigen::Isometry3d T = se3_exp(xi);
  EXPECT_NEAR((T.linear().transpose() * T.linear() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(T.linear()).angle(), xi.tail<3>().norm(), 1e-12);
}

TEST(IcpSolve, TooFewCorrespondencesOrASingularSystemGiveNoStep) {
  NormalEquations e;
  e.count = 3;
  EXPECT_FALSE(solve_increment(e));
  e.count = 1000;  // JtJ all zero: singular
  EXPECT_FALSE(solve_increment(e));
}

}  // namespace
}  // namespace vkloco::track
