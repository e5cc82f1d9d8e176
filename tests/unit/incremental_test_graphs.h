#pragma once
// Random factor graphs of the tightly coupled shape, for holding the incremental smoother against
// the reference one: a 14-dimensional state per 1 Hz epoch, a prior on the first, a transition
// (with a random IMU-like bias coupling) between consecutive states, pseudoranges from GPS and
// BeiDou satellites (GLONASS and Galileo clocks stay unobserved, as in a real two-constellation
// receiver), now and then a position fix, and optionally "loop" factors to a state a few epochs
// back and NLOS-like outliers. Truth follows the process model, so the graph is consistent.
#include <cmath>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "solver/core/estimator_options.h"
#include "solver/core/process_model.h"
#include "solver/core/smoother.h"
#include "solver/factors/position_fix_factor.h"
#include "solver/factors/prior_factor.h"
#include "solver/factors/pseudorange_factor.h"
#include "solver/factors/transition_factor.h"
#include "solver/geodesy.h"
#include "solver/gnss/pseudorange_model.h"

namespace canyon::testing {

struct GraphOptions {
  std::uint64_t seed = 1;
  int epochs = 60;
  int satellites = 12;              // per epoch, half GPS and half BeiDou
  double pseudorange_sigma = 3.0;   // m
  double fix_probability = 0.1;     // chance of a position fix on an epoch
  double loop_probability = 0.0;    // chance of a factor to the state `loop_back` epochs earlier
  int loop_back = 3;
  double outlier_probability = 0.0; // chance that a pseudorange carries a 30-40 m NLOS delay
  RobustLoss pseudorange_loss;
  double first_epoch_s = 1.0e9;     // GPS seconds of the first state
  int key_stride = 1;               // epoch k has key k * key_stride (room for inserted states)
};

struct GraphEpoch {
  StateKey key = 0;
  GpsNanos time = 0;
  std::optional<ProcessModel> transition;  // absent for the first state
  VecX prior_mean, prior_sigmas;           // first state only
  std::vector<FactorPtr> factors;          // measurement and loop factors (keys fixed)
  VecX truth;
};

inline std::vector<GraphEpoch> makeTcGraph(const GraphOptions& o) {
  using L = StateLayout;
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const int n = L::kTightDim;
  const Vec3 origin = geodeticToEcef({22.3 * M_PI / 180, 114.17 * M_PI / 180, 10.0});
  const Mat3 r_gl = enuToEcefRotation(origin);

  // Satellites fixed in direction for the run (a minute's motion does not matter here).
  struct Sat { GnssSystem system; int prn; Vec3 position; };
  std::vector<Sat> sats;
  for (int i = 0; i < o.satellites; ++i) {
    const double az = uniform(rng) * 2 * M_PI, el = (15 + 70 * uniform(rng)) * M_PI / 180;
    const Vec3 los_enu(std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el));
    sats.push_back({i % 2 ? GnssSystem::BeiDou : GnssSystem::GPS, i + 1, origin + r_gl * los_enu * 2.2e7});
  }

  ProcessNoise noise;
  ImuIncrement imu;
  imu.valid = true;
  imu.dt = 1.0;
  VecX x = VecX::Zero(n);
  x.segment<3>(L::kPosition) = origin;
  x.segment<3>(L::kVelocity) = r_gl * Vec3(8, 3, 0);
  x.segment<3>(L::kAccelBias) = Vec3(0.02, -0.01, 0.03);
  x(L::clockIndex(GnssSystem::GPS)) = 3e4;
  x(L::clockIndex(GnssSystem::BeiDou)) = 3e4 + 12;
  x(L::kClockDrift) = 1.5;

  std::vector<GraphEpoch> out;
  std::vector<VecX> truths;
  for (int k = 0; k < o.epochs; ++k) {
    GraphEpoch e;
    const StateKey key = static_cast<StateKey>(k) * o.key_stride;
    e.key = key;
    e.time = static_cast<GpsNanos>((o.first_epoch_s + k) * 1e9);
    if (k == 0) {
      e.prior_sigmas = VecX::Constant(n, 1.0);
      e.prior_sigmas.segment<3>(L::kPosition).setConstant(30);
      e.prior_sigmas.segment<3>(L::kVelocity).setConstant(10);
      e.prior_sigmas.segment<3>(L::kAccelBias).setConstant(0.1);
      e.prior_sigmas.segment<kNumSystems>(L::kClock).setConstant(1000);
      e.prior_sigmas(L::clockIndex(GnssSystem::GPS)) = 100;
      e.prior_sigmas(L::clockIndex(GnssSystem::BeiDou)) = 100;
      e.prior_sigmas(L::kClockDrift) = 100;
      e.prior_mean = x;
      for (int i = 0; i < n; ++i) e.prior_mean(i) += 0.5 * e.prior_sigmas(i) * normal(rng);
    } else {
      // An IMU-like increment with a random attitude couples velocity and position to the bias.
      imu.vel_rotation = Eigen::AngleAxisd(uniform(rng) * 2 * M_PI, Vec3::UnitZ()).toRotationMatrix();
      imu.pos_rotation = 0.5 * imu.vel_rotation;
      imu.vel_force = Vec3(normal(rng), normal(rng), 9.79 + 0.1 * normal(rng));
      imu.pos_force = 0.5 * imu.vel_force;
      ProcessModel m = makeProcessModel(Coupling::Tight, imu, x.segment<3>(L::kPosition), noise);
      VecX next = m.F * x + m.u;
      for (int i = 0; i < n; ++i) next(i) += m.sigmas(i) * normal(rng);
      x = next;
      e.transition = m;
    }
    e.truth = x;
    for (const Sat& s : sats) {
      SatelliteObservation obs;
      obs.system = s.system;
      obs.prn = s.prn;
      obs.sat_position = s.position;
      obs.cn0 = 45;
      obs.pseudorange = predictRange(s.position, x.segment<3>(L::kPosition)).range + x(L::clockIndex(s.system)) +
                        o.pseudorange_sigma * normal(rng);
      if (uniform(rng) < o.outlier_probability) obs.pseudorange += 30 + 10 * uniform(rng);
      auto f = std::make_shared<PseudorangeFactor>(key, obs, o.pseudorange_sigma * o.pseudorange_sigma);
      f->setLoss(o.pseudorange_loss);
      e.factors.push_back(f);
    }
    if (uniform(rng) < o.fix_probability) {
      const Vec3 z = x.segment<3>(L::kPosition) + 5.0 * Vec3(normal(rng), normal(rng), normal(rng));
      e.factors.push_back(std::make_shared<PositionFixFactor>(key, z, Mat3::Identity() * 25.0));
    }
    if (k >= o.loop_back && uniform(rng) < o.loop_probability) {
      // A relative constraint x_k - x_{k-j} = measured difference (F = I), as a loop closure would give.
      ProcessModel loop;
      loop.F = MatX::Identity(n, n);
      loop.sigmas = VecX::Constant(n, 2.0);
      loop.u = x - truths[k - o.loop_back];
      for (int i = 0; i < n; ++i) loop.u(i) += loop.sigmas(i) * normal(rng);
      e.factors.push_back(std::make_shared<TransitionFactor>(key - o.loop_back * o.key_stride, key, loop));
    }
    truths.push_back(x);
    out.push_back(std::move(e));
  }
  return out;
}

// Adds one epoch the way FgoEstimator does: the new state starts at the prediction from the
// smoother's own newest estimate. Factors on states that already left are skipped.
inline void feedEpoch(Smoother& s, const GraphEpoch& e) {
  if (!e.transition) {
    s.addState(e.key, e.time, e.prior_mean);
    s.addFactor(std::make_shared<PriorFactor>(e.key, e.prior_mean, sqrtInformationFromSigmas(e.prior_sigmas)));
  } else {
    const StateKey previous = s.newestKey();
    s.addState(e.key, e.time, e.transition->F * s.value(previous) + e.transition->u);
    s.addFactor(std::make_shared<TransitionFactor>(previous, e.key, *e.transition));
  }
  for (const FactorPtr& f : e.factors) {
    bool active = true;
    for (StateKey k : f->keys()) active &= s.isActive(k);
    if (active) s.addFactor(f);
  }
}

}  // namespace canyon::testing
