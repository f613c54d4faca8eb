// Reading load-cell series: calibration, NaN rows, time order, saturation, errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "ptv/core/error.hpp"
#include "ptv/flow/mass_series.hpp"

using namespace ptv::flow;
namespace fs = std::filesystem;

namespace {
fs::path write(const std::string& name, const std::string& text) {
  fs::create_directories(PTV_TEST_TMP);
  const fs::path p = fs::path(PTV_TEST_TMP) / name;
  std::ofstream(p) << text;
  return p;
}

std::string error_of(const fs::path& p, const SeriesReadOptions& o = {}) {
  try {
    read_mass_series(p, o);
  } catch (const ptv::InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Series, ReadsCalibratedColumns) {
  const auto s = read_mass_series(write("a.csv", "# comment\ntime_s,mass_g\n0,0\n0.01,1.5\n\n0.02,3\n"));
  ASSERT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s.mass_g[2], 3.0);
  EXPECT_EQ(s.lines[2], 6u);  // file line, comments and blanks counted
}

TEST(Series, RawSignalWithLinearCalibration) {
  SeriesReadOptions o;
  o.time_column = "t";
  o.signal_column = "adc";
  o.offset = 1000;
  o.gain = 0.5;  // g per count
  o.saturation_raw = 4095;
  const auto s = read_mass_series(write("raw.csv", "t,adc\n0,1000\n0.01,1200\n0.02,4095\n"), o);
  EXPECT_DOUBLE_EQ(s.mass_g[0], 0.0);
  EXPECT_DOUBLE_EQ(s.mass_g[1], 100.0);  // 0.5 * (1200 - 1000)
  EXPECT_EQ(s.saturated[1], 0);
  EXPECT_EQ(s.saturated[2], 1);
}

TEST(Series, NanRowsAreDroppedAndCounted) {
  const auto s = read_mass_series(write("nan.csv", "time_s,mass_g\n0,0\n0.01,NaN\n0.02,\n0.03,3\n0.04,4\n0.05,5\n"));
  EXPECT_EQ(s.size(), 4u);
  EXPECT_EQ(s.dropped_nan, 2u);
  EXPECT_EQ(s.dropped_lines.front(), 3u);
  for (double m : s.mass_g) EXPECT_TRUE(std::isfinite(m));
}

TEST(Series, MostlyNanIsAnError) {
  const auto e = error_of(write("nan2.csv", "time_s,mass_g\n0,nan\n0.01,nan\n0.02,nan\n0.03,1\n0.04,2\n"));
  EXPECT_NE(e.find("NaN"), std::string::npos) << e;
}

TEST(Series, NonMonotonicTimeNamesTheLine) {
  const auto e = error_of(write("order.csv", "time_s,mass_g\n0,0\n0.02,1\n0.01,2\n"));
  EXPECT_NE(e.find(".csv:4"), std::string::npos) << e;
  EXPECT_NE(e.find("increase"), std::string::npos) << e;
  const auto dup = error_of(write("dup.csv", "time_s,mass_g\n0,0\n0.01,1\n0.01,2\n"));
  EXPECT_NE(dup.find(".csv:4"), std::string::npos) << dup;
}

TEST(Series, BadCellsAndColumnsAreErrors) {
  EXPECT_NE(error_of(write("bad.csv", "time_s,mass_g\n0,0\n0.01,abc\n")).find("'abc'"), std::string::npos);
  EXPECT_NE(error_of(write("inf.csv", "time_s,mass_g\n0,0\n0.01,inf\n")).find(".csv:3"), std::string::npos);
  EXPECT_NE(error_of(write("col.csv", "t,m\n0,0\n0.01,1\n")).find("missing column 'time_s'"), std::string::npos);
  EXPECT_NE(error_of(write("cells.csv", "time_s,mass_g\n0,0,7\n")).find(".csv:2"), std::string::npos);
  EXPECT_NE(error_of(write("one.csv", "time_s,mass_g\n0,0\n")).find("fewer than 2"), std::string::npos);
  SeriesReadOptions zero;
  zero.signal_column = "mass_g";
  zero.gain = 0;
  EXPECT_THROW(read_mass_series(write("g.csv", "time_s,mass_g\n0,0\n1,1\n"), zero), ptv::ConfigError);
}

TEST(Series, ConfigKeys) {
  const auto c = ptv::Config::parse("[loadcell]\nsignal_column = 'v'\noffset = 0.2\ngain = 1000.0\n", "t.toml");
  const auto o = series_options_from_config(c);
  EXPECT_EQ(o.signal_column, "v");
  EXPECT_DOUBLE_EQ(o.offset, 0.2);
  EXPECT_DOUBLE_EQ(o.gain, 1000.0);
  EXPECT_THROW(series_options_from_config(ptv::Config::parse("[loadcell]\ngain = 0\n", "t.toml")), ptv::ConfigError);
}
