#include "vkloco/io/trajectory.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "vkloco/files/files.hpp"
#include "text_lines.hpp"
#include "vkloco/error.hpp"

namespace vkloco::io {
namespace {

// Pose files store rotations to 17 digits or rounded to six decimals (about 1e-6).
constexpr double kRotationTolerance = 1e-5;
constexpr const char* kTumFormat = "timestamp tx ty tz qx qy qz qw";
constexpr const char* kObjectFormat = "timestamp name tx ty tz qx qy qz qw";

void require_no_white_space(const std::string& name) {
  if (name.empty() || name.find_first_of(" \t\r\n") != std::string::npos || name.front() == '#') {
    throw Error("object name '" + name + "' must be non-empty, without white space and not start with '#'");
  }
}

}  // namespace

std::vector<StampedPose> read_tum_trajectory(const std::filesystem::path& path) {
  const TextFile file = TextFile::read(path);
  std::vector<StampedPose> poses;
  for (const TextLine& line : file.lines()) {
    file.require_fields(line, 8, kTumFormat);
    const double t = file.number(line, 0);
    if (!poses.empty() && !(t > poses.back().timestamp_s)) {
      file.fail(line, "timestamp " + line.fields[0] + " does not increase");
    }
    poses.push_back({t, file.tum_pose(line, 1)});
  }
  return poses;
}

void write_tum_trajectory(const std::filesystem::path& path, std::span<const StampedPose> poses,
                          const std::string& frames) {
  std::string text = "# " + frames + "\n# " + kTumFormat + "\n";
  for (const StampedPose& p : poses) {
    text += timestamp_text(p.timestamp_s) + " " + tum_pose_text(p.pose) + "\n";
  }
  files::write_file_atomically(path, text);
}

std::vector<StampedObjectPose> read_object_poses(const std::filesystem::path& path) {
  const TextFile file = TextFile::read(path);
  std::vector<StampedObjectPose> poses;
  for (const TextLine& line : file.lines()) {
    file.require_fields(line, 9, kObjectFormat);
    const double t = file.number(line, 0);
    if (!poses.empty() && t < poses.back().timestamp_s) {
      file.fail(line, "timestamp " + line.fields[0] + " is earlier than the line before");
    }
    poses.push_back({t, line.fields[1], file.tum_pose(line, 2)});
  }
  return poses;
}

void write_object_poses(const std::filesystem::path& path, std::span<const StampedObjectPose> poses) {
  std::string text = std::string("# each object in the depth camera (c_T_o)\n# ") + kObjectFormat + "\n";
  for (const StampedObjectPose& p : poses) {
    require_no_white_space(p.name);
    text += timestamp_text(p.timestamp_s) + " " + p.name + " " + tum_pose_text(p.c_T_o) + "\n";
  }
  files::write_file_atomically(path, text);
}

Eigen::Isometry3d read_pose_file(const std::filesystem::path& path) {
  const TextFile file = TextFile::read(path);
  std::vector<double> values;
  for (const TextLine& line : file.lines()) {
    for (std::size_t i = 0; i < line.fields.size(); ++i) {
      if (values.size() == 16) file.fail(line, "a pose file has 16 numbers (a row-major 4x4 matrix), found more");
      values.push_back(file.number(line, i));
    }
  }
  if (values.size() != 16) {
    throw Error(path.string() + ": a pose file has 16 numbers (a row-major 4x4 matrix), got " +
                std::to_string(values.size()));
  }
  const Eigen::Matrix4d m = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(values.data());
  if (m.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
    throw Error(path.string() + ": the last row of the pose must be 0 0 0 1");
  }
  const Eigen::Matrix3d rotation = m.topLeftCorner<3, 3>();
  const double orthonormality_error =
      (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(orthonormality_error <= kRotationTolerance) || !(rotation.determinant() > 0.0)) {
    char detail[96];
    std::snprintf(detail, sizeof detail, "|R^T R - I| = %.3g, det R = %.6g", orthonormality_error,
                  rotation.determinant());
    throw Error(path.string() + ": the pose's rotation must be orthonormal with det +1 (|R^T R - I| <= 1e-5), got " +
                detail);
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation;
  pose.translation() = m.topRightCorner<3, 1>();
  return pose;
}

void write_pose_file(const std::filesystem::path& path, const Eigen::Isometry3d& pose) {
  std::string text;
  const Eigen::Matrix4d m = pose.matrix();
  for (int r = 0; r < 4; ++r) {
    char line[160];
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g %.17g\n", m(r, 0), m(r, 1), m(r, 2), m(r, 3));
    text += line;
  }
  files::write_file_atomically(path, text);
}

std::vector<Eigen::Isometry3d> read_redwood_log(const std::filesystem::path& file) {
  const std::string path = file.string();
  std::ifstream in(file);
  if (!in) throw Error(path + ": no such trajectory file");
  std::vector<Eigen::Isometry3d> poses;
  std::string line;
  int line_number = 0;
  const auto next_line = [&]() -> bool {
    while (std::getline(in, line)) {
      ++line_number;
      if (line.find_first_not_of(" \t\r") != std::string::npos) return true;
    }
    return false;
  };
  while (next_line()) {
    std::istringstream header(line);
    long frame = 0, again = 0, next = 0;
    if (!(header >> frame >> again >> next)) {
      throw Error(path + ":" + std::to_string(line_number) + ": expected a header of three integers, got '" + line + "'");
    }
    if (frame != long(poses.size())) {
      throw Error(path + ":" + std::to_string(line_number) + ": expected frame " + std::to_string(poses.size()) +
                  ", got " + std::to_string(frame));
    }
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r) {
      if (!next_line()) throw Error(path + ": the file ends inside the matrix of frame " + std::to_string(frame));
      std::istringstream row(line);
      for (int c = 0; c < 4; ++c) {
        if (!(row >> m(r, c))) {
          throw Error(path + ":" + std::to_string(line_number) + ": expected 4 numbers of a matrix row, got '" + line + "'");
        }
      }
    }
    // The rotation as written (8 decimals) is orthonormal to about 1e-8; the nearest rotation.
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = Eigen::Quaterniond(Eigen::Matrix3d(m.topLeftCorner<3, 3>())).normalized().toRotationMatrix();
    pose.translation() = m.topRightCorner<3, 1>();
    poses.push_back(pose);
  }
  if (poses.empty()) throw Error(path + ": no poses in the trajectory file");
  return poses;
}

}  // namespace vkloco::io
