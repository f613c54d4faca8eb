// The project's one CSV reader: format rules and messages that name file, line,
// column and value.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "ptv/core/csv.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"

namespace fs = std::filesystem;
using namespace ptv;

namespace {
template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError thrown";
  return {};
}
}  // namespace

TEST(Csv, ClassifiesCells) {
  double v = -1;
  EXPECT_EQ(csv::classify("1.5e1", v), csv::Cell::number);
  EXPECT_EQ(v, 15.0);
  EXPECT_EQ(csv::classify("+2", v), csv::Cell::number);
  EXPECT_EQ(v, 2.0);
  EXPECT_EQ(csv::classify("", v), csv::Cell::empty);
  EXPECT_EQ(csv::classify("nan", v), csv::Cell::nan);
  EXPECT_EQ(csv::classify("NaN", v), csv::Cell::nan);
  EXPECT_EQ(csv::classify("-nan", v), csv::Cell::nan);
  EXPECT_EQ(csv::classify("inf", v), csv::Cell::bad);
  EXPECT_EQ(csv::classify("1e999", v), csv::Cell::bad);
  EXPECT_EQ(csv::classify("2.5x", v), csv::Cell::bad);
  EXPECT_EQ(csv::classify("abc", v), csv::Cell::bad);
  EXPECT_EQ(v, 2.0);  // untouched unless a number
}

TEST(Csv, TableFromFileSkipsCommentsBlankLinesAndBom) {
  const fs::path dir = fs::path(PTV_TEST_TMP) / "csv";
  fs::create_directories(dir);
  write_text_atomic(dir / "load.csv", "\xEF\xBB\xBF# a comment\ntime_s, mass_g\n\n0.00, 0\n# mid\n0.01, 1.5e1\n");
  const auto t = csv::read_table(dir / "load.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.columns.at(0), "time_s");
  const auto c = t.require("mass_g");
  EXPECT_EQ(t.number(1, c), 15.0);
  EXPECT_EQ(t.lines.at(1), 6u);
  EXPECT_EQ(t.at(1), (dir / "load.csv").string() + ":6");
  EXPECT_FALSE(t.find("force_N"));
  const auto m = message_of([&] { t.require("force_N"); });
  EXPECT_NE(m.find("load.csv"), std::string::npos) << m;
  EXPECT_NE(m.find("missing column 'force_N' (columns: time_s,mass_g)"), std::string::npos) << m;
}

TEST(Csv, MalformedTextNamesLineColumnAndValue) {
  auto error_of = [](const std::string& text) { return message_of([&] { csv::parse_table(text, "t.csv"); }); };
  EXPECT_NE(error_of("a,a\n1,2\n").find("t.csv:1: duplicate column 'a'"), std::string::npos);
  EXPECT_NE(error_of("a,,b\n1,2,3\n").find("t.csv:1: header column 2 is empty"), std::string::npos);
  EXPECT_NE(error_of("a,b\n1,2\n3\n").find("t.csv:3: 1 cells but the header has 2 columns"), std::string::npos);
  EXPECT_NE(error_of("a,b\n\"1\",2\n").find("t.csv:2: quoted cells are not supported"), std::string::npos);
  EXPECT_NE(error_of("").find("empty file"), std::string::npos);
  EXPECT_NE(error_of("# only a comment\n").find("empty file"), std::string::npos);

  const auto t = csv::parse_table("a,b\n1,x\n,2\n", "t.csv");
  EXPECT_NE(message_of([&] { t.number(0, 1); }).find("t.csv:2: column 'b': not a finite number: 'x'"), std::string::npos);
  EXPECT_NE(message_of([&] { t.number(1, 0); }).find("t.csv:3: column 'a': empty cell"), std::string::npos);
}

TEST(Csv, StreamingReaderIntegers) {
  csv::Reader in(std::string("frame,x\n3,1\n4.0,2\n4.5,3\n"), "s.csv");
  ASSERT_TRUE(in.next());
  EXPECT_EQ(in.integer(0), 3);
  ASSERT_TRUE(in.next());
  EXPECT_EQ(in.integer(0), 4);  // pandas writes integer columns holding NaN as floats
  ASSERT_TRUE(in.next());
  EXPECT_NE(message_of([&] { in.integer(0); }).find("s.csv:4: column 'frame': expected an integer, got '4.5'"),
            std::string::npos);
  EXPECT_FALSE(in.next());
}

TEST(Csv, MissingFileIsNamed) {
  const auto m = message_of([] { csv::Reader in(fs::path(PTV_TEST_TMP) / "no_such.csv"); });
  EXPECT_NE(m.find("no_such.csv: cannot open file"), std::string::npos) << m;
}
