#include "json_fields.hpp"

#include <cstdint>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "vkloco/number_text.hpp"

namespace vkloco::camera {
namespace {

using nlohmann::json;

std::string child_path(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string describe(const json& value) {
  switch (value.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return value.get<bool>() ? "true" : "false";
    case json::value_t::string:
      return "the string " + value.dump();
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
      return value.dump();
    case json::value_t::number_float:
      return number_text(value.get<double>());
    case json::value_t::array: {
      // Short arrays are quoted, so "must be [0, 0, 0, 1]" shows what was there instead.
      const std::string text = value.dump();
      if (text.size() <= 60) return text;
      return "an array of " + std::to_string(value.size()) + " elements";
    }
    case json::value_t::object:
      return "an object";
    default:
      return "a non-JSON value";
  }
}

// Follows nlohmann's parse events to know the JSON path of the value being parsed, so a
// parse error names the field (nlohmann reports only a byte position, and for a number
// out of range not even that).
class PathTracker {
 public:
  void on_event(json::parse_event_t event, const json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        levels_.push_back(Level{false, {}, 0, {}});
        break;
      case json::parse_event_t::array_start:
        levels_.push_back(Level{true, {}, 0, {}});
        break;
      case json::parse_event_t::key:
        on_key(parsed.get<std::string>());
        break;
      case json::parse_event_t::value:
        count_element();
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        levels_.pop_back();
        count_element();
        break;
    }
  }

  std::string path() const {
    std::string result;
    for (const Level& level : levels_) {
      if (level.is_array)
        result += "[" + std::to_string(level.next_index) + "]";
      else if (!level.key.empty())
        result = child_path(result, level.key);
    }
    return result;
  }

 private:
  struct Level {
    bool is_array;
    std::string key;
    std::size_t next_index;
    std::set<std::string> keys;
  };

  void on_key(std::string key) {
    Level& level = levels_.back();
    level.key = std::move(key);
    if (!level.keys.insert(level.key).second) throw Error(path() + " appears twice");
  }

  void count_element() {
    if (!levels_.empty() && levels_.back().is_array) ++levels_.back().next_index;
  }

  std::vector<Level> levels_;
};

// nlohmann's messages start with "[json.exception.parse_error.101] "; the id helps
// nobody who is fixing a file.
std::string without_exception_id(const std::string& message) {
  const std::size_t end = message.find("] ");
  return end == std::string::npos ? message : message.substr(end + 2);
}

// nlohmann reports an overflow as "number overflow parsing '1e400'".
std::string overflowing_literal(const std::string& message) {
  const std::size_t open = message.find('\'');
  const std::size_t close = message.rfind('\'');
  if (open == std::string::npos || close <= open) return "a number out of range";
  return message.substr(open + 1, close - open - 1);
}

std::string read_text(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) throw Error("no such file");
  if (std::filesystem::is_directory(path, error))
    throw Error("is a folder, expected a JSON file");
  std::ifstream stream(path, std::ios::binary);
  std::ostringstream text;
  text << stream.rdbuf();
  if (!stream) throw Error("cannot be read");
  return text.str();
}

json parse_with_paths(const std::string& text) {
  PathTracker tracker;
  const json::parser_callback_t follow = [&](int, json::parse_event_t event, json& parsed) {
    tracker.on_event(event, parsed);
    return true;
  };
  try {
    return json::parse(text, follow);
  } catch (const json::out_of_range& error) {
    throw Error(tracker.path() + " must be a finite number, got " +
                overflowing_literal(error.what()));
  } catch (const json::exception& error) {
    const std::string where = tracker.path();
    throw Error("malformed JSON" + (where.empty() ? "" : " near " + where) + ": " +
                without_exception_id(error.what()));
  }
}

}  // namespace

json read_json_file(const std::filesystem::path& path) {
  return with_file_name(path, [&] { return parse_with_paths(read_text(path)); });
}

JsonField::JsonField(const json& value, std::string path)
    : value_(&value), path_(std::move(path)) {}

void JsonField::fail(std::string_view expected) const {
  throw Error((path_.empty() ? std::string("the document") : path_) + " must be " +
              std::string(expected) + ", got " + describe(*value_));
}

const json& JsonField::object() const {
  if (!value_->is_object()) fail("an object");
  return *value_;
}

const json& JsonField::array() const {
  if (!value_->is_array()) fail("an array");
  return *value_;
}

JsonField JsonField::member(std::string_view key) const {
  const json& object = this->object();
  const auto found = object.find(key);
  if (found == object.end())
    throw Error(child_path(path_, key) + " is missing");
  return JsonField(*found, child_path(path_, key));
}

std::optional<JsonField> JsonField::optional_member(std::string_view key) const {
  const json& object = this->object();
  const auto found = object.find(key);
  if (found == object.end()) return std::nullopt;
  return JsonField(*found, child_path(path_, key));
}

void JsonField::require_known_members(std::initializer_list<std::string_view> known) const {
  for (const auto& [key, value] : object().items()) {
    bool is_known = false;
    for (std::string_view name : known) is_known = is_known || key == name;
    if (is_known) continue;
    std::string list;
    for (std::string_view name : known) list += (list.empty() ? "" : ", ") + std::string(name);
    throw Error(child_path(path_, key) + " is not a known field; expected only: " + list);
  }
}

double JsonField::number() const {
  if (!value_->is_number()) fail("a number");
  return value_->get<double>();
}

int JsonField::integer() const {
  if (!value_->is_number_integer()) fail("an integer");
  const auto value = value_->get<std::int64_t>();
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max())
    fail("a 32-bit integer");
  return static_cast<int>(value);
}

std::string JsonField::string() const {
  if (!value_->is_string()) fail("a string");
  return value_->get<std::string>();
}

std::vector<double> JsonField::numbers(std::size_t count) const {
  std::vector<double> result;
  for (const JsonField& element : elements(count, "numbers"))
    result.push_back(element.number());
  return result;
}

std::vector<JsonField> JsonField::elements(std::size_t count, std::string_view noun) const {
  const std::string expected = std::to_string(count) + " " + std::string(noun);
  if (!value_->is_array()) fail("an array of " + expected);
  if (value_->size() != count)
    throw Error(path_ + " must have " + expected + ", got " + std::to_string(value_->size()));
  return elements();
}

std::vector<JsonField> JsonField::elements() const {
  std::vector<JsonField> result;
  const json& array = this->array();
  for (std::size_t i = 0; i < array.size(); ++i)
    result.emplace_back(array[i], path_ + "[" + std::to_string(i) + "]");
  return result;
}

}  // namespace vkloco::camera
