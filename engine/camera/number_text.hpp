#pragma once
// Numbers in error messages: the shortest text that reads back as the same double, in
// printf's %g style, so a message quotes the value as the user wrote it ("got -3.2",
// "> 0.0001").

#include <charconv>
#include <cmath>
#include <string>

namespace vkloco::camera {

inline std::string number_text(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  const auto result =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general);
  return std::string(buffer, result.ptr);
}

}  // namespace vkloco::camera
