#pragma once
// The damped step of Levenberg-Marquardt, written once for the fits that
// solve normal equations (imaging's shaded-sphere fit, flow's Beverloo fit):
// solve (N + lambda D) delta = rhs with D = diag(max(N_ii, floor)), try the
// step, and raise lambda until the caller accepts one. Each fit keeps its own
// schedule (LmSchedule) and its own test of convergence.
#include <algorithm>

#include <Eigen/Dense>

namespace ptv {

/// How lambda moves within and between iterations.
struct LmSchedule {
  double down = 10;              ///< lambda /= down after an accepted step ...
  double min_lambda = 1e-12;     ///< ... but not below this
  double up = 10;                ///< lambda *= up after a rejected step
  int max_tries = 30;            ///< tries per iteration
  double diagonal_floor = 0;     ///< D_ii = max(N_ii, floor): a zero column still gets damped
};

/// What the caller made of a trial step.
enum class LmStep {
  accepted,  ///< the cost fell (the caller took the step): lambda goes down, the iteration ends
  rejected,  ///< no better (or outside the domain): lambda goes up, another try
  stop,      ///< no step to try (e.g. non-finite): the iteration ends unimproved
};

/// One iteration; `try_step(delta)` returns an LmStep. True if a step was
/// accepted; false when the tries ran out or the caller stopped.
template <class Matrix, class Vector, class TryStep>
bool lm_iteration(const Matrix& N, const Vector& rhs, double& lambda, const LmSchedule& s, TryStep&& try_step) {
  for (int t = 0; t < s.max_tries; ++t) {
    Matrix damped = N;
    for (Eigen::Index c = 0; c < N.rows(); ++c) damped(c, c) += lambda * std::max(N(c, c), s.diagonal_floor);
    const Vector delta = damped.ldlt().solve(rhs);
    switch (try_step(delta)) {
      case LmStep::accepted:
        lambda = std::max(s.min_lambda, lambda / s.down);
        return true;
      case LmStep::rejected:
        lambda *= s.up;
        break;
      case LmStep::stop:
        return false;
    }
  }
  return false;
}

}  // namespace ptv
