#pragma once
// The state transition between two epochs, x_k = F x_{k-1} + u + w, w ~ N(0, Q). It stacks the
// paper's motion model (22)-(24) (position, accelerometer bias), INS factor (26)-(29) (velocity),
// and for tight coupling the clock random walk with drift. The EKF predicts with it and the FGO's
// transition factor is built from the same object, so the two use one model.
#include "solver/core/estimator_options.h"
#include "solver/core/imu_integration.h"
#include "solver/core/state_layout.h"

namespace canyon {

struct ProcessModel {
  MatX F;
  VecX u;
  VecX sigmas;  // Q = diag(sigmas^2)
  bool used_imu = false;
};

// previous_position anchors R_GL and gravity for the interval.
ProcessModel makeProcessModel(Coupling coupling, const ImuIncrement& imu, const Vec3& previous_position,
                              const ProcessNoise& noise);

}  // namespace canyon
