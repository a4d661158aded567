#include "vkloco/control/tick_log.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "vkloco/error.hpp"
#include "vkloco/files/files.hpp"

namespace vkloco::control {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// An RFC 4180 reader, written apart from the log's writer: a quoted field may hold commas,
// doubled quotes and line breaks.
std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(std::move(field));
      field.clear();
    } else if (c == '\n') {
      row.push_back(std::move(field));
      field.clear();
      rows.push_back(std::move(row));
      row.clear();
    } else {
      field += c;
    }
  }
  EXPECT_TRUE(field.empty() && row.empty()) << "the CSV does not end with a line break";
  return rows;
}

double parse_number(const std::string& text) {
  double value = std::numeric_limits<double>::quiet_NaN();
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  EXPECT_TRUE(error == std::errc{} && end == text.data() + text.size()) << "not a number: " << text;
  return value;
}

TEST(TickLog, CsvReadsBackToTheSameNumbersTextAndEmptyCells) {
  TickLog log;
  int tick = 0;
  // Numbers that a fixed precision would round: 0.1 + 0.2, a third, the smallest normal.
  const std::vector<double> distances_m = {0.1 + 0.2, 1.0 / 3.0, std::numeric_limits<double>::min()};
  log.add_number("distance_m", [&] { return distances_m[tick]; });
  log.add_text("state", [&] { return tick == 1 ? std::string("Failed: lost, \"re-grasp\"") : "Walk"; });
  log.add_number("speed_mps");
  for (; tick < 3; ++tick) {
    if (tick != 1) log.set("speed_mps", 1.5 - 2.0 * tick);
    if (tick == 1) log.add_text("note");  // a column that a state adds late
    if (tick == 2) log.set("note", "two\nlines");
    log.record_row(0.005 * tick);
  }

  const std::vector<std::vector<std::string>> rows = parse_csv(log.csv());
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_THAT(rows[0], ElementsAre("t", "distance_m", "state", "speed_mps", "note"));
  for (std::size_t row = 1; row < rows.size(); ++row) {
    ASSERT_EQ(rows[row].size(), 5u) << "row " << row;
    EXPECT_EQ(parse_number(rows[row][0]), 0.005 * static_cast<double>(row - 1));
    EXPECT_EQ(parse_number(rows[row][1]), distances_m[row - 1]);
  }
  EXPECT_THAT(rows[1], ElementsAre("0", "0.30000000000000004", "Walk", "1.5", ""));
  EXPECT_THAT(rows[2], ElementsAre("0.005", "0.3333333333333333", "Failed: lost, \"re-grasp\"", "", ""));
  EXPECT_THAT(rows[3], ElementsAre("0.01", "2.2250738585072014e-308", "Walk", "-2.5", "two\nlines"));
  EXPECT_EQ(log.row_count(), 3u);
}

TEST(TickLog, WritesTheCsvToAFile) {
  TickLog log;
  log.add_number("x_m", [] { return 1.25; });
  log.record_row(0.0);
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / "tick_log_test.csv";
  log.write_csv(path);
  EXPECT_EQ(files::read_file_bytes(path), "t,x_m\n0,1.25\n");
  std::filesystem::remove(path);
  EXPECT_THROW(log.write_csv(path.parent_path() / "no such folder" / "log.csv"), Error);
}

TEST(TickLog, AColumnAddedAgainWithTheSameKindIsTheSameColumn) {
  TickLog log;
  log.add_number("push_m");
  log.set("push_m", 0.25);
  log.record_row(0.0);
  log.add_number("push_m");  // the state that owns it started again
  log.set("push_m", 0.5);
  log.set("push_m", 0.75);  // the last value of a tick wins
  log.record_row(0.1);
  EXPECT_THAT(log.column_names(), ElementsAre("t", "push_m"));
  EXPECT_EQ(log.csv(), "t,push_m\n0,0.25\n0.1,0.75\n");
}

TEST(TickLog, MisuseIsAProgrammingError) {
  TickLog log;
  log.add_number("x_m", [] { return 0.0; });
  log.add_text("phase");
  EXPECT_THROW(log.add_number("x_m", [] { return 1.0; }), std::logic_error);
  EXPECT_THROW(log.add_number("phase"), std::logic_error);
  EXPECT_THROW(log.set("phase", 1.0), std::logic_error);
  EXPECT_THROW(log.set("x_m", 1.0), std::logic_error);
  EXPECT_THROW(log.set("t", 1.0), std::logic_error);
  try {
    log.set("y_m", 1.0);
    ADD_FAILURE() << "no error";
  } catch (const std::logic_error& error) {
    EXPECT_THAT(error.what(), HasSubstr("\"y_m\" is not registered"));
  }
}

}  // namespace
}  // namespace vkloco::control
