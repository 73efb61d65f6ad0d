#pragma once
// Order statistics of samples. Two quantile rules, because two callers need different ones:
// the map analysis picks an actual sample (its StepSize and C-space are sample values), the
// benchmark tables interpolate between the two nearest samples.
#include <vector>

namespace torrt {

/// The sample of rank round(q (n - 1)) in sorted order, q in [0, 1] (nearest rank, no
/// interpolation). Returns 0 for an empty vector. Every value takes part, NaN included.
double nearestRankQuantile(std::vector<double> values, double q);

/// Linear interpolation between the two samples around position q (n - 1) in sorted order, over
/// the finite values only; NaN when none is finite.
double interpolatedQuantile(std::vector<double> values, double q);

}  // namespace torrt
