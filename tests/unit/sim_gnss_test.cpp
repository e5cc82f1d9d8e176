// Simulated pseudoranges: consistent with canyon's pseudorange model, LOS noise as configured in
// open sky, and NLOS delays as configured in the canyon. Statistical bounds use large samples and
// several standard errors, so they hold for any seed.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "clients/sim/constellation.h"
#include "clients/sim/simulator.h"
#include "solver/geodesy.h"
#include "solver/gnss/pseudorange_model.h"
#include "solver/gnss/weighting.h"

namespace canyon {
namespace {

constexpr double kDeg = M_PI / 180;

ScenarioOptions gnssOnly(double duration_s, bool buildings) {
  ScenarioOptions o;
  o.drive.duration_s = duration_s;
  o.imu.enabled = false;
  o.position_fixes = false;
  o.city.buildings = buildings;
  return o;
}

// Every observation with its epoch's truth, in log order.
struct Sample {
  const SatelliteObservation* obs;
  const ObservationTruth* truth;
  Vec3 receiver;
  double clock;  // receiver clock of the observation's system, m
};

std::vector<Sample> samples(const SimulatedLog& log) {
  std::map<GpsNanos, Vec3> positions;
  std::map<GpsNanos, const EpochTruth*> epochs;
  for (const LogRecord& r : log.records) {
    if (const auto* t = std::get_if<GroundTruth>(&r)) positions[t->time] = t->position;
  }
  for (const EpochTruth& e : log.epoch_truth) epochs[e.time] = &e;
  std::vector<Sample> out;
  std::size_t k = 0;
  for (const LogRecord& r : log.records) {
    const auto* e = std::get_if<PseudorangeEpoch>(&r);
    if (!e) continue;
    for (const SatelliteObservation& o : e->observations) {
      out.push_back({&o, &log.observation_truth.at(k++), positions.at(e->time),
                     epochs.at(e->time)->receiver_clock[index(o.system)]});
    }
  }
  return out;
}

// corrected pseudorange - predicted range - receiver clock: the error the estimators see.
double modelError(const Sample& s) {
  return correctedPseudorange(*s.obs) - predictRange(s.obs->sat_position, s.receiver).range - s.clock;
}

struct Moments {
  double n = 0, sum = 0, sum_squares = 0;
  void add(double x) {
    n += 1;
    sum += x;
    sum_squares += x * x;
  }
  double mean() const { return sum / n; }
  double stddev() const { return std::sqrt(sum_squares / n - mean() * mean()); }
};

TEST(SimGnss, PseudorangeMinusReportedCorrectionsIsPredictedRangePlusClockPlusTheDrawnError) {
  const SimulatedLog log = simulate(gnssOnly(120, true));
  const auto all = samples(log);
  ASSERT_GT(all.size(), 500u);
  for (const Sample& s : all) {
    ASSERT_EQ(s.obs->prn, s.truth->prn);
    EXPECT_NEAR(modelError(s), s.truth->total_error, 1e-6);
    EXPECT_EQ(s.truth->total_error, s.truth->mixture_error);  // no atmospheric residual by default
    if (s.truth->path == SignalPath::LineOfSight) {
      EXPECT_LT(std::abs(modelError(s)), 7 * s.truth->los_sigma);
    }
  }
}

TEST(SimGnss, AtmosphericResidualsAppearInTheErrorWhenConfigured) {
  ScenarioOptions o = gnssOnly(60, false);
  o.atmosphere.iono_residual_fraction = 0.2;
  o.atmosphere.tropo_residual_fraction = 0.05;
  const SimulatedLog log = simulate(o);
  double largest = 0;
  for (const Sample& s : samples(log)) {
    EXPECT_NEAR(modelError(s), s.truth->mixture_error + s.truth->iono_residual + s.truth->tropo_residual, 1e-6);
    largest = std::max(largest, std::abs(s.truth->iono_residual));
  }
  EXPECT_GT(largest, 0.05);
}

TEST(SimGnss, OpenSkyErrorsAreLineOfSightWithZeroMeanAndTheConfiguredSigma) {
  for (const double sigma0 : {1.0, 2.5}) {
    ScenarioOptions o = gnssOnly(1800, false);
    o.signal.los_sigma0_m = sigma0;
    const SimulatedLog log = simulate(o);
    ElevationCn0Weighting w;
    w.sigma0 = sigma0;
    Moments normalised, raw;
    for (const Sample& s : samples(log)) {
      ASSERT_EQ(s.truth->path, SignalPath::LineOfSight);
      // The sigma follows from what the log reports (elevation, C/N0) and the paper's (17).
      const double sigma = std::sqrt(pseudorangeVariance(s.obs->elevation, s.obs->cn0, w));
      normalised.add(modelError(s) / sigma);
      raw.add(modelError(s));
    }
    ASSERT_GT(normalised.n, 30000);
    // Standard errors: 1/sqrt(n) for the mean (0.005), 1/sqrt(2n) for the deviation (0.004).
    EXPECT_NEAR(normalised.mean(), 0.0, 0.03) << "sigma0 " << sigma0;
    EXPECT_NEAR(normalised.stddev(), 1.0, 0.03) << "sigma0 " << sigma0;
    EXPECT_NEAR(raw.mean(), 0.0, 0.1 * sigma0) << "sigma0 " << sigma0;
    EXPECT_EQ(log.stats.nlos + log.stats.multipath + log.stats.blocked_not_received, 0);
  }
}

TEST(SimGnss, CanyonNlosErrorsArePositiveWithTheConfiguredMeans) {
  ScenarioOptions o = gnssOnly(1800, true);
  const SimulatedLog log = simulate(o);
  std::map<GnssSystem, Moments> nlos;
  Moments multipath;
  for (const Sample& s : samples(log)) {
    if (s.truth->path == SignalPath::NonLineOfSight) {
      EXPECT_GT(modelError(s), 0.0);
      nlos[s.obs->system].add(modelError(s));
    }
    if (s.truth->path == SignalPath::Multipath) multipath.add(modelError(s));
  }
  ASSERT_GT(nlos[GnssSystem::GPS].n, 1000);
  ASSERT_GT(nlos[GnssSystem::BeiDou].n, 2000);
  ASSERT_GT(multipath.n, 1000);
  // The errors are correlated over about 5 s, so the effective sample is ~10x smaller: the bounds
  // are still more than 4 standard errors.
  EXPECT_NEAR(nlos[GnssSystem::GPS].mean(), o.signal.nlos_mean_gps_m, 2.0);
  EXPECT_NEAR(nlos[GnssSystem::BeiDou].mean(), o.signal.nlos_mean_beidou_m, 2.0);
  EXPECT_NEAR(nlos[GnssSystem::GPS].stddev(), o.signal.nlos_sigma_m, 1.5);
  EXPECT_NEAR(multipath.mean(), o.signal.multipath_mean_m, 0.6);
  EXPECT_NEAR(multipath.stddev(), o.signal.multipath_sigma_m, 0.6);
}

TEST(SimGnss, CanyonIsClearlyUrban) {
  const SimulatedLog log = simulate(gnssOnly(1800, true));
  const SimulationStats& s = log.stats;
  EXPECT_GT(s.nlos_share, 0.2);                       // a good share of reflected signals
  EXPECT_GT(s.epochs_with_three_nlos, s.gnss_epochs / 3);
  EXPECT_GT(s.los, 0);
  EXPECT_GT(s.blocked_not_received, 0);
  EXPECT_LT(s.mean_satellites, s.mean_above_mask);
  int few = 0;  // epochs with fewer than 7 satellites
  for (const EpochTruth& e : log.epoch_truth) few += e.satellites_above_mask - e.blocked_not_received < 7;
  EXPECT_GT(few, 20);
}

TEST(SimGnss, WithoutNlosBlockedSignalsAreNeverReceived) {
  ScenarioOptions o = gnssOnly(300, true);
  o.signal.nlos = false;
  o.signal.multipath = false;
  const SimulatedLog log = simulate(o);
  EXPECT_EQ(log.stats.nlos, 0);
  EXPECT_EQ(log.stats.multipath, 0);
  EXPECT_GT(log.stats.blocked_not_received, 0);
  for (const ObservationTruth& t : log.observation_truth) EXPECT_LT(t.skyline_elevation, 90 * kDeg);
}

TEST(SimGnss, OpenSkyShowsAboutTwentySatellitesAboveTheMask) {
  const SimulatedLog log = simulate(gnssOnly(600, false));
  EXPECT_GT(log.stats.mean_satellites, 14);
  EXPECT_LT(log.stats.mean_satellites, 26);
  EXPECT_EQ(log.stats.mean_satellites, log.stats.mean_above_mask);
  ScenarioOptions gps = gnssOnly(600, false);
  gps.constellation.beidou = false;
  const double gps_only = simulate(gps).stats.mean_satellites;
  EXPECT_GT(gps_only, 5);  // the 24-slot constellation shows 6-9 above a 10-degree mask
  EXPECT_LT(gps_only, 12);
}

TEST(SimGnss, ReportedGeometryAndCorrectionsAreConsistent) {
  ScenarioOptions o = gnssOnly(120, false);
  const SimulatedLog log = simulate(o);
  const auto orbits = sim::nominalConstellation(true, true, true);
  for (const Sample& s : samples(log)) {
    const SatelliteObservation& obs = *s.obs;
    const LookAngles look = lookAngles(s.receiver, obs.sat_position);
    EXPECT_DOUBLE_EQ(obs.elevation, look.elevation);
    EXPECT_GE(obs.elevation, o.constellation.elevation_mask_deg * kDeg);
    // The satellite position is the one at transmission time.
    const sim::SatelliteOrbit* orbit = nullptr;
    for (const auto& candidate : orbits) {
      if (candidate.system == obs.system && candidate.prn == obs.prn) orbit = &candidate;
    }
    ASSERT_NE(orbit, nullptr);
    const double travel = predictRange(obs.sat_position, s.receiver).range / kSpeedOfLight;
    const double since_epoch = secondsBetween(sim::kConstellationEpoch, s.truth->time) - travel;
    EXPECT_LT((sim::satelliteState(*orbit, since_epoch).position - obs.sat_position).norm(), 1e-3);
    // Saastamoinen: about 2.4 m at zenith, mapped by 1/sin(el); ionosphere a few metres.
    EXPECT_NEAR(obs.tropo * std::sin(obs.elevation), 2.4, 0.2);
    EXPECT_GT(obs.iono, 0.5);
    EXPECT_LT(obs.iono, 30);
    EXPECT_LE(std::abs(obs.satellite_clock), o.constellation.satellite_clock_max_s * kSpeedOfLight + 1);
    EXPECT_GE(obs.cn0, 15);
    EXPECT_LE(obs.cn0, 55);
    EXPECT_NE(obs.doppler, 0);
  }
}

TEST(SimGnss, BeidouClockDiffersFromGpsByAConstantInterSystemBias) {
  const SimulatedLog log = simulate(gnssOnly(300, false));
  ASSERT_GE(log.epoch_truth.size(), 2u);
  const auto& first = log.epoch_truth.front();
  const auto& last = log.epoch_truth.back();
  const int gps = index(GnssSystem::GPS), bds = index(GnssSystem::BeiDou);
  EXPECT_DOUBLE_EQ(first.receiver_clock[bds] - first.receiver_clock[gps], last.receiver_clock[bds] - last.receiver_clock[gps]);
  // The common clock drifts: over 300 s it moves by about drift * 300 (a few hundred metres).
  EXPECT_NE(first.receiver_clock[gps], last.receiver_clock[gps]);
}

}  // namespace
}  // namespace canyon
