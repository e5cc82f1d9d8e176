#pragma once
// Distance, speed and acceleration along the path as functions of time, built phase by phase.
// A speed change from v0 to v0 + dv over T seconds has the acceleration pulse
//   a(tau) = (2 dv / T) sin^2(pi tau / T),
// which starts and ends at zero with zero jerk, so acceleration and jerk are continuous over the
// whole drive and the IMU sees realistic forces. Holding and cruising have constant speed.
// Every phase has closed-form s, v and a, so velocity integrates exactly to distance.
#include <vector>

namespace canyon::sim {

struct MotionAlongPath {
  double s = 0;  // m along the path
  double v = 0;  // m/s
  double a = 0;  // m/s^2 along the path
};

class SpeedProfile {
 public:
  // Starts at rest at s = 0, t = 0.
  SpeedProfile() = default;

  // Keep the current speed for `duration` seconds (standing still when the speed is 0).
  void hold(double duration);
  // Keep the current (positive) speed over `distance` metres.
  void cruise(double distance);
  // Change the speed to `target` with the given peak acceleration (magnitude); a small change
  // takes at least 1 s, with a lower peak.
  void change(double target, double peak_acceleration);
  // Change the speed to `target` over exactly `distance` metres (needs current + target > 0).
  void changeOver(double target, double distance);

  // Distance covered by change(target, peak) from speed v0.
  static double changeDistance(double v0, double target, double peak_acceleration);

  double endTime() const { return t_end_; }
  double endDistance() const { return s_end_; }
  double endSpeed() const { return v_end_; }

  // State at time t (seconds since the start). Before 0 the car is at the start; after the end it
  // keeps the final speed.
  MotionAlongPath at(double t) const;

 private:
  struct Phase {
    double t0 = 0, duration = 0, s0 = 0, v0 = 0, dv = 0;
  };
  void add(double duration, double dv);
  static MotionAlongPath evaluate(const Phase& p, double tau);

  std::vector<Phase> phases_;
  double t_end_ = 0, s_end_ = 0, v_end_ = 0;
};

}  // namespace canyon::sim
