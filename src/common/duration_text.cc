#include "common/duration_text.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace curious::common {
namespace {

struct Unit {
  const char* name;
  double seconds;  // one of it, in seconds
  double next;     // how many of it make the next unit
};

constexpr Unit kUnits[] = {{"ms", 1e-3, 1000.0},
                           {"s", 1.0, 60.0},
                           {"min", 60.0, 60.0},
                           {"h", 3600.0, 24.0},
                           {"days", 86400.0, std::numeric_limits<double>::infinity()}};

// The value as it is printed: one decimal below 100, whole from 100.
double displayed(double value) {
  return value < 99.95 ? std::round(value * 10.0) / 10.0 : std::round(value);
}

}  // namespace

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds)) return "unknown";
  if (seconds == 0.0) return "0 s";
  if (seconds < 0.0) return std::string(1, '-').append(duration_text(-seconds));
  for (const Unit& unit : kUnits) {
    const double value = displayed(seconds / unit.seconds);
    if (value >= unit.next) continue;
    char text[64];
    std::snprintf(text, sizeof text, value < 99.95 ? "%.1f %s" : "%.0f %s", value, unit.name);
    return text;
  }
  return "unknown";  // not reached: the last unit has no next
}

}  // namespace curious::common
