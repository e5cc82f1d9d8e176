#pragma once
// Pseudorange factor (32): e = |SV - X| + sagnac + delta_sys - rho_corrected, one per satellite,
// sigma^2 from the elevation / C/N0 model (17). Needs a tightly coupled state. With an antenna
// offset (a strapdown state, antenna_offset.h) X is the IMU and the range is the antenna's.
#include "solver/core/factor.h"
#include "solver/factors/antenna_offset.h"
#include "solver/measurements.h"

namespace canyon {

class PseudorangeFactor final : public Factor {
 public:
  PseudorangeFactor(StateKey key, const SatelliteObservation& obs, double variance,
                    std::optional<AntennaOffset> offset = std::nullopt);
  std::string_view type() const override { return "pseudorange"; }
  void evaluate(const std::vector<const VecX*>& states, VecX& error, std::vector<MatX>* jacobians) const override;
  const SatelliteObservation& observation() const { return obs_; }
  double sigma() const { return 1.0 / sqrt_information_(0, 0); }

 private:
  SatelliteObservation obs_;
  double corrected_;  // pseudorange with satellite clock, iono and tropo applied
  std::optional<AntennaOffset> offset_;
};

}  // namespace canyon
