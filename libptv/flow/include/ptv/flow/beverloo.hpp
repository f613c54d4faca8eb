#pragma once
// Beverloo's law in 2D and its fit to flow rates against exit width.
//
//   Q [grains/s] = C (phi_b / a) sqrt(g) (W - k d)^(3/2)
//
// with a = pi d^2 / 4 the grain's cross-section (mm^2), phi_b the bulk
// packing fraction, g = 9806.65 mm/s^2, W and d in mm. Dimensions:
// (1/mm^2) (mm^0.5/s) (mm^1.5) = 1/s. C and k are dimensionless.
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "ptv/core/config.hpp"
#include "ptv/core/units.hpp"

namespace ptv::flow {

struct BeverlooOptions {
  double diameter_mm = units::paper_diameter_mm;  ///< mm, grain diameter d
  double phi_b = 0.82;        ///< bulk (2D) packing fraction
  double c_start = 0.6;       ///< starting C for the fit
  double k_start = 1.5;       ///< starting k (reduced if W_min - k d would not be > 0)
  int max_iterations = 200;
};

/// Q in grains/s for exit width W_mm; 0 when W <= k d.
double beverloo_q_grains_s(double W_mm, double C, double k, const BeverlooOptions& options = {});

struct BeverlooPoint {
  double W_mm = 0;                 ///< mm, exit width
  double q_grains_s = 0;           ///< grains/s, measured flow rate (> 0)
  std::optional<double> sigma;     ///< grains/s, its standard error if known (> 0)
};

struct BeverlooFit {
  double C = 0, C_stderr = 0;      ///< dimensionless
  double k = 0, k_stderr = 0;      ///< dimensionless (k d is in mm)
  double corr_Ck = 0;              ///< correlation of the C and k estimates
  double chi2 = 0;                 ///< sum of squared (weighted) residuals
  int dof = 0;                     ///< points - 2
  double reduced_chi2 = 0;         ///< chi2 / dof (0 when dof = 0)
  bool weighted = false;           ///< all points had sigma: covariance from sigmas
  std::size_t n_points = 0, n_widths = 0;
  int iterations = 0;
  std::vector<double> residuals;   ///< grains/s, measured - model, per point
};

/// Levenberg-Marquardt fit of C and k. Covariance: (J^T W J)^-1, scaled by
/// the residual variance chi2/dof when the points carry no sigma (when every
/// point has a sigma the covariance is from the sigmas alone and
/// reduced_chi2 tells whether they are consistent). Throws InputError for
/// fewer than 3 distinct W, non-positive or non-finite W or Q, and
/// NumericalError if the fit does not converge.
BeverlooFit fit_beverloo(const std::vector<BeverlooPoint>& points, const BeverlooOptions& options = {});

/// [beverloo] diameter_mm, phi_b (and flow.diameter_mm as a fallback for d).
BeverlooOptions beverloo_options_from_config(const Config& config);

nlohmann::json to_json(const BeverlooFit& fit, const BeverlooOptions& options);

}  // namespace ptv::flow
