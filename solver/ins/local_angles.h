#pragma once
// Roll, pitch and heading of an attitude in the local ENU frame: the inverse of
// ins::localAttitude (R_LB = Rz(heading) Ry(pitch) Rx(roll), body x forward, y left, z up), for
// outputs people read. The states never hold these angles (they hold R_EB on SO(3)).
#include "solver/measurements.h"

namespace canyon::ins {

struct LocalAngles {
  double roll = 0;     // rad, about the body x axis, in [-pi, pi]
  double pitch = 0;    // rad, in [-pi/2, pi/2] (positive: nose down, as Ry about the left axis)
  double heading = 0;  // rad, of the body x axis from east, counter-clockwise about up, in [-pi, pi]
};

// r_lb: body -> local ENU. At pitch +-pi/2 roll and heading are not separable: roll is then 0.
LocalAngles localAngles(const Mat3& r_lb);

// The same for R_EB (body -> ECEF) at an ECEF position.
LocalAngles localAnglesAt(const Mat3& r_eb, const Vec3& position);

}  // namespace canyon::ins
