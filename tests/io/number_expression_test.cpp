// The tiny number language of scene files: what it accepts, exactly, and what it rejects.

#include <gtest/gtest.h>

#include <cmath>

#include "io/number_expression.hpp"

namespace tandem::io_detail {
namespace {

TEST(NumberExpression, DecimalNumbers) {
  EXPECT_EQ(parse_number_expression("0"), 0.0);
  EXPECT_EQ(parse_number_expression("12"), 12.0);
  EXPECT_EQ(parse_number_expression("-0.5"), -0.5);
  EXPECT_EQ(parse_number_expression(".5"), 0.5);
  EXPECT_EQ(parse_number_expression("5."), 5.0);
  EXPECT_EQ(parse_number_expression("1e-8"), 1e-8);
  EXPECT_EQ(parse_number_expression("2.5E+3"), 2500.0);
  EXPECT_EQ(parse_number_expression("0.08"), 0.08);
}

TEST(NumberExpression, PiExpressionsAreExact) {
  // The same operations, in the same order, as the C++ expressions: bit-identical results.
  EXPECT_EQ(parse_number_expression("pi"), M_PI);
  EXPECT_EQ(parse_number_expression("-pi"), -M_PI);
  EXPECT_EQ(parse_number_expression("pi/4"), M_PI / 4);
  EXPECT_EQ(parse_number_expression("-pi/2"), -M_PI / 2);
  EXPECT_EQ(parse_number_expression("2*pi/5"), 2 * M_PI / 5);
  EXPECT_EQ(parse_number_expression("-2*pi/5"), -(2 * M_PI / 5));
  EXPECT_EQ(parse_number_expression("1.5*pi"), 1.5 * M_PI);
  EXPECT_EQ(parse_number_expression("1.69/2"), 1.69 / 2);
  EXPECT_EQ(parse_number_expression("2.5*0.5*0.5/12"), 2.5 * 0.5 * 0.5 / 12);
  EXPECT_EQ(parse_number_expression(" 2 * pi / 5 "), 2 * M_PI / 5);
}

TEST(NumberExpression, RejectsEverythingElse) {
  for (const char* text : {"", " ", "-", "pi+1", "1+1", "2pi", "pi2", "(pi)", "--1", "- -1", "+1", "sin(1)", "*2",
                           "2*", "2**2", "2//2", "0x10", "1,5", "1_000", "inf", "nan", ".nan", "e5", "1e", "1e+",
                           "PI", "tau", "1.2.3", "abc"}) {
    EXPECT_FALSE(parse_number_expression(text).has_value()) << "'" << text << "'";
  }
}

TEST(NumberExpression, OutOfRangeIsInfiniteOrZero) {
  EXPECT_EQ(parse_number_expression("1e999"), HUGE_VAL);
  EXPECT_EQ(parse_number_expression("-1e999"), -HUGE_VAL);
  EXPECT_EQ(parse_number_expression("1e-999"), 0.0);
  EXPECT_EQ(parse_number_expression("1/0"), HUGE_VAL);
}

TEST(NumberExpression, Integers) {
  EXPECT_EQ(parse_integer("0"), 0);
  EXPECT_EQ(parse_integer("-3"), -3);
  EXPECT_EQ(parse_integer("17"), 17);
  for (const char* text : {"", "1.0", "1e2", "one", "+1", " 1", "1 "}) {
    EXPECT_FALSE(parse_integer(text).has_value()) << "'" << text << "'";
  }
}

}  // namespace
}  // namespace tandem::io_detail
