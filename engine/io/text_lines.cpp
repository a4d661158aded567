#include "text_lines.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "vkloco/files/files.hpp"
#include "vkloco/error.hpp"

namespace vkloco::io {
namespace {

std::vector<std::string> split_fields(std::string_view line) {
  std::vector<std::string> fields;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) fields.emplace_back(line.substr(start, i - start));
  }
  return fields;
}

}  // namespace

TextFile TextFile::read(const std::filesystem::path& path) {
  TextFile file;
  file.path_ = path;
  const std::string bytes = files::read_file_bytes(path);
  std::istringstream stream(bytes);
  std::string line;
  for (int number = 1; std::getline(stream, line); ++number) {
    std::vector<std::string> fields = split_fields(line);
    if (fields.empty() || fields.front().front() == '#') continue;
    file.lines_.push_back({number, std::move(fields)});
  }
  return file;
}

void TextFile::fail(const TextLine& line, const std::string& message) const {
  throw Error(path_.string() + ":" + std::to_string(line.number) + ": " + message);
}

void TextFile::require_fields(const TextLine& line, std::size_t count, std::string_view format) const {
  if (line.fields.size() != count) {
    fail(line, "expected " + std::to_string(count) + " fields '" + std::string(format) + "', got " +
                   std::to_string(line.fields.size()));
  }
}

double TextFile::number(const TextLine& line, std::size_t index) const {
  const std::string& text = line.fields[index];
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
    fail(line, "field " + std::to_string(index + 1) + " must be a finite number, got '" + text + "'");
  }
  return value;
}

Eigen::Isometry3d TextFile::tum_pose(const TextLine& line, std::size_t first) const {
  const Eigen::Vector3d t(number(line, first), number(line, first + 1), number(line, first + 2));
  Eigen::Quaterniond q(number(line, first + 6), number(line, first + 3), number(line, first + 4),
                       number(line, first + 5));
  if (std::abs(q.norm() - 1.0) > 1e-2) {
    char norm[32];
    std::snprintf(norm, sizeof norm, "%.6g", q.norm());
    fail(line, "the quaternion qx qy qz qw must have unit length, got length " + std::string(norm));
  }
  q.normalize();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.toRotationMatrix();
  pose.translation() = t;
  return pose;
}

std::string timestamp_text(double timestamp_s) {
  char text[48];
  std::snprintf(text, sizeof text, "%.6f", timestamp_s);
  return text;
}

std::string tum_pose_text(const Eigen::Isometry3d& pose) {
  const Eigen::Vector3d t = pose.translation();
  const Eigen::Quaterniond q(pose.rotation());
  char text[256];
  std::snprintf(text, sizeof text, "%.9g %.9g %.9g %.9g %.9g %.9g %.9g", t.x(), t.y(), t.z(), q.x(),
                q.y(), q.z(), q.w());
  return text;
}

}  // namespace vkloco::io
