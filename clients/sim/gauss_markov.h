#pragma once
// A stationary first-order Gauss-Markov process with unit variance, sampled at a fixed step:
//   x[k+1] = phi x[k] + sqrt(1 - phi^2) w[k],  phi = exp(-step / correlation_time),  w ~ N(0, 1).
// Every sample is N(0, 1) (the process starts in its stationary distribution), so scaling it gives
// an error with exactly the configured marginal distribution and a realistic correlation in time.
// A correlation time of 0 gives white noise.
#include <cmath>
#include <random>

namespace canyon::sim {

class GaussMarkov {
 public:
  GaussMarkov() = default;
  GaussMarkov(double correlation_time_s, double step_s, std::mt19937_64& rng)
      : phi_(correlation_time_s > 0 ? std::exp(-step_s / correlation_time_s) : 0.0),
        innovation_(std::sqrt(1 - phi_ * phi_)) {
    value_ = normal_(rng);
  }

  double value() const { return value_; }
  double step(std::mt19937_64& rng) {
    value_ = phi_ * value_ + innovation_ * normal_(rng);
    return value_;
  }

 private:
  double phi_ = 0, innovation_ = 1, value_ = 0;
  std::normal_distribution<double> normal_;
};

// P(N(0,1) <= z): turns a Gauss-Markov sample into a uniform one for persistent yes/no decisions.
inline double standardNormalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

}  // namespace canyon::sim
