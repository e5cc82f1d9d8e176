#include "solver/ins/local_angles.h"

#include <algorithm>
#include <cmath>

#include "solver/geodesy.h"

namespace canyon::ins {

LocalAngles localAngles(const Mat3& r) {
  // Rz(h) Ry(p) Rx(r): the bottom row is (-sin p, cos p sin r, cos p cos r), the first column
  // (cos h cos p, sin h cos p, -sin p).
  LocalAngles a;
  a.pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double cos_pitch = std::hypot(r(2, 1), r(2, 2));
  if (cos_pitch < 1e-12) {  // gimbal lock: put the whole turn into the heading
    a.roll = 0;
    a.heading = std::atan2(-r(0, 1), r(1, 1));
    return a;
  }
  a.roll = std::atan2(r(2, 1), r(2, 2));
  a.heading = std::atan2(r(1, 0), r(0, 0));
  return a;
}

LocalAngles localAnglesAt(const Mat3& r_eb, const Vec3& position) {
  return localAngles(enuToEcefRotation(position).transpose() * r_eb);
}

}  // namespace canyon::ins
