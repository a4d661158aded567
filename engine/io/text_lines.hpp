#pragma once
// The line-oriented text files of a sequence folder (depth.txt, rgb.txt, TUM trajectories,
// objects.txt, pose files): `#` comments and blank lines are skipped, fields are separated
// by white space, and every error names the file and the line.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

namespace vkloco::io {

// One non-comment line split into fields.
struct TextLine {
  int number = 0;  // 1-based line number in the file
  std::vector<std::string> fields;
};

class TextFile {
 public:
  // Reads and splits the file; vkloco::Error when it is missing or unreadable.
  static TextFile read(const std::filesystem::path& path);

  const std::vector<TextLine>& lines() const { return lines_; }

  // "<file>:<line>: <message>", the form of every error about a line.
  [[noreturn]] void fail(const TextLine& line, const std::string& message) const;

  // Throws unless the line has exactly `count` fields, quoting `format`.
  void require_fields(const TextLine& line, std::size_t count, std::string_view format) const;

  // Field `index` as a finite number, or an error quoting it.
  double number(const TextLine& line, std::size_t index) const;

  // A pose from fields first..first+6 (tx ty tz qx qy qz qw); the quaternion must have
  // unit norm to within 1e-2 (files round it) and is then normalized.
  Eigen::Isometry3d tum_pose(const TextLine& line, std::size_t first) const;

 private:
  std::filesystem::path path_;
  std::vector<TextLine> lines_;
};

// Fixed-point text for timestamps (TUM writes microseconds) and %.9g for pose values:
// both read back to within what the formats promise.
std::string timestamp_text(double timestamp_s);
std::string tum_pose_text(const Eigen::Isometry3d& pose);

}  // namespace vkloco::io
