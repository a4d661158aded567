#pragma once
// Numbers as text in messages, reports and plots, one way everywhere (std::to_chars, so
// independent of the C locale).

#include <charconv>
#include <cmath>
#include <string>

namespace vkloco {

// The shortest text that reads back as the same double, in printf's %g style, so that a
// message quotes a value as the user wrote it ("got -3.2", "> 0.0001").
inline std::string number_text(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general);
  return std::string(buffer, result.ptr);
}

// A computed value to `significant_digits`, as printf's "%.*g" ("0.275", not the
// 0.27499999999999997 that 0.55 / 2 is).
inline std::string number_text(double value, int significant_digits) {
  if (!std::isfinite(value)) return number_text(value);
  char buffer[32];
  const auto result =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, significant_digits);
  return std::string(buffer, result.ptr);
}

// `decimals` digits after the point, as printf's "%.*f" ("0.5 cm", "12.0 %").
inline std::string fixed_text(double value, int decimals) {
  if (!std::isfinite(value)) return number_text(value);
  // A double's integer part has at most 309 digits.
  char buffer[400];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, decimals);
  return std::string(buffer, result.ptr);
}

}  // namespace vkloco
