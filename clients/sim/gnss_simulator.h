#pragma once
// One epoch of simulated pseudoranges. For every satellite above the elevation mask, at the
// receiver's true position:
//   - satellite position and velocity at transmission time (light time iterated on predictRange);
//   - the building skyline towards it decides the path: LOS, LOS with multipath (within the margin
//     above the skyline, with a probability), or blocked; blocked signals are received as NLOS with
//     a probability that falls with the depth below the skyline, or not at all. Reception and multipath decisions are persistent in time
//     (Gauss-Markov per satellite), so satellites do not flicker from epoch to epoch;
//   - C/N0 from elevation, weaker for multipath and NLOS; the error from the path's component;
//   - pseudorange = predictRange(sat, rx).range + receiver_clock[sys] - satellite_clock + iono + tropo + error,
//     with the reported satellite_clock, iono and tropo (exactly the applied ones unless the
//     atmosphere residual fractions are set).
#include <random>
#include <vector>

#include "clients/sim/city_model.h"
#include "clients/sim/constellation.h"
#include "clients/sim/gauss_markov.h"
#include "clients/sim/receiver_clock.h"
#include "clients/sim/scenario.h"
#include "clients/sim/simulated_truth.h"
#include "clients/sim/street_grid.h"
#include "solver/gnss/weighting.h"

namespace canyon::sim {

struct SimulatedEpoch {
  PseudorangeEpoch epoch;
  std::vector<ObservationTruth> truth;  // aligned with epoch.observations
  int above_mask = 0;
  int blocked_not_received = 0;
};

class GnssSimulator {
 public:
  GnssSimulator(const ScenarioOptions& options, const CityModel& city, const StreetGrid& grid,
                std::mt19937_64 satellite_clock_rng, std::mt19937_64 signal_rng);

  // Call once per epoch, in time order, at the configured GNSS rate.
  SimulatedEpoch simulate(GpsNanos time, const Vec3& receiver_ecef, const Vec3& receiver_velocity_ecef,
                          const Eigen::Vector2d& grid_position, const ReceiverClock& clock);

  // The LOS standard deviation used for a signal (sigma0 of the scenario, shape of the paper's (17)).
  static double losSigma(const SignalOptions& signal, double elevation, double cn0);

 private:
  struct Channel {
    SatelliteOrbit orbit;
    double clock_offset_s = 0, clock_drift = 0;
    double iono_residual_fraction = 0, tropo_residual_fraction = 0;
    GaussMarkov reception, multipath_choice, multipath_error, nlos_error;
  };
  ScenarioOptions options_;
  const CityModel& city_;
  StreetGrid grid_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  std::vector<Channel> channels_;
};

}  // namespace canyon::sim
