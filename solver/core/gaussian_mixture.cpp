#include "solver/core/gaussian_mixture.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace canyon {
namespace {

constexpr double kLogSqrtTwoPi = 0.91893853320467274178;  // log(sqrt(2 pi))

double logNormal(double x, const GaussianComponent& c) {
  const double z = (x - c.mean) / c.sigma;
  return -0.5 * z * z - std::log(c.sigma) - kLogSqrtTwoPi;
}

void validate(const std::vector<double>& samples, const GaussianMixtureOptions& o) {
  if (o.components < 1) throw std::invalid_argument(fmt::format("Gaussian mixture: components {} < 1", o.components));
  if (o.max_iterations < 0)
    throw std::invalid_argument(fmt::format("Gaussian mixture: max_iterations {} < 0", o.max_iterations));
  if (!(o.tolerance > 0)) throw std::invalid_argument("Gaussian mixture: tolerance must be > 0");
  if (!(o.min_sigma > 0) || !std::isfinite(o.min_sigma))
    throw std::invalid_argument("Gaussian mixture: min_sigma must be finite and > 0");
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (!std::isfinite(samples[i]))
      throw std::invalid_argument(fmt::format("Gaussian mixture: sample {} is not finite ({})", i, samples[i]));
}

// E-step: responsibilities (row-major, n x K) and the mean log-likelihood per sample.
double expectation(const std::vector<double>& x, const std::vector<GaussianComponent>& c, std::vector<double>& resp) {
  const std::size_t k = c.size();
  resp.resize(x.size() * k);
  std::vector<double> log_weight(k);
  for (std::size_t j = 0; j < k; ++j) log_weight[j] = std::log(c[j].weight);
  double total = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    double* r = &resp[i * k];
    double top = -std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < k; ++j) {
      r[j] = log_weight[j] + logNormal(x[i], c[j]);
      top = std::max(top, r[j]);
    }
    // log-sum-exp: a sample far out in a tail underflows every density, not their ratio.
    double sum = 0;
    for (std::size_t j = 0; j < k; ++j) sum += (r[j] = std::exp(r[j] - top));
    for (std::size_t j = 0; j < k; ++j) r[j] /= sum;
    total += top + std::log(sum);
  }
  return total / static_cast<double>(x.size());
}

// M-step. A component that no sample takes any more is dropped (its mean would be 0/0), except a
// held first component, which keeps its mean and sigma.
void maximisation(const std::vector<double>& x, const std::vector<double>& resp, double min_sigma, bool hold_first,
                  std::vector<GaussianComponent>& c, std::string& note) {
  const std::size_t k = c.size();
  const double n = static_cast<double>(x.size());
  std::vector<GaussianComponent> next;
  for (std::size_t j = 0; j < k; ++j) {
    double nj = 0, sx = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      nj += resp[i * k + j];
      sx += resp[i * k + j] * x[i];
    }
    const bool held = hold_first && j == 0;
    if (!(nj > 1e-9 * n)) {
      if (held) { next.push_back({1e-9, c[0].mean, c[0].sigma}); continue; }
      note = "a component lost all its samples and was dropped";
      continue;
    }
    const double mean = held ? c[0].mean : sx / nj;
    double sq = 0;
    for (std::size_t i = 0; i < x.size(); ++i) sq += resp[i * k + j] * (x[i] - mean) * (x[i] - mean);
    next.push_back({nj / n, mean, std::max(std::sqrt(sq / nj), min_sigma)});
  }
  c = std::move(next);
}

// Equal-count groups of the sorted samples.
std::vector<GaussianComponent> initialComponents(const std::vector<double>& sorted, int k, double min_sigma) {
  std::vector<GaussianComponent> c;
  const std::size_t n = sorted.size();
  for (int j = 0; j < k; ++j) {
    const std::size_t begin = n * j / k, end = n * (j + 1) / k;
    double sum = 0;
    for (std::size_t i = begin; i < end; ++i) sum += sorted[i];
    const double m = static_cast<double>(end - begin);
    const double mean = sum / m;
    double sq = 0;
    for (std::size_t i = begin; i < end; ++i) sq += (sorted[i] - mean) * (sorted[i] - mean);
    c.push_back({m / static_cast<double>(n), mean, std::max(std::sqrt(sq / m), min_sigma)});
  }
  return c;
}

// EM from fit.components until the mean log-likelihood settles. Components end sorted by mean
// (a held first component stays first).
void runEm(const std::vector<double>& samples, const GaussianMixtureOptions& options, bool hold_first,
           GaussianMixtureFit& fit) {
  std::vector<double> resp;
  double previous = expectation(samples, fit.components, resp);
  double current = previous, change = std::numeric_limits<double>::infinity();
  while (fit.iterations < options.max_iterations) {
    maximisation(samples, resp, options.min_sigma, hold_first, fit.components, fit.note);
    ++fit.iterations;
    current = expectation(samples, fit.components, resp);
    change = std::abs(current - previous);
    if (change < options.tolerance) {
      fit.converged = true;
      break;
    }
    previous = current;
  }
  fit.mean_log_likelihood = current;
  if (!fit.converged)
    fit.note = fmt::format("not converged after {} iterations (last change {:.3g} per sample)", fit.iterations, change);
  std::sort(fit.components.begin() + (hold_first ? 1 : 0), fit.components.end(),
            [](const GaussianComponent& a, const GaussianComponent& b) { return a.mean < b.mean; });
}

}  // namespace

double mixtureDensity(const std::vector<GaussianComponent>& components, double x) {
  double p = 0;
  for (const GaussianComponent& c : components) p += c.weight * std::exp(logNormal(x, c));
  return p;
}

GaussianMixtureFit fitGaussianMixture(const std::vector<double>& samples, const GaussianMixtureOptions& options) {
  validate(samples, options);
  GaussianMixtureFit fit;
  fit.samples = static_cast<int>(samples.size());
  if (samples.empty()) {
    fit.converged = true;
    fit.note = "no samples";
    return fit;
  }
  std::vector<double> sorted = samples;
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> distinct = sorted;
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  std::vector<double> resp;

  if (distinct.size() <= static_cast<std::size_t>(options.components)) {
    // The likelihood is maximised by one narrowest-allowed component on each distinct value.
    for (double v : distinct) {
      const auto count = std::upper_bound(sorted.begin(), sorted.end(), v) - std::lower_bound(sorted.begin(), sorted.end(), v);
      fit.components.push_back({static_cast<double>(count) / static_cast<double>(sorted.size()), v, options.min_sigma});
    }
    if (distinct.size() < static_cast<std::size_t>(options.components))
      fit.note = fmt::format("{} distinct value{} for {} components: one component per value", distinct.size(),
                             distinct.size() == 1 ? "" : "s", options.components);
    fit.converged = true;
    fit.mean_log_likelihood = expectation(samples, fit.components, resp);
    return fit;
  }

  fit.components = initialComponents(sorted, options.components, options.min_sigma);
  runEm(samples, options, false, fit);
  return fit;
}

GaussianMixtureFit refineGaussianMixture(const std::vector<double>& samples, std::vector<GaussianComponent> start,
                                         const GaussianMixtureOptions& options, bool hold_first_mean) {
  validate(samples, options);
  if (start.empty()) throw std::invalid_argument("Gaussian mixture: no components to start from");
  for (const GaussianComponent& c : start)
    if (!(c.weight > 0) || !std::isfinite(c.mean) || !(c.sigma > 0) || !std::isfinite(c.sigma))
      throw std::invalid_argument("Gaussian mixture: a start component has a weight or sigma not > 0 or a non-finite mean");
  GaussianMixtureFit fit;
  fit.samples = static_cast<int>(samples.size());
  fit.components = std::move(start);
  double total = 0;
  for (GaussianComponent& c : fit.components) {
    c.sigma = std::max(c.sigma, options.min_sigma);
    total += c.weight;
  }
  for (GaussianComponent& c : fit.components) c.weight /= total;
  if (samples.empty()) {
    fit.converged = true;
    fit.note = "no samples";
    return fit;
  }
  runEm(samples, options, hold_first_mean, fit);
  return fit;
}

double bayesianInformationCriterion(const GaussianMixtureFit& fit, bool first_mean_held) {
  const double k = static_cast<double>(fit.components.size());
  const double parameters = 3 * k - 1 - (first_mean_held ? 1 : 0);  // weights sum to one
  const double n = static_cast<double>(fit.samples);
  return -2 * n * fit.mean_log_likelihood + parameters * std::log(std::max(n, 1.0));
}

}  // namespace canyon
