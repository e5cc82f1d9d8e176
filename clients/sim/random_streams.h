#pragma once
// Independent random streams of one scenario seed, one per simulated component. Separate streams
// keep components from disturbing each other: switching the IMU off, or the buildings, leaves the
// drive, the clocks and the GNSS noise of the same seed unchanged.
#include <cstdint>
#include <random>

namespace canyon::sim {

enum class RandomStream : std::uint32_t { Drive = 1, City, SatelliteClocks, ReceiverClock, Signals, Imu, Odometry, ImuScaleFactor };

inline std::mt19937_64 makeStream(std::uint64_t seed, RandomStream stream) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(stream)};
  return std::mt19937_64(seq);
}

}  // namespace canyon::sim
