#pragma once
// Where the strapdown blocks of a state lie for one coupling (core/state_layout.h): the INS
// factors read LC [X V Ba phi Bg] and TC [X V Ba clocks drift phi Bg] through these offsets.
#include <string>
#include <vector>

#include "solver/core/state_layout.h"

namespace canyon {

struct StrapdownOffsets {
  explicit StrapdownOffsets(Coupling c)
      : attitude(StateLayout::attitudeIndex(c)), gyro_bias(StateLayout::gyroBiasIndex(c)),
        dimension(StateLayout::strapdownDimension(c)) {}

  // Throws std::invalid_argument unless there are two states of exactly this layout's size (a
  // state of the other coupling would put the attitude where the clocks are).
  void check(const char* factor, const std::vector<const VecX*>& states) const;

  int attitude;
  int gyro_bias;
  int dimension;
};

}  // namespace canyon
