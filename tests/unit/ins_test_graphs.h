#pragma once
// Strapdown INS factor graphs for the smoother tests: canyon-sim's noise-free raw IMU of a drive
// with turns, one state per second in the coupling's strapdown layout (LC [X V Ba phi Bg], TC
// [X V Ba clocks drift phi Bg]), a prior on the first state away from the truth, between
// consecutive states the factors of solver/estimation/strapdown_interval (preintegration, bias
// random walk, for TC the clocks' random walk), and every second a position fix (LC, sigma 1 m)
// or pseudoranges from fixed GPS and BeiDou satellites (TC, sigma 2 m). The truth (biases zero,
// clocks a linear drift) is known at every state.
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "ins_test_support.h"
#include "solver/core/smoother.h"
#include "solver/estimation/strapdown_interval.h"
#include "solver/factors/position_fix_factor.h"
#include "solver/factors/prior_factor.h"
#include "solver/factors/pseudorange_factor.h"
#include "solver/gnss/pseudorange_model.h"
#include "solver/ins/so3.h"

namespace canyon::test {

struct InsGraphOptions {
  Coupling coupling = Coupling::Loose;
  double start_s = 20;             // into the drive: moving, with turns ahead
  double duration_s = 40;
  std::uint64_t seed = 3;
  double fix_sigma = 1.0;          // m (LC)
  double pseudorange_sigma = 2.0;  // m (TC)
  int satellites = 10;
  int key_stride = 10;             // epoch k has key k * key_stride (room for a late state)
  // What the factors assume (the simulated IMU is noise-free): a MEMS IMU ten times noisier than
  // the consumer default. At the default's 0.1 m/s/sqrt(h) a 1 s preintegration pins velocity to
  // 2 mm/s against 1 m fixes, and the problem is so stiff in attitude that neither smoother
  // converges within its iteration limit from a start a degree off (docs/models.md).
  ins::ImuNoise noise = [] {
    ins::ImuNoise n;
    n.velocity_random_walk = 1.0;  // m/s/sqrt(h)
    n.angle_random_walk = 3.0;     // deg/sqrt(h)
    return n;
  }();
};

class InsGraph {
 public:
  explicit InsGraph(const InsGraphOptions& o) : o_(o), run_(rawImu(o.start_s + o.duration_s + 2)) {
    std::mt19937_64 rng(o.seed);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> uniform;
    const Vec3 origin = run_.state(0).position;
    const Mat3 r_gl = enuToEcefRotation(origin);
    for (int i = 0; i < o.satellites; ++i) {
      const double az = uniform(rng) * 2 * M_PI, el = (15 + 70 * uniform(rng)) * M_PI / 180;
      const Vec3 los(std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el));
      satellites_.push_back({i % 2 ? GnssSystem::BeiDou : GnssSystem::GPS, i + 1, origin + r_gl * los * 2.2e7});
    }
    for (int k = 0; k < epochs(); ++k) {
      const VecX x = truth(k);
      std::vector<FactorPtr>& m = measurements_[k];
      if (o.coupling == Coupling::Loose) {
        const Vec3 z = x.segment<3>(StateLayout::kPosition) + o.fix_sigma * Vec3(normal(rng), normal(rng), normal(rng));
        m.push_back(std::make_shared<PositionFixFactor>(key(k), z, Mat3::Identity() * o.fix_sigma * o.fix_sigma));
        continue;
      }
      for (const Satellite& s : satellites_) {
        SatelliteObservation obs;
        obs.system = s.system;
        obs.prn = s.prn;
        obs.sat_position = s.position;
        obs.cn0 = 45;
        obs.pseudorange = predictRange(s.position, x.segment<3>(StateLayout::kPosition)).range +
                          x(StateLayout::clockIndex(s.system)) + o.pseudorange_sigma * normal(rng);
        m.push_back(std::make_shared<PseudorangeFactor>(key(k), obs, o.pseudorange_sigma * o.pseudorange_sigma));
      }
    }
  }

  int epochs() const { return static_cast<int>(o_.duration_s) + 1; }
  Coupling coupling() const { return o_.coupling; }
  StateManifold manifold() const { return insStateManifold(o_.coupling); }
  StateKey key(int k) const { return static_cast<StateKey>(k) * o_.key_stride; }
  GpsNanos time(int k) const { return run_.at(o_.start_s + k); }
  const std::vector<FactorPtr>& measurements(int k) const { return measurements_.at(k); }
  const std::vector<ImuSample>& imu() const { return run_.imu; }

  VecX truth(int k) const {
    const ins::NavState s = run_.state(o_.start_s + k);
    VecX x = VecX::Zero(StateLayout::strapdownDimension(o_.coupling));
    x.segment<3>(StateLayout::kPosition) = s.position;
    x.segment<3>(StateLayout::kVelocity) = s.velocity;
    x.segment<3>(StateLayout::attitudeIndex(o_.coupling)) = ins::logMap(s.attitude);
    if (o_.coupling == Coupling::Tight) {
      for (int i = 0; i < kNumSystems; ++i) x(StateLayout::kClock + i) = 3e4 + 10 * i + 1.5 * k;
      x(StateLayout::kClockDrift) = 1.5;
    }
    return x;
  }

  // The first state: off the truth by 2 m, 0.3 m/s, 0.5 deg of roll and pitch and 3 deg of yaw
  // (rotated in the body frame), TC clocks 2 m and 2 m/s, held by a prior of sigmas 5 m, 1 m/s,
  // 0.1 m/s^2, 0.1 rad, 0.01 rad/s, TC clocks 100 m and 10 m/s.
  void start(Smoother& s) const {
    const Coupling c = o_.coupling;
    VecX mean = truth(0);
    mean.segment<3>(StateLayout::kPosition) += Vec3(2, -1, 1);
    mean.segment<3>(StateLayout::kVelocity) += Vec3(0.3, 0, -0.2);
    VecX off = VecX::Zero(mean.size());
    off.segment<3>(StateLayout::attitudeIndex(c)) = Vec3(0.5, -0.5, 3) * M_PI / 180;
    if (c == Coupling::Tight) off.segment<kNumSystems + 1>(StateLayout::kClock).setConstant(2);
    manifold().retract(mean, off);
    VecX sigmas = VecX::Constant(mean.size(), 0.1);
    sigmas.segment<3>(StateLayout::kPosition).setConstant(5);
    sigmas.segment<3>(StateLayout::kVelocity).setConstant(1);
    sigmas.segment<3>(StateLayout::gyroBiasIndex(c)).setConstant(0.01);
    if (c == Coupling::Tight) {
      sigmas.segment<kNumSystems>(StateLayout::kClock).setConstant(100);
      sigmas(StateLayout::kClockDrift) = 10;
    }
    s.addState(key(0), time(0), mean, manifold());
    s.addFactor(std::make_shared<PriorFactor>(key(0), mean, sqrtInformationFromSigmas(sigmas), manifold()));
  }

  // The strapdown factors from state `from` (at the smoother's estimate) to epoch k's state.
  StrapdownInterval interval(const Smoother& s, StateKey from, GpsNanos from_time, StateKey to, GpsNanos to_time) const {
    StrapdownIntervalInput in;
    in.from = from;
    in.to = to;
    in.from_time = from_time;
    in.to_time = to_time;
    in.from_state = &s.value(from);
    in.imu = &run_.imu;
    in.coupling = o_.coupling;
    in.noise = o_.noise;
    return strapdownInterval(in).value();
  }

  // Epoch k as FgoEstimator would add it: the state at the prediction from the newest estimate,
  // the strapdown factors from the newest state, the measurements. Returns the strapdown factors.
  std::vector<FactorPtr> feed(Smoother& s, int k) const {
    const StateKey newest = s.newestKey();
    const StrapdownInterval in = interval(s, newest, s.time(newest), key(k), time(k));
    s.addState(key(k), time(k), in.predicted, manifold());
    for (const FactorPtr& f : in.factors()) s.addFactor(f);
    for (const FactorPtr& f : measurements(k)) s.addFactor(f);
    return in.factors();
  }

  // Epoch k arriving late: inserted between the active states around it, whose joining
  // strapdown factors `joining` it replaces; returns the two new pairs of factors (before, after).
  std::vector<FactorPtr> insertLate(Smoother& s, int k, const std::vector<FactorPtr>& joining) const {
    const StateKey before = key(k - 1), after = key(k + 1);
    const StrapdownInterval first = interval(s, before, time(k - 1), key(k), time(k));
    s.insertState(key(k), time(k), first.predicted, manifold());
    for (const FactorPtr& f : joining) s.removeFactor(f);
    std::vector<FactorPtr> added = first.factors();
    for (const FactorPtr& f : first.factors()) s.addFactor(f);
    const StrapdownInterval second = interval(s, key(k), time(k), after, time(k + 1));
    for (const FactorPtr& f : second.factors()) {
      s.addFactor(f);
      added.push_back(f);
    }
    for (const FactorPtr& f : measurements(k)) s.addFactor(f);
    return added;
  }

 private:
  struct Satellite { GnssSystem system; int prn; Vec3 position; };
  InsGraphOptions o_;
  SimulatedRun run_;
  std::vector<Satellite> satellites_;
  std::map<int, std::vector<FactorPtr>> measurements_;
};

// How far an estimate lies from another in position (m), velocity (m/s) and attitude (rad).
struct InsGap {
  double position = 0, velocity = 0, attitude = 0;
  void include(const VecX& a, const VecX& b, Coupling c) {
    const int r = StateLayout::attitudeIndex(c);
    position = std::max(position, (a.segment<3>(StateLayout::kPosition) - b.segment<3>(StateLayout::kPosition)).norm());
    velocity = std::max(velocity, (a.segment<3>(StateLayout::kVelocity) - b.segment<3>(StateLayout::kVelocity)).norm());
    attitude = std::max(attitude, ins::logMap(ins::expMap(a.segment<3>(r)).transpose() * ins::expMap(b.segment<3>(r))).norm());
  }
};

}  // namespace canyon::test
