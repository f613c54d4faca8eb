// Number formatting (ptv/core/format.hpp) and order statistics
// (ptv/core/order_stats.hpp) against values worked out by hand; option references in messages (option_ref.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "ptv/core/format.hpp"
#include "ptv/core/option_ref.hpp"
#include "ptv/core/order_stats.hpp"

using namespace ptv;

TEST(Format, ExactIsTheShortestTextThatReadsBack) {
  EXPECT_EQ(format_exact(0.5), "0.5");
  EXPECT_EQ(format_exact(25), "25");
  EXPECT_EQ(format_exact(0.1 + 0.2), "0.30000000000000004");  // not 0.3: a different double
  EXPECT_EQ(format_exact(-1.25e-7), "-1.25e-07");
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  for (int i = 0; i < 1000; ++i) {
    const double v = u(rng) * std::pow(10.0, static_cast<int>(rng() % 40) - 20);
    EXPECT_EQ(std::stod(format_exact(v)), v) << format_exact(v);
  }
}

TEST(Format, SignificantDigitsRoundForTitles) {
  EXPECT_EQ(format_sig(19.049999999999997, 4), "19.05");
  EXPECT_EQ(format_sig(0.1 + 0.2), "0.3");
  EXPECT_EQ(format_sig(6472.4, 3), "6470");  // no exponent where plain digits are shorter
  EXPECT_EQ(format_sig(24803.0, 3), "24800");
  EXPECT_EQ(format_sig(0.00153, 2), "0.0015");
  EXPECT_EQ(format_sig(1.234e-9, 2), "1.2e-09");
  EXPECT_EQ(format_sig(1618.0, 6), "1618");
  EXPECT_EQ(format_sig(0.0), "0");
}

TEST(Format, FixedDecimals) {
  EXPECT_EQ(format_fixed(2.25, 1), "2.2");  // 2.25 is exact: round half to even
  EXPECT_EQ(format_fixed(-0.8, 2), "-0.80");
  EXPECT_EQ(format_fixed(12.5, 0), "12");
}

TEST(Format, NotANumberAndInfinitiesAreSpelledOnce) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const auto& s : {format_exact(nan), format_sig(nan), format_fixed(nan, 2)}) EXPECT_EQ(s, "NaN");
  for (const auto& s : {format_exact(inf), format_sig(inf), format_fixed(inf, 2)}) EXPECT_EQ(s, "inf");
  EXPECT_EQ(format_exact(-inf), "-inf");
}

TEST(OrderStats, MedianAveragesTheTwoMiddleValues) {
  EXPECT_DOUBLE_EQ(median({3, 1, 2}), 2.0);
  EXPECT_DOUBLE_EQ(median({4, 1, 3, 2}), 2.5);  // not 3, the upper middle value
  EXPECT_DOUBLE_EQ(median({7}), 7.0);
  EXPECT_TRUE(std::isnan(median({})));
}

TEST(OrderStats, UpperMedianIsAnInputAndInPlaceReordersOnlyTheSpan) {
  EXPECT_DOUBLE_EQ(median_high({3, 1, 2}), 2.0);
  EXPECT_DOUBLE_EQ(median_high({4, 1, 3, 2}), 3.0);  // the larger middle value
  EXPECT_TRUE(std::isnan(median_high({})));
  // The first four of a buffer: 9 and 8 beyond the span are not looked at.
  std::vector<double> buffer{4, 1, 3, 2, 9, 8};
  EXPECT_DOUBLE_EQ(median_in_place(std::span<double>(buffer.data(), 4)), 2.5);
  EXPECT_DOUBLE_EQ(buffer[4], 9.0);
  EXPECT_DOUBLE_EQ(median_high_in_place(std::span<double>(buffer.data(), 4)), 3.0);
}

TEST(OrderStats, MadSigmaIgnoresAMinorityOfOutliers) {
  // |v - 3| = 2, 1, 0, 1, 997: median 1, so 1.4826.
  EXPECT_DOUBLE_EQ(mad_sigma({1, 2, 3, 4, 1000}), 1.4826);
  EXPECT_TRUE(std::isnan(mad_sigma({})));
}

TEST(OrderStats, QuantileInterpolatesLinearly) {
  // Sorted 10, 20, 30, 40: q = 0.9 sits at position 2.7 -> 30 + 0.7 * 10.
  EXPECT_DOUBLE_EQ(quantile({40, 10, 30, 20}, 0.9), 37.0);
  EXPECT_DOUBLE_EQ(quantile({40, 10, 30, 20}, 0.0), 10.0);
  EXPECT_DOUBLE_EQ(quantile({40, 10, 30, 20}, 1.0), 40.0);
}

// Option references in messages (error.hpp): the library names a setting by its key, each
// front end spells it its own way.
TEST(OptionReference, FrontEndsSpellTheKeysAndNothingElse) {
  EXPECT_EQ(option("exit_px"), "`exit_px`");
  const std::string m = "out: output folder exists; pass " + option("overwrite") + " to replace it, or " +
                        option("exit_px") + " X,Y; `ptv tune` and `a b` and a lone ` stay";
  const auto flag = [](const std::string& k) {
    std::string s = "--" + k;
    for (auto& c : s) c = c == '_' ? '-' : c;
    return s;
  };
  EXPECT_EQ(spell_options(m, flag),
            "out: output folder exists; pass --overwrite to replace it, or --exit-px X,Y; `ptv tune` and `a b` and a lone ` stay");
  EXPECT_EQ(spell_options(m, [](const std::string& k) { return k + "="; }),
            "out: output folder exists; pass overwrite= to replace it, or exit_px= X,Y; `ptv tune` and `a b` and a lone ` stay");
  EXPECT_EQ(spell_options("``, `9a`, `A`, end `", flag), "``, `9a`, `A`, end `");
  EXPECT_EQ(spell_options("`t_min_s`", flag), "--t-min-s");
  EXPECT_EQ(spell_options("", flag), "");
}
