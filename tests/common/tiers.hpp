#pragma once
// Two tiers for every accuracy figure, both asserted on every run:
//   target  the product's number from the issues (never loosened);
//   guard   a regression guard near the value measured when the test was
//           written (its comment gives the value and the date), so a change
//           that makes things worse fails even while the target still holds.
// A target the code does not meet yet is declared `Target::missed`: the default
// run then asserts that it is still missed (a figure that starts meeting it
// fails with "declare it met", so the declaration stays true and its guard
// moves to the new value), and the `targets` runs (PTV_ASSERT_TARGETS set)
// assert the target itself. A guard looser than a met target guards nothing
// and is refused.
#include <cstdio>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

namespace ptv::test {

enum class Better { Higher, Lower };

struct Target {
  double value;
  bool met = true;  ///< false: a known miss (the default run asserts it is still missed)
  static Target missed(double v) { return {v, false}; }
};

/// Whether `value` is on the good side of `bound` (equal counts as good).
inline bool within(double value, double bound, Better better) {
  return better == Better::Higher ? value >= bound : value <= bound;
}

/// `v` with 6 significant digits, for the messages.
inline std::string figure_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

inline bool targets_asserted() { return std::getenv("PTV_ASSERT_TARGETS") != nullptr; }

/// Prints `what` with its measured value, target and guard, and asserts both tiers.
inline void expect_tiers(const std::string& what, double value, Better better, Target target, double guard) {
  const char* op = better == Better::Higher ? ">=" : "<=";
  const bool target_ok = within(value, target.value, better), guard_ok = within(value, guard, better);
  std::printf("  [tiers] %s: measured %.6g | target %s %.6g (%s%s) | guard %s %.6g (%s)\n", what.c_str(), value, op,
              target.value, target_ok ? "met" : "NOT MET", target.met ? "" : ", known miss", op, guard,
              guard_ok ? "ok" : "BROKEN");
  const std::string v = figure_text(value), t = figure_text(target.value), g = figure_text(guard);
  EXPECT_TRUE(guard_ok) << what << " = " << v << " breaks its regression guard " << op << " " << g << " (target "
                        << op << " " << t << ")";
  if (target.met || targets_asserted()) {
    EXPECT_TRUE(target_ok) << what << " = " << v << " misses its target " << op << " " << t;
    if (target.met) {
      EXPECT_TRUE(within(guard, target.value, better))
          << what << ": guard " << g << " is looser than its met target " << t;
    }
  } else {
    EXPECT_FALSE(target_ok) << what << " = " << v << " now meets its target " << op << " " << t
                            << ": declare it met and move the guard " << g << " to the new value";
  }
}

}  // namespace ptv::test
