// Durations for people: the unit, the rounding and the edges of duration_text's rule.
#include "common/duration_text.h"

#include <gtest/gtest.h>

#include <limits>

namespace curious::common {
namespace {

TEST(DurationText, EachUnitAtMostOneDecimalAndThreeSignificantDigits) {
  EXPECT_EQ(duration_text(0.85), "850 ms");
  EXPECT_EQ(duration_text(0.0123), "12.3 ms");
  EXPECT_EQ(duration_text(36.543405508), "36.5 s");
  EXPECT_EQ(duration_text(738.0), "12.3 min");
  EXPECT_EQ(duration_text(11205.539999673221), "3.1 h");
  EXPECT_EQ(duration_text(2.1 * 86400.0), "2.1 days");
  EXPECT_EQ(duration_text(412.0 * 86400.0), "412 days");
  EXPECT_EQ(duration_text(150.0 * 0.001), "150 ms");
}

TEST(DurationText, TheUnitIsChosenAfterRounding) {
  EXPECT_EQ(duration_text(59.97), "1.0 min");
  EXPECT_EQ(duration_text(0.9996), "1.0 s");
  EXPECT_EQ(duration_text(59.94), "59.9 s");
  EXPECT_EQ(duration_text(99.96 * 0.001), "100 ms");
  EXPECT_EQ(duration_text(3599.0), "1.0 h");
  EXPECT_EQ(duration_text(86399.0), "1.0 days");
}

TEST(DurationText, ZeroNegativeAndNotFinite) {
  EXPECT_EQ(duration_text(0.0), "0 s");
  EXPECT_EQ(duration_text(-36.54), "-36.5 s");
  EXPECT_EQ(duration_text(std::numeric_limits<double>::quiet_NaN()), "unknown");
  EXPECT_EQ(duration_text(std::numeric_limits<double>::infinity()), "unknown");
}

}  // namespace
}  // namespace curious::common
