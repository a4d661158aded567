// Fuzz target: the pose files of engine/io/trajectory.hpp on the same bytes: a TUM
// trajectory (groundtruth.txt, the tracker's output), objects.txt, a pose file (16 numbers)
// and a Redwood / Open3D .log. Their seeds share one corpus, so that each reader also sees
// its neighbours' formats.

#include <cstddef>
#include <cstdint>
#include <string>

#include "checks.hpp"
#include "fuzz_support.hpp"
#include "vkloco/io/trajectory.hpp"

namespace {

using vkloco::fuzz::require;
using vkloco::fuzz::require_rigid;

void require_increasing(double previous, double next, bool strictly) {
  require(std::isfinite(next), "a timestamp that is not finite");
  require(strictly ? next > previous : next >= previous, "timestamps that go back");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace io = vkloco::io;
  const auto path = vkloco::fuzz::write_input("trajectory.txt", data, size);
  vkloco::fuzz::returns_or_throws_error([&] {
    double previous = -INFINITY;
    for (const io::StampedPose& pose : io::read_tum_trajectory(path)) {
      require_increasing(previous, pose.timestamp_s, true);
      require_rigid(pose.pose, "a TUM pose");
      previous = pose.timestamp_s;
    }
  });
  vkloco::fuzz::returns_or_throws_error([&] {
    double previous = -INFINITY;
    for (const io::StampedObjectPose& pose : io::read_object_poses(path)) {
      require_increasing(previous, pose.timestamp_s, false);
      require(!pose.name.empty() && pose.name.find_first_of(" \t\r\n\v\f") == std::string::npos,
              "an object name that is empty or holds white space");
      require_rigid(pose.c_T_o, "an object pose");
      previous = pose.timestamp_s;
    }
  });
  vkloco::fuzz::returns_or_throws_error(
      [&] { require_rigid(io::read_pose_file(path), "a pose file's pose"); });
  vkloco::fuzz::returns_or_throws_error([&] {
    const auto poses = io::read_redwood_log(path);
    require(!poses.empty(), "a Redwood log without poses");
    for (const auto& pose : poses) require_rigid(pose, "a Redwood log's pose");
  });
  return 0;
}
