#pragma once
// Lines of many samples reduced to what a figure's pixels can show.
//
// gnuplot draws every point it is given: a 1M-sample load-cell series took 4 min
// and 255 MB for a 1000 px wide figure. Per pixel column, a line drawn through the
// column's first sample, its lowest, its highest and its last (in x order) covers
// the same pixels as the line through all of them, so at most 4 samples a column
// are kept: O(columns) points, whatever the series' length.
#include <cstddef>
#include <vector>

namespace ptv::plot {

/// The samples of the line y(x) (x ascending) that a plot `columns` px wide over
/// [x0, x1] keeps: in each column, the first and last sample and those of the
/// column's minimum and maximum y (the first of equal ones), as indices into
/// x / y in ascending order. Samples with a non-finite x or y are dropped; those
/// outside [x0, x1] count to the edge column. A column of at most 4 samples
/// keeps all of them, so a short series comes back whole. Needs columns >= 1
/// and x0 < x1 (else every finite sample is kept).
std::vector<std::size_t> min_max_per_column(const std::vector<double>& x, const std::vector<double>& y, double x0,
                                            double x1, int columns);

}  // namespace ptv::plot
