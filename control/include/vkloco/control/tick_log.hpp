#pragma once
// The controller's log: one row per tick, in named columns, as mc_rtc's logger keeps "t",
// the FSM's state and every entry a controller or a state registers. A mission report
// writes it as CSV (DESIGN.md, "Controller"), from which its plots are drawn.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace vkloco::control {

// Columns are registered once, by name, each holding numbers or text. A column's value
// at a row comes from a callback read when the row is recorded, or from set() during the
// tick (a tick that does not set it leaves it empty). A column added after rows exist is
// empty in those rows. Misuse (an unknown column, a number set into a text column, a name
// registered twice with callbacks) is a programming mistake: std::logic_error.
class TickLog {
 public:
  // The log starts with one column, "t": the time of each row in seconds.
  TickLog();

  // Columns whose value is read from `value` whenever a row is recorded.
  void add_number(std::string name, std::function<double()> value);
  // A text column read from `value` whenever a row is recorded.
  void add_text(std::string name, std::function<std::string()> value);
  // Columns set with set() during a tick. Adding one that exists with the same kind does
  // nothing, so that a state may add its columns at every start.
  void add_number(std::string name);
  // A text column set with set() during a tick.
  void add_text(std::string name);

  // The value of a set() column in the row being filled (the last set() before
  // record_row wins).
  void set(std::string_view name, double value);
  // Sets a text column's value in the row being filled.
  void set(std::string_view name, std::string_view value);

  // Ends the tick: appends a row at time_s with every callback's value and every value
  // set since the last row.
  void record_row(double time_s);

  // The rows recorded so far.
  std::size_t row_count() const { return row_count_; }
  // The column names, in the order they were added ("t" first).
  std::vector<std::string> column_names() const;

  // The log as CSV (RFC 4180): a header row of the column names, then one line per row;
  // numbers in the shortest form that reads back to the same double (std::to_chars),
  // empty cells where a row has no value, text quoted where it holds a comma, a quote or
  // a line break.
  std::string csv() const;
  // csv() written atomically to `path` (vkloco::Error naming it when it cannot be).
  void write_csv(const std::filesystem::path& path) const;

 private:
  enum class Kind { number, text };
  using Cell = std::variant<std::monostate, double, std::string>;
  struct Column {
    std::string name;
    Kind kind = Kind::number;
    std::function<double()> number_value;
    std::function<std::string()> text_value;
    bool settable = true;  // by set(); "t" and callback columns are filled by record_row
    Cell pending;          // set() since the last row
    std::vector<Cell> cells;
  };

  Column* find_column(std::string_view name);
  Column& add_column(std::string name, Kind kind);
  void add_settable_column(std::string name, Kind kind);
  Column& settable_column(std::string_view name, Kind kind);

  std::vector<Column> columns_;
  std::size_t row_count_ = 0;
};

}  // namespace vkloco::control
