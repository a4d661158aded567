#include "vkloco/control/tick_log.hpp"

#include <algorithm>
#include <charconv>
#include <stdexcept>
#include <utility>

#include "vkloco/files/files.hpp"

namespace vkloco::control {

namespace {

// Shortest text that parses back to the same double, so the CSV loses nothing.
void append_number(std::string& out, double value) {
  char buffer[32];
  // 32 characters hold any double's shortest form (at most 24: "-1.7976931348623157e+308").
  const std::to_chars_result result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

bool needs_quotes(std::string_view text) {
  return text.find_first_of(",\"\r\n") != std::string_view::npos;
}

void append_text(std::string& out, std::string_view text) {
  if (!needs_quotes(text)) {
    out += text;
    return;
  }
  out += '"';
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

}  // namespace

TickLog::TickLog() { add_column("t", Kind::number).settable = false; }

TickLog::Column* TickLog::find_column(std::string_view name) {
  const auto found = std::find_if(columns_.begin(), columns_.end(),
                                  [&](const Column& column) { return column.name == name; });
  return found == columns_.end() ? nullptr : &*found;
}

TickLog::Column& TickLog::add_column(std::string name, Kind kind) {
  if (find_column(name) != nullptr)
    throw std::logic_error("TickLog: column \"" + name + "\" is registered twice");
  Column& column = columns_.emplace_back();
  column.name = std::move(name);
  column.kind = kind;
  column.cells.resize(row_count_);
  return column;
}

void TickLog::add_number(std::string name, std::function<double()> value) {
  Column& column = add_column(std::move(name), Kind::number);
  column.number_value = std::move(value);
  column.settable = false;
}

void TickLog::add_text(std::string name, std::function<std::string()> value) {
  Column& column = add_column(std::move(name), Kind::text);
  column.text_value = std::move(value);
  column.settable = false;
}

void TickLog::add_number(std::string name) { add_settable_column(std::move(name), Kind::number); }

void TickLog::add_text(std::string name) { add_settable_column(std::move(name), Kind::text); }

void TickLog::add_settable_column(std::string name, Kind kind) {
  if (find_column(name) != nullptr) {
    settable_column(name, kind);
    return;
  }
  add_column(std::move(name), kind);
}

TickLog::Column& TickLog::settable_column(std::string_view name, Kind kind) {
  Column* column = find_column(name);
  const auto misuse = [&](const char* what) {
    return std::logic_error("TickLog: column \"" + std::string(name) + "\" " + what);
  };
  if (column == nullptr) throw misuse("is not registered");
  if (column->kind != kind) throw misuse(kind == Kind::number ? "holds text" : "holds numbers");
  if (!column->settable) throw misuse("is filled when a row is recorded, not by set()");
  return *column;
}

void TickLog::set(std::string_view name, double value) {
  settable_column(name, Kind::number).pending = value;
}

void TickLog::set(std::string_view name, std::string_view value) {
  settable_column(name, Kind::text).pending = std::string(value);
}

void TickLog::record_row(double time_s) {
  columns_.front().cells.emplace_back(time_s);
  for (auto column = columns_.begin() + 1; column != columns_.end(); ++column) {
    if (column->number_value) {
      column->cells.emplace_back(column->number_value());
    } else if (column->text_value) {
      column->cells.emplace_back(column->text_value());
    } else {
      column->cells.push_back(std::exchange(column->pending, std::monostate{}));
    }
  }
  ++row_count_;
}

std::vector<std::string> TickLog::column_names() const {
  std::vector<std::string> names;
  names.reserve(columns_.size());
  for (const Column& column : columns_) names.push_back(column.name);
  return names;
}

std::string TickLog::csv() const {
  std::string out;
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    if (c > 0) out += ',';
    append_text(out, columns_[c].name);
  }
  out += '\n';
  for (std::size_t row = 0; row < row_count_; ++row) {
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      if (c > 0) out += ',';
      const Cell& cell = columns_[c].cells[row];
      if (const auto* number = std::get_if<double>(&cell)) append_number(out, *number);
      if (const auto* text = std::get_if<std::string>(&cell)) append_text(out, *text);
    }
    out += '\n';
  }
  return out;
}

void TickLog::write_csv(const std::filesystem::path& path) const {
  files::write_file_atomically(path, csv());
}

}  // namespace vkloco::control
