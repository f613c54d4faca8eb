#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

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

// ---- Issue 14: hostile output paths and interrupted runs ----

namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// A pid that has just exited (reaped): no process has it.
int dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return static_cast<int>(child);
}

std::string this_host() {
  char name[256] = {};
  ::gethostname(name, sizeof name - 1);
  return name;
}
}  // namespace

TEST(OutputDir, TrailingSlashCommits) {
  // Issue 14.1: "-o trail/" staged as "./.partial-..." and never committed.
  auto root = fresh("outdir_slash");
  {
    OutputDir out(root.string() + "/trail/", false);
    write_text_atomic(out.file("a.txt"), "x");
    out.commit();
  }
  EXPECT_EQ(read_text(root / "trail" / "a.txt"), "x");
  {
    OutputDir out(root.string() + "/trail//", true);
    write_text_atomic(out.file("b.txt"), "y");
    out.commit();
  }
  EXPECT_TRUE(fs::exists(root / "trail" / "b.txt"));
  EXPECT_FALSE(fs::exists(root / "trail" / "a.txt"));
  for (const auto& e : fs::directory_iterator(root)) EXPECT_EQ(e.path().filename(), "trail") << e.path();
}

TEST(OutputDir, OverwriteRefusesAFolderHoldingAnInput) {
  // Issue 14.2: `ptv stats runA/tracks.h5 -o runA --overwrite` deleted tracks.h5.
  auto root = fresh("outdir_input_inside");
  fs::create_directories(root / "runA" / "sub");
  std::ofstream(root / "runA" / "tracks.h5") << "data";
  std::ofstream(root / "runA" / "sub" / "f.png") << "data";
  const std::string m = error_of([&] { OutputDir(root / "runA", true, {root / "runA" / "tracks.h5"}); });
  EXPECT_NE(m.find("tracks.h5"), std::string::npos) << m;
  EXPECT_NE(m.find("input"), std::string::npos) << m;
  // The input folder itself as the output (`ptv track fr -o fr --overwrite`), spelt differently.
  EXPECT_THROW(OutputDir(root / "runA", true, {root / "runA" / "." / "sub" / ".." / "sub"}), ConfigError);
  EXPECT_THROW(OutputDir(root / "runA" / "sub" / "..", true, {root / "runA" / "sub"}), ConfigError);
  EXPECT_TRUE(fs::exists(root / "runA" / "tracks.h5"));
  // An input elsewhere is fine.
  std::ofstream(root / "other.csv") << "x";
  OutputDir ok(root / "runA", true, {root / "other.csv"});
  ok.commit();
  EXPECT_FALSE(fs::exists(root / "runA" / "tracks.h5"));
}

TEST(OutputDir, OverwriteRefusesARegularFile) {
  // Issue 14.2: `-o afile --overwrite` silently replaced a file by a folder.
  auto root = fresh("outdir_file");
  std::ofstream(root / "afile") << "precious";
  const std::string m = error_of([&] { OutputDir(root / "afile", true); });
  EXPECT_NE(m.find("not a folder"), std::string::npos) << m;
  EXPECT_EQ(read_text(root / "afile"), "precious");
}

TEST(OutputDir, StaleStagingOfDeadProcessesIsCleaned) {
  // Issue 14.12: kill -9 left .OUT.partial-PID-hex folders forever.
  auto root = fresh("outdir_stale");
  const int dead = dead_pid();
  const std::string host = this_host();
  const auto legacy = root / (".runA.partial-" + std::to_string(dead) + "-1f2e");
  const auto stale = root / (".runB.partial-" + host + "-" + std::to_string(dead) + "-abc");
  const auto alive = root / (".runC.partial-" + host + "-1-abc");  // pid 1 always runs
  const auto remote = root / (".runD.partial-elsewhere.example-" + std::to_string(dead) + "-abc");
  const auto user = root / ".notes.partial-draft";
  for (const auto& d : {legacy, stale, alive, remote, user}) {
    fs::create_directories(d);
    std::ofstream(d / "half.txt") << "half";
  }
  OutputDir out(root / "new", false);
  EXPECT_FALSE(fs::exists(legacy));
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(alive));
  EXPECT_TRUE(fs::exists(remote));  // another machine's run on a shared folder: not ours to judge
  EXPECT_TRUE(fs::exists(user));
}

TEST(OutputDir, OldOutputOfARunKilledMidCommitIsRestored) {
  // Killed between "move the old output aside" and "move the new one in": the
  // old output comes back rather than being lost.
  auto root = fresh("outdir_old");
  const int dead = dead_pid();
  const auto old = root / (".runA.old-" + this_host() + "-" + std::to_string(dead) + "-abc");
  fs::create_directories(old);
  std::ofstream(old / "stats.json") << "{}";
  const auto replaced = root / (".runB.old-" + this_host() + "-" + std::to_string(dead) + "-abc");
  fs::create_directories(replaced);
  fs::create_directories(root / "runB");
  OutputDir out(root / "other", false);
  EXPECT_TRUE(fs::exists(root / "runA" / "stats.json"));
  EXPECT_FALSE(fs::exists(old));
  EXPECT_FALSE(fs::exists(replaced));  // runB was committed: the aside copy is garbage
}

TEST(OutputDir, WriteErrorsNameTheOutputFolderNotTheStaging) {
  // Issue 14.13: disk-full named ".OUT.partial-PID-hex/x", a folder the user never sees.
  auto root = fresh("outdir_full");
  const pid_t child = ::fork();
  if (child == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    rlimit limit{4096, 4096};  // files may not grow past 4 KiB: writes fail as on a full disk
    ::setrlimit(RLIMIT_FSIZE, &limit);
    OutputDir out(root / "run", false);
    const std::string m = error_of([&] { write_text_atomic(out.file("big.txt"), std::string(100000, 'x')); });
    std::ofstream(root / "message.txt") << m;
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  const std::string m = read_text(root / "message.txt");
  EXPECT_NE(m.find((root / "run" / "big.txt").string()), std::string::npos) << m;
  EXPECT_EQ(m.find(".partial"), std::string::npos) << m;
  EXPECT_NE(m.find("disk full"), std::string::npos) << m;
}

TEST(OutputDir, DisplayPathHidesStaging) {
  EXPECT_EQ(display_path("out/.run1.partial-host-12-ab3/stats/x.png"), fs::path("out/run1/stats/x.png"));
  EXPECT_EQ(display_path("out/.run1.partial-12-ab3/a"), fs::path("out/run1/a"));
  EXPECT_EQ(display_path("out/.notes/a"), fs::path("out/.notes/a"));
}
