// Issue 23 at the level of libptv/core: the input rule, bounded reads and
// messages, checked integer keys, bytes in JSON. Truth is stated in each test.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "ptv/core/config.hpp"
#include "ptv/core/csv.hpp"
#include "ptv/core/error.hpp"
#include "ptv/core/format.hpp"
#include "ptv/core/inputs.hpp"
#include "ptv/core/json.hpp"
#include "ptv/core/output_dir.hpp"

namespace fs = std::filesystem;
using namespace ptv;

namespace {

fs::path fresh(const std::string& name) {
  fs::path p = fs::path(PTV_TEST_TMP) / "hostile_core" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(InputRule, FindsInputsInsideThroughLinksFoldersAndCompanions) {
  const auto dir = fresh("rule");
  fs::create_directories(dir / "O" / "raw");
  write(dir / "O" / "raw" / "f0.png", "x");
  write(dir / "O" / "x.mraw", "x");
  write(dir / "elsewhere.txt", "x");
  EXPECT_EQ(input_inside(dir / "O", {dir / "elsewhere.txt"}), std::nullopt);
  EXPECT_EQ(input_inside(dir / "O", {dir / "O" / "raw" / "f0.png"}), dir / "O" / "raw" / "f0.png");
  EXPECT_EQ(input_inside(dir / "O", {dir / "O"}), dir / "O");  // the output itself
  fs::create_symlink(dir / "O" / "raw" / "f0.png", dir / "link.png");
  EXPECT_EQ(input_inside(dir / "O", {dir / "link.png"}), dir / "link.png");
  // A folder whose entries are links into the output.
  fs::create_directories(dir / "sel");
  fs::create_symlink(dir / "O" / "raw" / "f0.png", dir / "sel" / "f0.png");
  EXPECT_EQ(input_inside(dir / "O", {dir / "sel"}), dir / "sel");
  // A header whose companion (same name, other extension) is a link into the output.
  write(dir / "x.cih", "header");
  EXPECT_EQ(input_inside(dir / "O", {dir / "x.cih"}), std::nullopt);
  fs::create_symlink(dir / "O" / "x.mraw", dir / "x.mraw");
  EXPECT_EQ(input_inside(dir / "O", {dir / "x.cih"}), dir / "x.cih");
  // The output named like the input without its extension is no companion: ptv flowrate series.csv -o series.
  fs::create_directories(dir / "series");
  write(dir / "series.csv", "t,m\n");
  EXPECT_EQ(input_inside(dir / "series", {dir / "series.csv"}), std::nullopt);
  // An output folder with the input's name as a prefix is not a parent ("O2" is not in "O").
  fs::create_directories(dir / "O2");
  write(dir / "O2" / "a", "x");
  EXPECT_EQ(input_inside(dir / "O", {dir / "O2" / "a"}), std::nullopt);
}

TEST(InputRule, OutputDirRefusesReplacingANotedInput) {
  const auto dir = fresh("noted");
  fs::create_directories(dir / "O");
  write(dir / "O" / "read.txt", "the input");
  (void)read_text(dir / "O" / "read.txt");  // noting is off: nothing recorded
  { OutputDir out(dir / "O", true); }       // may be replaced (not committed here)
  set_noting_inputs(true);                  // as `ptv` runs
  (void)read_text(dir / "O" / "read.txt");  // a reader notes what it reads
  const auto m = error_of([&] { OutputDir out(dir / "O", true); });
  set_noting_inputs(false);
  EXPECT_TRUE(has(m, "holds this run's input")) << m;
  EXPECT_EQ(read_text(dir / "O" / "read.txt"), "the input");
}

TEST(BoundedReads, DevicesFifosAndLargeFilesAreRefusedByName) {
  const auto dir = fresh("reads");
  fs::create_symlink("/dev/zero", dir / "zero.toml");
  EXPECT_TRUE(has(error_of([&] { read_text(dir / "zero.toml"); }), "character device")) << "device";
  EXPECT_TRUE(has(error_of([&] { Config::load(dir / "zero.toml"); }), "zero.toml: not a regular file"));
  ASSERT_EQ(::mkfifo((dir / "fifo.csv").c_str(), 0600), 0);
  EXPECT_TRUE(has(error_of([&] { csv::Reader r(dir / "fifo.csv"); }), "a FIFO"));
  write(dir / "big.json", std::string(1001, 'x'));
  EXPECT_TRUE(has(error_of([&] { read_text(dir / "big.json", 1000); }), "1001 bytes is larger than the 1000"));
  EXPECT_EQ(read_text(dir / "big.json", 1001).size(), 1001u);
  fs::create_symlink(dir / "loop_b", dir / "loop_a");
  fs::create_symlink(dir / "loop_a", dir / "loop_b");
  EXPECT_TRUE(has(error_of([&] { read_text(dir / "loop_a"); }), "a symbolic link loop"));
  EXPECT_TRUE(has(error_of([&] { csv::Reader r(dir / "loop_a"); }), "a symbolic link loop"));
}

TEST(BoundedReads, CsvLineIsBoundedBeforeItIsHeld) {
  const auto dir = fresh("csv");
  write(dir / "nul.csv", std::string(csv::Reader::kMaxLineBytes + 10, '\0'));
  EXPECT_TRUE(has(error_of([&] { csv::Reader r(dir / "nul.csv"); }), "nul.csv:1: line longer than 1048576 bytes"));
  // At the bound exactly, a line is read (a header of one long column name).
  write(dir / "edge.csv", std::string(csv::Reader::kMaxLineBytes, 'a') + "\n");
  csv::Reader r(dir / "edge.csv");
  EXPECT_EQ(r.columns().front().size(), csv::Reader::kMaxLineBytes);
  // A last line without a newline is still a line.
  csv::Reader t(std::string("a,b\n1,2"), "text");
  ASSERT_TRUE(t.next());
  EXPECT_DOUBLE_EQ(t.number(1), 2.0);
  EXPECT_FALSE(t.next());
}

TEST(Messages, QuotedTextIsCutAndSaysHowMuchWasLeftOut) {
  EXPECT_EQ(quoted_text("abc"), "'abc'");
  const std::string long_text(1000, 'z');
  const std::string q = quoted_text(long_text, 10);
  EXPECT_EQ(q, "'zzzzzzzzzz'... (990 more bytes)");
  // Never cut inside a UTF-8 sequence: "é" is two bytes; cutting at 1 would split it.
  EXPECT_EQ(shortened("\xC3\xA9xyz", 1), "... (5 more bytes)");
  const std::string cell(500'000, '7');  // within the 1 MiB line bound
  const auto m = error_of([&] {
    csv::Reader r("x\n" + cell + "q\n", "cells.csv");
    r.next();
    r.number(0);
  });
  EXPECT_LT(m.size(), 400u) << m.substr(0, 400);
  EXPECT_TRUE(has(m, "499801 more bytes")) << m;
}

TEST(Messages, ManyUnknownKeysMakeAShortMessage) {
  std::string text = "[a]\n" + std::string(10'000'000, 'k') + " = 1\n";  // [a] sorts first
  for (int k = 0; k < 1000; ++k) text += "[s" + std::to_string(k) + "]\na = 1\n";
  const Config c = Config::parse(text, "many.toml");
  const auto m = error_of([&] { c.reject_unknown_keys({"a.n_blocks"}); });
  EXPECT_LT(m.size(), 2000u) << m.substr(0, 2000);
  EXPECT_TRUE(has(m, "more bytes")) << m.substr(0, 2000);
  EXPECT_TRUE(has(m, "and 981 more unknown keys or sections not listed")) << m.substr(0, 2000);  // 1001 - 20
}

TEST(IntegerKeys, OutOfRangeIsRefusedWithTheValueAsWritten) {
  const Config c = Config::parse("a = 4294967304\nb = -4294967296\nc = 7\nd = 2.5\n", "i.toml");
  EXPECT_TRUE(has(error_of([&] { c.get_int_in("a", 0, 8, 100); }), "must be an integer in [8, 100], got 4294967304"));
  EXPECT_TRUE(has(error_of([&] { c.get_int_in("b", 0, 0, 1000); }), "got -4294967296"));
  EXPECT_EQ(c.get_int_in("c", 0, 0, 10), 7);
  EXPECT_EQ(c.get_int_in("missing", 3, 0, 10), 3);
  EXPECT_TRUE(has(error_of([&] { c.get_int_in("d", 0, 0, 10); }), "got 2.5"));
  EXPECT_EQ(c.get_int_in("c", std::int64_t{0}, std::int64_t{10}), std::optional<std::int64_t>(7));
}

TEST(JsonText, InvalidUtf8IsEscapedValidUtf8Kept) {
  EXPECT_EQ(utf8_escaped("plain"), "plain");
  EXPECT_EQ(utf8_escaped("caf\xC3\xA9"), "caf\xC3\xA9");     // valid two-byte sequence
  EXPECT_EQ(utf8_escaped("fr\xFF.png"), "fr\\xFF.png");       // a byte never valid in UTF-8
  EXPECT_EQ(utf8_escaped("\xC3"), "\\xC3");                   // a sequence cut short
  EXPECT_EQ(utf8_escaped("\xED\xA0\x80"), "\\xED\\xA0\\x80"); // a UTF-16 surrogate, not UTF-8
  EXPECT_EQ(utf8_escaped("\xC0\xAF"), "\\xC0\\xAF");          // overlong '/'
  const nlohmann::json j = {{"source", "fr\xFF/f\xFE" "0.png"}, {"list", {"ok", "\xFD"}}, {"k\xFC", 1}};
  const std::string text = json_text(j);
  const auto back = nlohmann::json::parse(text);
  EXPECT_EQ(back["source"], "fr\\xFF/f\\xFE0.png");
  EXPECT_EQ(back["list"][1], "\\xFD");
  EXPECT_EQ(back["k\\xFC"], 1);
}
