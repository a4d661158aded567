#pragma once
// Poses in text files: TUM trajectories (`timestamp tx ty tz qx qy qz qw`, camera in
// world for groundtruth.txt), the sequence folder's objects.txt (`timestamp name tx ty tz
// qx qy qz qw`, each object in the depth camera) and pose files (16 numbers, a row-major
// 4x4 matrix). `#` lines are comments.

#include <Eigen/Geometry>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace vkloco::io {

// A timestamped pose: a TUM trajectory line.
struct StampedPose {
  double timestamp_s = 0.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

// A timestamped pose of a named object: an objects.txt line.
struct StampedObjectPose {
  double timestamp_s = 0.0;
  std::string name;  // no white space
  Eigen::Isometry3d c_T_o = Eigen::Isometry3d::Identity();
};

// Reads a TUM trajectory. Throws vkloco::Error naming the file and line for a wrong field
// count, a non-number, a quaternion that is not of unit length (to 1e-2; it is then
// normalized) or a timestamp that does not increase.
std::vector<StampedPose> read_tum_trajectory(const std::filesystem::path& path);

// Writes a TUM trajectory atomically, with a `#` header line naming the pose's frames
// (e.g. "camera in world").
void write_tum_trajectory(const std::filesystem::path& path, std::span<const StampedPose> poses,
                          const std::string& frames = "pose");

// objects.txt; timestamps must not decrease (several objects share one).
std::vector<StampedObjectPose> read_object_poses(const std::filesystem::path& path);
// Writes objects.txt atomically; vkloco::Error naming the file.
void write_object_poses(const std::filesystem::path& path, std::span<const StampedObjectPose> poses);

// A pose file: 16 numbers (any line breaks), a row-major 4x4 rigid transform whose last
// row is 0 0 0 1 and whose rotation is orthonormal (to 1e-5).
Eigen::Isometry3d read_pose_file(const std::filesystem::path& path);
// Writes a pose file (16 numbers, row-major) atomically; vkloco::Error naming the file.
void write_pose_file(const std::filesystem::path& path, const Eigen::Isometry3d& pose);

// A Redwood / Open3D .log trajectory: per frame a line of three integers (frame, frame,
// next) and the 4x4 world_T_camera, row by row; rotations made orthonormal. Throws
// vkloco::Error naming the file and line for a missing file, a frame out of order, a
// short matrix, a non-number or no poses at all.
std::vector<Eigen::Isometry3d> read_redwood_log(const std::filesystem::path& path);

}  // namespace vkloco::io
