// io::RowWriter against fmt::format, whose bytes the results files had before RowWriter: every
// spec the writers use, on random values of every magnitude, on decimal ties and their neighbours
// (where the fast path must hand over to fmt), and on zeros, NaN, infinities and subnormals.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include "io/common/number_format.hpp"

using dkf::io::RowWriter;

namespace {

void expect_same(double v) {
  for (int p = 0; p <= 17; ++p) {
    std::string s = "x";  // appended to what the string holds
    RowWriter(s).fixed(v, p);
    ASSERT_EQ(s.substr(1), fmt::format("{:.{}f}", v, p)) << "fixed " << p << " of " << v;
    ASSERT_EQ(s[0], 'x');
  }
  for (int p = 1; p <= 17; ++p) {
    std::string s;
    RowWriter(s).general(v, p);
    ASSERT_EQ(s, fmt::format("{:.{}g}", v, p)) << "general " << p << " of " << v;
  }
}

}  // namespace

TEST(NumberFormat, SpecialValuesAsFmt) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double v : {0.0,
                   -0.0,
                   nan,
                   -nan,
                   inf,
                   -inf,
                   5e-324,
                   -2.2e-308,
                   1e300,
                   -1e300,
                   1e22,
                   1e16,
                   9007199254740993.0,
                   0.5,
                   -0.5,
                   1.5,
                   2.5,
                   0.25,
                   0.125,
                   0.03125,
                   9.9995,
                   99999.5,
                   0.00099995,
                   999.95,
                   1e-5,
                   -1e-5,
                   123456.0,
                   1.0,
                   10.0,
                   100.0})
    expect_same(v);
}

TEST(NumberFormat, RandomValuesOfEveryMagnitudeAsFmt) {
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 20000; ++i)
    expect_same(u(g) * std::pow(10.0, static_cast<int>(g() % 60) - 30));
  for (int i = 0; i < 5000; ++i) {
    const std::uint64_t bits = g();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    expect_same(v);
  }
}

TEST(NumberFormat, DecimalTiesAndTheirNeighboursAsFmt) {
  std::mt19937_64 g(11);
  for (int i = 0; i < 10000; ++i) {
    // Dyadic values (exact binary ties at some precision) and values one ulp off decimal ties.
    const double dyadic = static_cast<double>(static_cast<std::int64_t>(g() % 2000001) - 1000000) /
                          static_cast<double>(1 << (g() % 20));
    expect_same(dyadic);
    const double tie = (static_cast<double>(g() % 10000000) + 0.5) / std::pow(10.0, g() % 8);
    expect_same(tie);
    expect_same(std::nextafter(tie, 1e30));
    expect_same(-std::nextafter(tie, -1e30));
  }
}

TEST(NumberFormat, IntegersTextAndGrowth) {
  std::string s;
  {
    RowWriter w(s, 4);  // less room than written: the writer grows the string
    w.integer(0).ch(',').integer(-42).ch(',').integer(std::numeric_limits<long long>::min());
    w.ch(',').text("used").ch(',').fixed(1e300, 2);
  }
  EXPECT_EQ(s, fmt::format("0,-42,{},used,{:.2f}", std::numeric_limits<long long>::min(), 1e300));
}

// The fast paths copy fixed-size blocks past the digits (number_format.cpp): a row of many numbers
// must come out exactly as fmt writes it field by field, whatever lengths follow one another.
TEST(NumberFormat, ARowOfMixedLengthsAsFmt) {
  std::mt19937_64 g(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int row = 0; row < 2000; ++row) {
    std::string s, want;
    {
      RowWriter w(s, 16);  // small: the row grows through grow() too
      for (int k = 0; k < 30; ++k) {
        const double v = u(g) * std::pow(10.0, static_cast<int>(g() % 24) - 8);
        const int p = static_cast<int>(g() % 18);
        if (k % 3 == 2) {
          w.general(v, p + 1).ch(',');
          want += fmt::format("{:.{}g},", v, p + 1);
        } else {
          w.fixed(v, p).ch(',');
          want += fmt::format("{:.{}f},", v, p);
        }
      }
    }
    ASSERT_EQ(s, want) << "row " << row;
  }
}
