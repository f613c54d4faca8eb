// The two-tier helper (tiers.hpp) fails when it should: a regression past the
// guard but still within the target (the 11x regression issue 25 found
// unguarded: 0.013 px measured, 0.15 px target), a missed target, a guard
// looser than a met target, and a known miss that is met after all.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "tiers.hpp"

namespace ptv::test {
namespace {

TEST(Tiers, BothTiersHoldingPasses) {
  expect_tiers("rmse_px", 0.013, Better::Lower, {0.15}, 0.02);
  expect_tiers("recall", 1.0, Better::Higher, {0.995}, 0.998);
  expect_tiers("switches", 0, Better::Lower, {0}, 0);  // equal to both bounds: met
  if (!targets_asserted()) expect_tiers("recall", 0.579, Better::Higher, Target::missed(0.995), 0.55);
}

TEST(Tiers, KnownMissIsAssertedAsATargetInTheTargetsRun) {
  if (!targets_asserted()) {
    setenv("PTV_ASSERT_TARGETS", "1", 1);
    EXPECT_NONFATAL_FAILURE(expect_tiers("recall", 0.579, Better::Higher, Target::missed(0.995), 0.55),
                            "misses its target");
    unsetenv("PTV_ASSERT_TARGETS");
  }
}

TEST(Tiers, GuardBreaksWhileTheTargetStillHolds) {
  // 11x the measured 0.013 px: within the 0.15 px target, past the 0.02 px guard.
  EXPECT_NONFATAL_FAILURE(expect_tiers("rmse_px", 0.143, Better::Lower, {0.15}, 0.02), "regression guard");
  EXPECT_NONFATAL_FAILURE(expect_tiers("recall", 0.996, Better::Higher, {0.995}, 0.998), "regression guard");
  // A known miss that gets worse still breaks its guard (in the targets run its target too).
  if (!targets_asserted()) {
    EXPECT_NONFATAL_FAILURE(expect_tiers("recall", 0.50, Better::Higher, Target::missed(0.995), 0.55),
                            "regression guard");
  }
}

/// The messages of the failures `f` reports (without failing this test).
template <class F>
std::vector<std::string> failures_of(F f) {
  ::testing::TestPartResultArray results;
  {
    ::testing::ScopedFakeTestPartResultReporter reporter(
        ::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD, &results);
    f();
  }
  std::vector<std::string> m;
  for (int i = 0; i < results.size(); ++i) m.push_back(results.GetTestPartResult(i).message());
  return m;
}

bool any_contains(const std::vector<std::string>& messages, const std::string& part) {
  for (const auto& m : messages)
    if (m.find(part) != std::string::npos) return true;
  return false;
}

// A met target's guard is at least as strict, so missing the target breaks both.
TEST(Tiers, MissedTargetFails) {
  for (const auto& m : {failures_of([] { expect_tiers("rmse_px", 0.16, Better::Lower, {0.15}, 0.02); }),
                        failures_of([] { expect_tiers("switches", 1, Better::Lower, {0}, 0); })}) {
    ASSERT_EQ(m.size(), 2u);
    EXPECT_TRUE(any_contains(m, "misses its target")) << m[0];
    EXPECT_TRUE(any_contains(m, "regression guard")) << m[0];
  }
}

TEST(Tiers, GuardLooserThanAMetTargetIsRefused) {
  EXPECT_NONFATAL_FAILURE(expect_tiers("rmse_px", 0.01, Better::Lower, {0.05}, 0.06), "looser than its met target");
}

TEST(Tiers, KnownMissThatIsMetMustBeDeclared) {
  if (targets_asserted()) GTEST_SKIP() << "PTV_ASSERT_TARGETS set: known misses are asserted as targets";
  EXPECT_NONFATAL_FAILURE(expect_tiers("recall", 0.996, Better::Higher, Target::missed(0.995), 0.55),
                          "declare it met");
}

}  // namespace
}  // namespace ptv::test
