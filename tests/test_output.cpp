// Trajectory number formatting: 10 significant digits, parseable, deterministic.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>

#include "tl/sim/output.h"

namespace {

std::string Fmt(double v) {
  char buf[32];
  return std::string(buf, tl::FormatDecimal(v, buf));
}

TEST(FormatDecimal, ExactShapes) {
  EXPECT_EQ(Fmt(0.0), "0");
  EXPECT_EQ(Fmt(-0.0), "0");
  EXPECT_EQ(Fmt(1.0), "1");
  EXPECT_EQ(Fmt(-2.5), "-2.5");
  EXPECT_EQ(Fmt(20.0), "20");
  EXPECT_EQ(Fmt(0.02), "0.02");
  EXPECT_EQ(Fmt(19.98), "19.98");
  EXPECT_EQ(Fmt(0.1 + 0.2), "0.3");          // 10 digits hide the binary noise
  EXPECT_EQ(Fmt(1.0 / 3.0), "0.3333333333");
  EXPECT_EQ(Fmt(-2.0 / 3.0), "-0.6666666667");  // rounded, not truncated
  EXPECT_EQ(Fmt(0.0001), "0.0001");
  EXPECT_EQ(Fmt(0.00001), "1e-05");
  EXPECT_EQ(Fmt(9.999999999999e-5), "0.0001");  // rounding carries into the next decade
  EXPECT_EQ(Fmt(1234567890.0), "1234567890");
  EXPECT_EQ(Fmt(12345678901.0), "1.23456789e+10");
  EXPECT_EQ(Fmt(2.4453473369e-08), "2.445347337e-08");
  EXPECT_EQ(Fmt(6.02214076e23), "6.02214076e+23");
  EXPECT_EQ(Fmt(1e-300), "1e-300");
  EXPECT_EQ(Fmt(std::nan("")), "nan");
  EXPECT_EQ(Fmt(INFINITY), "inf");
  EXPECT_EQ(Fmt(-INFINITY), "-inf");
}

// Over magnitudes 1e-12 .. 1e12, the printed value parses back within half a unit of the
// 10th significant digit: |parsed - v| <= 5e-10 |v| (plus 1 ulp for the parse itself).
TEST(FormatDecimal, RoundTripsWithinHalfAUnitOfTheTenthDigit) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mant(1.0, 10.0);
  std::uniform_int_distribution<int> expo(-12, 12);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double v = (i % 2 ? -1.0 : 1.0) * mant(rng) * std::pow(10.0, expo(rng));
    const std::string s = Fmt(v);
    char* end = nullptr;
    const double back = std::strtod(s.c_str(), &end);
    ASSERT_EQ(*end, '\0') << s;
    ASSERT_LE(s.size(), 17u) << s;
    worst = std::max(worst, std::abs(back - v) / std::abs(v));
  }
  EXPECT_LE(worst, 5e-10 * (1.0 + 1e-6));
  EXPECT_GT(worst, 1e-11);  // the test does see the rounding
}

}  // namespace
