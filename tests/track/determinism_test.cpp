// One answer per device: the tracker's poses do not depend on how many threads lavapipe
// runs (LP_NUM_THREADS), since the reductions' subgroup size is pinned and their
// workgroup count is a function of the device only (gpu::Context::grid_stride_groups).
// LP_NUM_THREADS is read when the driver starts, so each thread count runs in a child
// process of this test binary, which writes its poses' bytes to a file.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "support/gpu_fixture.hpp"
#include "support/shapes.hpp"
#include "support/track_scenes.hpp"
#include "vkloco/render/ray_caster.hpp"
#include "vkloco/track/tracker.hpp"

namespace vkloco::track {
namespace {

constexpr const char* kOutputVariable = "VKLOCO_TEST_POSES_OUT";

// A box on a floor, seen by the WFOV camera, moving 1 cm and 1 deg per frame.
std::vector<std::vector<std::uint16_t>> ray_cast_frames(const test::TrackScene& scene, const test::Shape& box,
                                                        const std::vector<Eigen::Isometry3d>& poses) {
  const test::Shape floor = test::make_plane(3.0f, 1);
  const std::vector<render::TriangleMesh> meshes{{box.positions, box.indices}, {floor.positions, floor.indices}};
  std::vector<std::vector<std::uint16_t>> frames;
  for (const Eigen::Isometry3d& c_T_o : poses) {
    const std::vector<render::MeshInstance> instances{
        {.mesh = 0, .c_T_o = c_T_o, .object_id = 1},
        {.mesh = 1, .c_T_o = test::pose(0, 0.2, 1.0, 90, 0, 0), .object_id = 2}};
    const render::DepthFrame frame = render::ray_cast(scene.cameras.rays(0), meshes, instances);
    std::vector<std::uint16_t> depth(frame.depth_m.size());
    for (std::size_t i = 0; i < depth.size(); ++i) depth[i] = std::uint16_t(std::lround(frame.depth_m[i] * 1000.0f));
    frames.push_back(std::move(depth));
  }
  return frames;
}

// Run by the parent in a child process with LP_NUM_THREADS set: tracks the frames and
// writes every pose's 16 doubles to the file that kOutputVariable names.
using TrackerDeterminismRun = test::GpuTest;

TEST_F(TrackerDeterminismRun, WritesThePosesOfOneRun) {
  const char* out = std::getenv(kOutputVariable);
  if (out == nullptr) GTEST_SKIP() << "run by TrackerDeterminism.SamePosesBitForBitWithOneTwoAndFourThreads";
  const gpu::Context& context = this->context();
  const test::TrackScene scene = test::TrackScene::create(context);
  const test::Shape box = test::make_box({0.3f, 0.2f, 0.25f}, 8);
  std::vector<Eigen::Isometry3d> truth;
  for (int f = 0; f < 4; ++f) truth.push_back(test::pose(0.01 * f, 0.05, 0.9, 20 + f, 30, 5));
  const std::vector<std::vector<std::uint16_t>> frames = ray_cast_frames(scene, box, truth);
  Tracker tracker = Tracker::create(context, scene.intrinsics);
  mesh::Mesh model;
  model.positions = box.positions;
  model.indices = box.indices;
  const ObjectId id = tracker.add_object(model, "box");
  tracker.initialize(id, test::pose(0.005, 0.055, 0.905, 19, 31, 5));
  std::ofstream file(out, std::ios::binary);
  for (const std::vector<std::uint16_t>& frame : frames) {
    tracker.track(frame, 0.001);
    const Eigen::Matrix4d m = tracker.estimate(id).c_T_o.matrix();
    file.write(reinterpret_cast<const char*>(m.data()), sizeof(double) * 16);
  }
  ASSERT_TRUE(file.good());
}

std::string poses_with_threads(int threads, const std::filesystem::path& out) {
  const pid_t child = fork();
  if (child == 0) {
    setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
    setenv(kOutputVariable, out.c_str(), 1);
    execl("/proc/self/exe", "determinism_child", "--gtest_filter=TrackerDeterminismRun.WritesThePosesOfOneRun",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << threads << " threads: the child failed";
  std::ifstream file(out, std::ios::binary);
  return {std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
}

TEST(TrackerDeterminism, SamePosesBitForBitWithOneTwoAndFourThreads) {
  if (std::getenv(kOutputVariable) != nullptr) GTEST_SKIP() << "inside a child run";
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / ("vkloco_determinism_" + std::to_string(getpid()));
  std::filesystem::create_directories(folder);
  const std::string one = poses_with_threads(1, folder / "1.bin");
  const std::string two = poses_with_threads(2, folder / "2.bin");
  const std::string four = poses_with_threads(4, folder / "4.bin");
  std::filesystem::remove_all(folder);
  ASSERT_EQ(one.size(), 4 * 16 * sizeof(double));
  EXPECT_TRUE(one == two) << "1 and 2 threads differ";
  EXPECT_TRUE(one == four) << "1 and 4 threads differ";
}

}  // namespace
}  // namespace vkloco::track
