#pragma once
// Robust straight-line fit m = a + b (t - t_ref) with an uncertainty on the
// slope that allows for serially correlated residuals.
//
// Fit: Huber M-estimator by iteratively reweighted least squares (scale from
// the MAD of the residuals), started from a median-based line, so isolated
// spikes do not move the slope.
// Uncertainty: sandwich variance on the Huber scores psi, inflated by
// tau = S_psi(0) / var(psi), the scores' spectral density at zero frequency
// over their variance, from an AR(p) model fitted by Burg's method with p
// chosen by AIC (p <= max_ar_order): the standard error for an effective
// sample size n / tau. tau > 1 for slowly correlated noise; tau < 1 when
// periodic ringing (no power at zero frequency) dominates the variance. Load-cell noise is strongly correlated at
// 100 samples/s (AR(1) rho ~ 0.9 per sample), where the plain OLS standard
// error is several times too small.
#include <cstddef>
#include <optional>
#include <span>

namespace ptv::flow {

struct LineFitOptions {
  double huber_k = 1.345;  ///< Huber tuning constant, in units of the robust residual scale
  int max_iterations = 50;
  int max_ar_order = 40;   ///< highest AR order tried for the residual spectrum (samples)
  /// Use this integrated autocorrelation time (samples) instead of estimating
  /// it, e.g. one measured on a longer stretch of the same load cell.
  std::optional<double> integrated_autocorr;
};

struct LineFit {
  double t_ref_s = 0;             ///< s, centre of the fitted times (intercept refers to it)
  double intercept_g = 0;         ///< g, fitted mass at t_ref_s
  double slope_g_s = 0;           ///< g/s
  double slope_stderr_g_s = 0;    ///< g/s, standard error allowing for correlated residuals
  double slope_stderr_white_g_s = 0;  ///< g/s, the naive (independent residuals) standard error
  double intercept_stderr_g = 0;  ///< g, same for intercept_g
  double residual_scale_g = 0;    ///< g, robust scale (1.4826 MAD) of the residuals
  double residual_rms_g = 0;      ///< g
  double rho1 = 0;                ///< lag-1 autocorrelation of the residual scores
  double integrated_autocorr = 1;  ///< tau (samples): variance inflation for correlated residuals
  std::size_t bandwidth = 0;      ///< AR order chosen for the residual spectrum (0 when tau was given)
  std::size_t n = 0;              ///< samples used
  std::size_t n_downweighted = 0;  ///< samples with Huber weight < 1 (outliers, ringing peaks)
  double t_start_s = 0, t_end_s = 0;  ///< s, first and last time fitted
  double at(double t_s) const { return intercept_g + slope_g_s * (t_s - t_ref_s); }
};

/// Fits t (s) and m (g), equal length, n >= 3 with distinct times.
/// Throws InputError on fewer points or zero time spread; NumericalError if the
/// data are not finite.
LineFit fit_line_robust(std::span<const double> t_s, std::span<const double> m_g, const LineFitOptions& options = {});

}  // namespace ptv::flow
