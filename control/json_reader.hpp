#pragma once
// Reading the controller's JSON files (robot profiles, missions) with errors that name the
// file and the key by its path from the document's root ("hrp5p.json: push_length_m must
// be > 0, got -0.3"), the way the calibration reader does for engine/camera. Private to
// vkloco::control.

#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vkloco::control::json_reader {

// The document in `file` (`what` names the kind of file in the errors). vkloco::Error
// naming the file when it cannot be read, and the line when it is not JSON (quoting it,
// so that a NaN or Infinity, which JSON lacks, shows its key), a number is beyond double's
// range, or an object has a key twice.
nlohmann::json read_document(const std::filesystem::path& file, std::string_view what);

// A value of a document and its path ("start.draw.clearance_m", "waypoints[2]"). The
// accessors check the type and range and throw vkloco::Error "<file>: <path> must be
// <expected>, got <value>".
class Field {
 public:
  Field(const nlohmann::json& value, std::filesystem::path file, std::string path);

  const std::string& path() const { return path_; }
  const nlohmann::json& value() const { return *value_; }

  // This object's member `key`; an error naming it when this is not an object or it is
  // absent.
  Field member(std::string_view key) const;
  std::optional<Field> optional_member(std::string_view key) const;
  // An error naming the first member not in `known` (and listing the known ones).
  void require_only(std::initializer_list<std::string_view> known) const;
  // An error unless exactly one of `choices` is a member; returns it.
  std::string_view require_one_of(std::initializer_list<std::string_view> choices) const;

  double number() const;  // finite
  double number_within(double min, double max) const;
  // In (0, max].
  double positive_up_to(double max) const;
  int integer_within(int min, int max) const;
  bool boolean() const;
  std::string string() const;  // non-empty
  // A JSON array of exactly `count` finite numbers.
  std::vector<double> numbers(std::size_t count) const;
  Eigen::Vector2d vector2() const;
  Eigen::Vector3d vector3() const;
  // The elements of a JSON array (at least one).
  std::vector<Field> elements() const;

  // "<file>: <path> <problem>".
  [[noreturn]] void fail(std::string_view problem) const;

 private:
  std::string child(std::string_view key) const;

  const nlohmann::json* value_;
  std::filesystem::path file_;
  std::string path_;
};

// How a JSON value reads in an error message ("the string \"x\"", "-0.3", "an object").
std::string describe(const nlohmann::json& value);

}  // namespace vkloco::control::json_reader
