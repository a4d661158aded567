#pragma once
// Reading JSON documents with errors that name the offending value by its path from the
// document root ("depth.k must have 6 numbers, got 5"); shared by calibration.json and
// the Azure Kinect import.

#include <cstddef>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "vkloco/error.hpp"

namespace vkloco::camera {

// The document in `path`. Throws vkloco::Error naming the file when it cannot be read,
// and the line, column and JSON path where it is malformed; a number beyond the range
// of double (1e400) is malformed, since JSON has no infinity. A key that appears twice
// in an object is an error, never a silent choice of one of them.
nlohmann::json read_json_file(const std::filesystem::path& path);

// Runs `read` and prefixes the message of any vkloco::Error with "<path>: ", so that the
// field-level checks need not know the file name.
template <typename Read>
auto with_file_name(const std::filesystem::path& path, Read&& read) {
  try {
    return read();
  } catch (const Error& error) {
    throw Error(path.string() + ": " + error.what());
  }
}

// A value inside a document and its path from the root. Accessors check the type and
// throw vkloco::Error naming the path and what was expected.
class JsonField {
 public:
  JsonField(const nlohmann::json& value, std::string path);

  const std::string& path() const { return path_; }

  // The member `key` of this object; an error if this is not an object or it is missing.
  JsonField member(std::string_view key) const;

  // The member `key` of this object, or nullopt if it is absent.
  std::optional<JsonField> optional_member(std::string_view key) const;

  // An error naming the first member of this object that is not in `known`.
  void require_known_members(std::initializer_list<std::string_view> known) const;

  double number() const;
  int integer() const;
  std::string string() const;

  // Exactly `count` numbers of a JSON array.
  std::vector<double> numbers(std::size_t count) const;

  // The elements of a JSON array of exactly `count` elements; `noun` names them in the
  // error ("must have 4 rows, got 3").
  std::vector<JsonField> elements(std::size_t count, std::string_view noun) const;

  // All elements of a JSON array.
  std::vector<JsonField> elements() const;

  // An error "<path> must be <expected>, got <this value>".
  [[noreturn]] void fail(std::string_view expected) const;

 private:
  const nlohmann::json& object() const;
  const nlohmann::json& array() const;

  const nlohmann::json* value_;
  std::string path_;
};

}  // namespace vkloco::camera
