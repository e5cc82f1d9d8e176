#pragma once
// Quantiles for consistency tests: the value a chi-square variable with `dof` degrees of freedom
// exceeds with probability `tail` (Wilson-Hilferty's cube-root normal approximation, within 1 %
// for dof >= 3 at the tails used by innovation tests). Throws std::invalid_argument for dof < 1 or
// tail outside (0, 1).
namespace canyon {

double chiSquareUpperQuantile(int dof, double tail);
// z with P(N(0, 1) > z) = tail (bisection on erfc); tail in (0, 1).
double normalUpperQuantile(double tail);

}  // namespace canyon
