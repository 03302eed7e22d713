// Durations as people read them, for what a program prints ("36.5 s", "3.1 h"); files keep
// their seconds at full precision and never go through this.
#pragma once

#include <string>

namespace curious::common {

// `seconds` in the largest unit of ms, s, min, h and days in which it is at least 1 (ms
// below a second), rounded to one decimal below 100 of that unit and to a whole number
// from 100 up: so at most one decimal and, below 1000 of a unit, at most three
// significant digits ("850 ms", "36.5 s", "12.3 min", "3.1 h", "2.1 days", "412 days").
// The unit is chosen after rounding, so 59.97 s is "1.0 min", never "60.0 s". Zero is
// "0 s", a negative duration is its magnitude's text after a minus sign, and a value that
// is not finite is "unknown".
std::string duration_text(double seconds);

}  // namespace curious::common
