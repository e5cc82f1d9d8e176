#include "clients/sim/receiver_clock.h"

#include <cmath>

namespace canyon::sim {

ReceiverClock::ReceiverClock(const ReceiverClockOptions& options, std::mt19937_64& rng) : options_(options) {
  std::uniform_real_distribution<double> initial(-options.initial_bias_max_m, options.initial_bias_max_m);
  bias_ = initial(rng);
  drift_ = options.initial_drift_sigma_mps * normal_(rng);
  for (GnssSystem s : kAllSystems) {
    const double isb = options.inter_system_bias_sigma_m * normal_(rng);  // drawn for all: stable stream
    inter_system_[index(s)] = s == GnssSystem::GPS ? 0.0 : isb;
  }
}

void ReceiverClock::advance(double dt, std::mt19937_64& rng) {
  const double root = std::sqrt(dt);
  bias_ += drift_ * dt + options_.bias_random_walk_m * root * normal_(rng);
  drift_ += options_.drift_random_walk_mps * root * normal_(rng);
}

}  // namespace canyon::sim
