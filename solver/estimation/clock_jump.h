#pragma once
// Receiver clock jumps: many receivers steer their clock by whole milliseconds, which moves every
// pseudorange of an epoch by c * 1 ms (about 300 km) at once. No satellite, atmosphere or multipath
// error comes near half of that, so a median residual that large is a jump, taken out in whole
// milliseconds so that the pseudoranges after it are what they would have been without it.
#include "solver/estimation/estimator.h"
#include "solver/geodesy.h"

namespace canyon {

constexpr double kClockJumpStepM = kSpeedOfLight * 1e-3;  // c * 1 ms

// The jump (a multiple of kClockJumpStepM, m) the epoch's residuals at the predicted state show;
// 0 when they show none.
double receiverClockJump(const EpochResiduals& predicted);

}  // namespace canyon
