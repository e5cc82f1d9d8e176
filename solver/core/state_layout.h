#pragma once
// Layout of one epoch's state vector. Loosely coupled: [X V B] (9). Tightly coupled adds one
// receiver clock bias per constellation and a common clock drift: [X V B dGPS dGLO dGAL dBDS drift] (14).
// All components are Euclidean, so an update is x += dx (the strapdown attitude below is not:
// core/state_manifold.h).
#include <Eigen/Core>
#include <cstdint>
#include <string_view>

#include "solver/gnss/system.h"

namespace canyon {

using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
using StateKey = std::int64_t;  // epoch index, increasing with time

enum class Coupling { Loose, Tight };

struct StateLayout {
  static constexpr int kPosition = 0;   // ECEF, m
  static constexpr int kVelocity = 3;   // ECEF, m/s
  static constexpr int kAccelBias = 6;  // body frame, m/s^2
  static constexpr int kClock = 9;      // one per GnssSystem, m (clock bias * c)
  static constexpr int kClockDrift = kClock + kNumSystems;  // m/s, common to all systems
  static constexpr int kLooseDim = 9;
  static constexpr int kTightDim = kClockDrift + 1;

  static constexpr int dimension(Coupling c) { return c == Coupling::Loose ? kLooseDim : kTightDim; }
  // The strapdown INS (imu.mechanisation strapdown) appends its own blocks after the GNSS state, so
  // every GNSS factor reads X, V and the clocks where it always has: [.. phi Bg] with phi the
  // rotation vector of R_EB (body -> ECEF) and Bg the gyro bias (body frame, rad/s). For LC this
  // is ins::InsStateLayout exactly: [X V Ba phi Bg] (15); TC: [X V Ba clocks drift phi Bg] (20).
  static constexpr int attitudeIndex(Coupling c) { return dimension(c); }
  static constexpr int gyroBiasIndex(Coupling c) { return dimension(c) + 3; }
  static constexpr int strapdownDimension(Coupling c) { return dimension(c) + 6; }
  static constexpr int clockIndex(GnssSystem s) { return kClock + static_cast<int>(s); }
};

inline std::string_view couplingName(Coupling c) { return c == Coupling::Loose ? "LC" : "TC"; }

}  // namespace canyon
