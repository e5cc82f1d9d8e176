#include "solver/gnss/spp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "solver/geodesy.h"
#include "solver/gnss/pseudorange_model.h"

namespace canyon {
namespace {

constexpr double kDeg = M_PI / 180;
constexpr double kOrbitRadius = 26.56e6;  // m, GPS/Galileo-like
const Vec3 kReceiver = geodeticToEcef({22.3 * kDeg, 114.17 * kDeg, 30.0});
constexpr double kGpsClock = 35012.5;      // m
constexpr double kGalileoClock = 35051.25;  // m

struct SatelliteSpec {
  GnssSystem system;
  int prn;
  double elevation_deg, azimuth_deg;
};

// A satellite on a sphere of orbit radius, seen from the receiver at the given look angles, with
// an exact pseudorange: predicted range plus the receiver clock, minus the corrections the model
// applies back (so that corrected - range - clock is exactly zero).
SatelliteObservation exactObservation(const SatelliteSpec& spec) {
  const double el = spec.elevation_deg * kDeg, az = spec.azimuth_deg * kDeg;
  const Vec3 u = enuToEcefRotation(kReceiver) * Vec3(std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el));
  const double b = kReceiver.dot(u);
  const double distance = -b + std::sqrt(b * b - kReceiver.squaredNorm() + kOrbitRadius * kOrbitRadius);
  SatelliteObservation obs;
  obs.system = spec.system;
  obs.prn = spec.prn;
  obs.sat_position = kReceiver + distance * u;
  obs.satellite_clock = 1000.0 + 37.0 * spec.prn;
  obs.iono = 3.0 + 0.1 * spec.prn;
  obs.tropo = 2.3 / std::sin(el);
  obs.cn0 = 30 + spec.elevation_deg / 5;
  const double clock = spec.system == GnssSystem::GPS ? kGpsClock : kGalileoClock;
  obs.pseudorange = predictRange(obs.sat_position, kReceiver).range + clock - obs.satellite_clock + obs.iono + obs.tropo;
  return obs;
}

PseudorangeEpoch twoSystemEpoch() {
  const SatelliteSpec specs[] = {
      {GnssSystem::GPS, 3, 72, 20},      {GnssSystem::GPS, 8, 35, 95},      {GnssSystem::GPS, 14, 18, 200},
      {GnssSystem::GPS, 22, 41, 290},    {GnssSystem::GPS, 27, 12, 150},    {GnssSystem::Galileo, 4, 55, 330},
      {GnssSystem::Galileo, 11, 25, 60}, {GnssSystem::Galileo, 19, 30, 240}, {GnssSystem::Galileo, 30, 15, 120},
  };
  PseudorangeEpoch epoch;
  epoch.time = 1'300'000'000LL * kNanosPerSecond;
  for (const auto& s : specs) epoch.observations.push_back(exactObservation(s));
  return epoch;
}

TEST(Spp, RecoversPositionAndBothClocksFromExactPseudoranges) {
  const PseudorangeEpoch epoch = twoSystemEpoch();
  const auto s = solveSpp(epoch, SppOptions{});
  ASSERT_TRUE(s) << s.reason();
  EXPECT_LT((s->position - kReceiver).norm(), 1e-6);
  EXPECT_TRUE(s->system_present[index(GnssSystem::GPS)]);
  EXPECT_TRUE(s->system_present[index(GnssSystem::Galileo)]);
  EXPECT_FALSE(s->system_present[index(GnssSystem::GLONASS)]);
  EXPECT_FALSE(s->system_present[index(GnssSystem::BeiDou)]);
  EXPECT_NEAR(s->clock_bias[index(GnssSystem::GPS)], kGpsClock, 1e-6);
  EXPECT_NEAR(s->clock_bias[index(GnssSystem::Galileo)], kGalileoClock, 1e-6);
  EXPECT_EQ(s->clock_bias[index(GnssSystem::BeiDou)], 0.0);
  EXPECT_EQ(s->num_used, 9);
  EXPECT_LE(s->iterations, SppOptions{}.max_iterations);
  EXPECT_LT(s->residual_rms, 1e-6);
  EXPECT_EQ(s->time, epoch.time);
  ASSERT_EQ(s->residuals.size(), 9u);
  EXPECT_TRUE(s->dop.valid);
}

TEST(Spp, ConvergesFromAnInitialPositionInFewerIterations) {
  SppOptions from_near;
  from_near.initial_position = kReceiver + Vec3(300, -200, 100);
  const auto near = solveSpp(twoSystemEpoch(), from_near);
  const auto centre = solveSpp(twoSystemEpoch(), SppOptions{});
  ASSERT_TRUE(near && centre);
  EXPECT_LT((near->position - kReceiver).norm(), 1e-6);
  EXPECT_LT(near->iterations, centre->iterations);
}

TEST(Spp, UnweightedCovarianceIsPdopSquaredAndScalesWithSigma0Squared) {
  SppOptions unweighted;
  unweighted.weighting.enabled = false;
  const auto s = solveSpp(twoSystemEpoch(), unweighted);
  ASSERT_TRUE(s);
  // Q = (G^T G)^-1 of the DOP; the Sagnac term perturbs the Jacobian by ~1e-6 relative.
  EXPECT_NEAR(s->position_covariance.trace(), s->dop.pdop * s->dop.pdop, 1e-4 * s->dop.pdop * s->dop.pdop);
  unweighted.weighting.sigma0 = 2.5;
  const auto scaled = solveSpp(twoSystemEpoch(), unweighted);
  ASSERT_TRUE(scaled);
  EXPECT_TRUE(scaled->position_covariance.isApprox(6.25 * s->position_covariance, 1e-9));
  EXPECT_TRUE(s->position_covariance.isApprox(s->position_covariance.transpose(), 1e-12));
}

TEST(Spp, ElevationCn0WeightingReducesTheEffectOfABiasedLowWeakSatellite) {
  PseudorangeEpoch epoch = twoSystemEpoch();
  epoch.observations[4].pseudorange += 40.0;  // G27 at 12 deg, the weakest signal: NLOS-like delay
  epoch.observations[4].cn0 = 22;
  SppOptions unweighted;
  unweighted.weighting.enabled = false;
  const auto weighted = solveSpp(epoch, SppOptions{});
  const auto flat = solveSpp(epoch, unweighted);
  ASSERT_TRUE(weighted && flat);
  const double weighted_error = (weighted->position - kReceiver).norm();
  const double flat_error = (flat->position - kReceiver).norm();
  EXPECT_GT(flat_error, 1.0);
  EXPECT_LT(weighted_error, 0.5 * flat_error);
  EXPECT_GT(weighted->residual_rms, 0.0);
}

TEST(Spp, ElevationMaskDropsLowSatellitesAfterTheFirstFix) {
  PseudorangeEpoch epoch = twoSystemEpoch();
  epoch.observations.push_back(exactObservation({GnssSystem::GPS, 31, 3, 10}));
  epoch.observations.back().pseudorange += 80.0;  // the 3 deg satellite is also badly delayed
  SppOptions masked;
  masked.elevation_mask = 10 * kDeg;
  const auto s = solveSpp(epoch, masked);
  ASSERT_TRUE(s) << s.reason();
  EXPECT_EQ(s->num_used, 9);
  for (int i : s->used) EXPECT_NE(i, 9);
  EXPECT_LT((s->position - kReceiver).norm(), 1e-6);

  const auto unmasked = solveSpp(epoch, SppOptions{});
  ASSERT_TRUE(unmasked);
  EXPECT_EQ(unmasked->num_used, 10);
  EXPECT_GT((unmasked->position - kReceiver).norm(), 1e-3);
}

TEST(Spp, CarriedElevationIsUsedForTheMaskAtOnce) {
  PseudorangeEpoch epoch = twoSystemEpoch();
  epoch.observations[0].elevation = 4 * kDeg;  // claims a low elevation: masked even though it is high
  SppOptions masked;
  masked.elevation_mask = 10 * kDeg;
  const auto s = solveSpp(epoch, masked);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->num_used, 8);
  EXPECT_LT((s->position - kReceiver).norm(), 1e-6);
}

TEST(Spp, PositionFixCarriesCovarianceAndHdop) {
  const auto s = solveSpp(twoSystemEpoch(), SppOptions{});
  ASSERT_TRUE(s);
  const PositionFix fix = toPositionFix(*s);
  EXPECT_EQ(fix.time, s->time);
  EXPECT_EQ(fix.position, s->position);
  ASSERT_TRUE(fix.covariance);
  EXPECT_EQ(*fix.covariance, s->position_covariance);
  EXPECT_DOUBLE_EQ(fix.hdop, s->dop.hdop);
  EXPECT_GT(fix.hdop, 0.5);
  EXPECT_EQ(fix.num_satellites, 9);
}

std::string failureOf(const PseudorangeEpoch& epoch, const SppOptions& options = {}) {
  const auto s = solveSpp(epoch, options);
  EXPECT_FALSE(s);
  EXPECT_FALSE(s.reason().empty());
  return s.reason();
}

TEST(Spp, FailsWithThreeSatellites) {
  PseudorangeEpoch epoch = twoSystemEpoch();
  epoch.observations.resize(3);  // three GPS
  const std::string why = failureOf(epoch);
  EXPECT_NE(why.find("need at least 4"), std::string::npos) << why;
}

TEST(Spp, FailsWithFourSatellitesOverTwoSystems) {
  PseudorangeEpoch epoch = twoSystemEpoch();
  epoch.observations = {epoch.observations[0], epoch.observations[1], epoch.observations[2], epoch.observations[5]};
  const std::string why = failureOf(epoch);
  EXPECT_NE(why.find("need at least 5"), std::string::npos) << why;
}

TEST(Spp, FailsOnNonFiniteInputNamingTheSatellite) {
  PseudorangeEpoch epoch = twoSystemEpoch();
  epoch.observations[6].pseudorange = std::numeric_limits<double>::quiet_NaN();
  std::string why = failureOf(epoch);
  EXPECT_NE(why.find("E11"), std::string::npos) << why;
  EXPECT_NE(why.find("pseudorange"), std::string::npos) << why;

  epoch = twoSystemEpoch();
  epoch.observations[2].sat_position.z() = std::numeric_limits<double>::infinity();
  why = failureOf(epoch);
  EXPECT_NE(why.find("G14"), std::string::npos) << why;
}

TEST(Spp, FailsOnDuplicateSatellites) {
  PseudorangeEpoch epoch = twoSystemEpoch();
  epoch.observations.push_back(epoch.observations[1]);
  const std::string why = failureOf(epoch);
  EXPECT_NE(why.find("duplicate satellite G08"), std::string::npos) << why;
}

TEST(Spp, FailsOnSingularGeometry) {
  PseudorangeEpoch epoch = twoSystemEpoch();
  epoch.observations.resize(4);
  epoch.observations[1].sat_position = epoch.observations[0].sat_position;  // two PRNs, one position
  epoch.observations[1].pseudorange = epoch.observations[0].pseudorange;
  const std::string why = failureOf(epoch);
  EXPECT_NE(why.find("singular"), std::string::npos) << why;
}

TEST(Spp, FailsWithoutConvergenceAndOnInvalidOptions) {
  SppOptions one_step;
  one_step.max_iterations = 1;
  EXPECT_NE(failureOf(twoSystemEpoch(), one_step).find("no convergence"), std::string::npos);

  SppOptions bad;
  bad.max_iterations = 0;
  EXPECT_NE(failureOf(twoSystemEpoch(), bad).find("invalid options"), std::string::npos);
  bad = SppOptions{};
  bad.weighting.sigma0 = -1;
  EXPECT_NE(failureOf(twoSystemEpoch(), bad).find("sigma0"), std::string::npos);
  bad = SppOptions{};
  bad.elevation_mask = std::nan("");
  EXPECT_NE(failureOf(twoSystemEpoch(), bad).find("elevation_mask"), std::string::npos);
}

TEST(Spp, EmptyEpochFailsCleanly) { EXPECT_NE(failureOf(PseudorangeEpoch{}).find("0 usable"), std::string::npos); }

}  // namespace
}  // namespace canyon
