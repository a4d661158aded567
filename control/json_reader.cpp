#include "json_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "vkloco/error.hpp"
#include "vkloco/files/files.hpp"
#include "vkloco/number_text.hpp"

namespace vkloco::control::json_reader {
namespace {

using nlohmann::json;

// The line holding byte `offset` of `text`, and its number (from 1).
std::pair<std::size_t, std::string> line_at(const std::string& text, std::size_t offset) {
  offset = std::min(offset, text.size());
  const std::size_t begin = text.rfind('\n', offset == 0 ? 0 : offset - 1);
  const std::size_t start = begin == std::string::npos ? 0 : begin + 1;
  const std::size_t stop = std::min(text.find('\n', start), text.size());
  const std::size_t number = 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + start, '\n'));
  std::string line = text.substr(start, stop - start);
  line.erase(0, line.find_first_not_of(" \t"));
  return {number, line};
}

// What the parser found wrong, without its "[json.exception.parse_error.101] parse error
// at line L, column C: " prefix (the message names the line itself), and the hint that
// JSON has no NaN or Infinity where the line holds one.
std::string parse_problem(const json::parse_error& error, const std::string& line) {
  std::string problem = error.what();
  if (const std::size_t colon = problem.find(": "); colon != std::string::npos) problem.erase(0, colon + 2);
  std::string lower = line;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos) {
    problem += "; numbers must be finite: JSON has no NaN or Infinity";
  }
  return problem;
}

}  // namespace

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
    case json::value_t::array:
      return value.dump().size() <= 60 ? value.dump() : "an array of " + std::to_string(value.size()) + " elements";
    case json::value_t::object:
      return "an object";
    default:
      return "a non-JSON value";
  }
}

json read_document(const std::filesystem::path& file, std::string_view what) {
  const std::string text = files::read_file_bytes(file, what);
  // nlohmann keeps the last of two equal keys; a file that says a value twice is ambiguous.
  std::vector<std::set<std::string>> keys_per_object;
  std::string duplicate;
  const json::parser_callback_t track_keys = [&](int, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) keys_per_object.emplace_back();
    if (event == json::parse_event_t::object_end) keys_per_object.pop_back();
    if (event == json::parse_event_t::key && !keys_per_object.back().insert(parsed.get<std::string>()).second &&
        duplicate.empty()) {
      duplicate = parsed.get<std::string>();
    }
    return true;
  };
  json document;
  try {
    document = json::parse(text, track_keys);
  } catch (const json::parse_error& error) {
    const auto [number, line] = line_at(text, error.byte == 0 ? 0 : error.byte - 1);
    throw Error(file.string() + ":" + std::to_string(number) + ": not valid JSON at `" + line + "` (" +
                parse_problem(error, line) + ")");
  } catch (const json::exception& error) {
    // A number beyond double's range (1e400): nlohmann names the number, not its place.
    throw Error(file.string() + ": not valid JSON: " + error.what());
  }
  if (!duplicate.empty()) throw Error(file.string() + ": the key \"" + duplicate + "\" appears twice in one object");
  return document;
}

Field::Field(const json& value, std::filesystem::path file, std::string path)
    : value_(&value), file_(std::move(file)), path_(std::move(path)) {}

void Field::fail(std::string_view problem) const {
  throw Error(file_.string() + ": " + (path_.empty() ? std::string("the document") : path_) + " " +
              std::string(problem));
}

std::string Field::child(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::optional<Field> Field::optional_member(std::string_view key) const {
  if (!value_->is_object()) fail("must be a JSON object, got " + describe(*value_));
  const auto it = value_->find(key);
  if (it == value_->end()) return std::nullopt;
  return Field(*it, file_, child(key));
}

Field Field::member(std::string_view key) const {
  std::optional<Field> found = optional_member(key);
  if (!found) throw Error(file_.string() + ": " + child(key) + " is missing");
  return *found;
}

void Field::require_only(std::initializer_list<std::string_view> known) const {
  if (!value_->is_object()) fail("must be a JSON object, got " + describe(*value_));
  for (const auto& [key, value] : value_->items()) {
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string list;
    for (std::string_view name : known) list += (list.empty() ? "" : ", ") + std::string(name);
    throw Error(file_.string() + ": " + child(key) + " is not a known key (known here: " + list + ")");
  }
}

std::string_view Field::require_one_of(std::initializer_list<std::string_view> choices) const {
  std::vector<std::string_view> present;
  for (std::string_view choice : choices) {
    if (optional_member(choice)) present.push_back(choice);
  }
  if (present.size() == 1) return present.front();
  std::string list;
  for (std::string_view choice : choices) list += (list.empty() ? "\"" : " or \"") + std::string(choice) + "\"";
  fail("must have exactly one of " + list + ", got " + std::to_string(present.size()));
}

double Field::number() const {
  if (!value_->is_number()) fail("must be a number, got " + describe(*value_));
  const double value = value_->get<double>();
  if (!std::isfinite(value)) fail("must be finite, got " + describe(*value_));
  return value;
}

double Field::number_within(double min, double max) const {
  const double value = number();
  if (!(value >= min && value <= max)) {
    fail("must be in [" + number_text(min) + ", " + number_text(max) + "], got " + describe(*value_));
  }
  return value;
}

double Field::positive_up_to(double max) const {
  const double value = number();
  if (!(value > 0.0 && value <= max)) fail("must be > 0 and <= " + number_text(max) + ", got " + describe(*value_));
  return value;
}

int Field::integer_within(int min, int max) const {
  if (!value_->is_number_integer()) fail("must be an integer, got " + describe(*value_));
  const auto value = value_->get<long long>();
  if (value < min || value > max) {
    fail("must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " + describe(*value_));
  }
  return static_cast<int>(value);
}

bool Field::boolean() const {
  if (!value_->is_boolean()) fail("must be true or false, got " + describe(*value_));
  return value_->get<bool>();
}

std::string Field::string() const {
  if (!value_->is_string() || value_->get<std::string>().empty()) {
    fail("must be a non-empty string, got " + describe(*value_));
  }
  return value_->get<std::string>();
}

std::vector<double> Field::numbers(std::size_t count) const {
  const bool all_finite = value_->is_array() && std::all_of(value_->begin(), value_->end(), [](const json& x) {
                            return x.is_number() && std::isfinite(x.get<double>());
                          });
  if (!all_finite || value_->size() != count) {
    fail("must be an array of " + std::to_string(count) + " finite numbers, got " + describe(*value_));
  }
  std::vector<double> values;
  for (const json& x : *value_) values.push_back(x.get<double>());
  return values;
}

Eigen::Vector2d Field::vector2() const {
  const std::vector<double> values = numbers(2);
  return {values[0], values[1]};
}

Eigen::Vector3d Field::vector3() const {
  const std::vector<double> values = numbers(3);
  return {values[0], values[1], values[2]};
}

std::vector<Field> Field::elements() const {
  if (!value_->is_array() || value_->empty()) fail("must be a non-empty JSON array, got " + describe(*value_));
  std::vector<Field> result;
  for (std::size_t i = 0; i < value_->size(); ++i) {
    result.emplace_back((*value_)[i], file_, path_ + "[" + std::to_string(i) + "]");
  }
  return result;
}

}  // namespace vkloco::control::json_reader
