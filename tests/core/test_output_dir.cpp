#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "ptv/core/error.hpp"
#include "ptv/core/output_dir.hpp"

namespace fs = std::filesystem;
using namespace ptv;

namespace {
fs::path fresh(const std::string& name) {
  fs::path p = fs::path(PTV_TEST_TMP) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}
}  // namespace

TEST(OutputDir, AppearsOnlyOnCommit) {
  auto root = fresh("outdir_commit");
  {
    OutputDir out(root / "run", false);
    write_text_atomic(out.file("a.txt"), "hello");
    EXPECT_FALSE(fs::exists(root / "run"));
    out.commit();
  }
  EXPECT_EQ(read_text(root / "run" / "a.txt"), "hello");
}

TEST(OutputDir, FailedRunLeavesNothing) {
  auto root = fresh("outdir_fail");
  try {
    OutputDir out(root / "run", false);
    write_text_atomic(out.file("a.txt"), "half");
    throw Error("boom");
  } catch (const Error&) {
  }
  EXPECT_TRUE(fs::is_empty(root));
}

TEST(OutputDir, ExistingFolderRefusedUnlessOverwrite) {
  auto root = fresh("outdir_exist");
  fs::create_directories(root / "run");
  std::ofstream(root / "run" / "old.txt") << "old";
  EXPECT_THROW(OutputDir(root / "run", false), ConfigError);
  {
    OutputDir out(root / "run", true);
    write_text_atomic(out.file("new.txt"), "new");
    out.commit();
  }
  EXPECT_FALSE(fs::exists(root / "run" / "old.txt"));
  EXPECT_TRUE(fs::exists(root / "run" / "new.txt"));
}
