// A whole text field as a number: the one reading of numbers from plain text (sample
// files, command-line lists), so that "1.5x", "" and "nan" are refused alike.
#pragma once

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace curious::common {

// The field's value when all of it is a finite number, else nothing.
inline std::optional<double> parse_number(const std::string& field) {
  size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(field, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used != field.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

}  // namespace curious::common
