#pragma once
// One-dimensional Gaussian mixture fitted by expectation-maximisation, as the paper fits three
// components to pseudorange errors and residuals (Figs. 10-12).
//
// Initialisation is deterministic: the sorted samples are cut into `components` groups of equal
// count and each component starts at its group's mean, standard deviation and share. EM stops
// when the mean log-likelihood per sample changes by less than `tolerance` between iterations,
// or after `max_iterations`. Sigmas never fall below `min_sigma`, so a component sitting on
// identical values stays finite instead of collapsing to a spike of infinite likelihood. Data with
// fewer distinct values than components get one component per distinct value. Nothing returned is
// NaN; an empty sample gives no components. Components are sorted by mean, ascending.
#include <string>
#include <vector>

namespace canyon {

struct GaussianComponent {
  double weight = 0;  // share of the samples, components sum to 1
  double mean = 0;
  double sigma = 0;   // standard deviation
};

struct GaussianMixtureOptions {
  int components = 3;          // the paper's three (LOS, multipath, NLOS)
  int max_iterations = 5000;   // EM converges linearly: slowly when components overlap
  double tolerance = 1e-7;     // change of the mean log-likelihood per sample that ends EM
  double min_sigma = 0.01;     // same unit as the samples (m): floor on every sigma
};

struct GaussianMixtureFit {
  std::vector<GaussianComponent> components;  // sorted by mean
  int samples = 0;
  int iterations = 0;           // EM iterations run
  bool converged = false;       // the tolerance was met (true as well when there was nothing to iterate)
  double mean_log_likelihood = 0;  // per sample, at the returned parameters
  std::string note;             // why fewer components than asked, or why EM did not converge; empty otherwise
};

// Throws std::invalid_argument for components < 1, max_iterations < 0, tolerance or min_sigma
// not > 0, or a non-finite sample (named by index).
GaussianMixtureFit fitGaussianMixture(const std::vector<double>& samples, const GaussianMixtureOptions& options = {});

// EM from the given start (a warm start as a window of samples slides), weights renormalised and
// sigmas floored. With hold_first_mean the first component keeps its mean and stays first, the
// others sorted by mean: a core whose offset another unknown absorbs (a receiver clock absorbs a
// common pseudorange offset, so only the core's spread and the others' offsets from it are
// observable). Throws std::invalid_argument as fitGaussianMixture does, and for an empty start or
// a start component with weight or sigma not > 0.
GaussianMixtureFit refineGaussianMixture(const std::vector<double>& samples, std::vector<GaussianComponent> start,
                                         const GaussianMixtureOptions& options, bool hold_first_mean);

// BIC = -2 log L + p log n of a fit (p: free parameters, fewer by one when the first mean is held);
// the lower, the better the number of components is supported by the samples.
double bayesianInformationCriterion(const GaussianMixtureFit& fit, bool first_mean_held);

// The mixture's probability density at x.
double mixtureDensity(const std::vector<GaussianComponent>& components, double x);

}  // namespace canyon
