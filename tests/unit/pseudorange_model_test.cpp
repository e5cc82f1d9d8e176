#include "solver/gnss/pseudorange_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "solver/geodesy.h"

namespace canyon {
namespace {

const Vec3 kReceiver = geodeticToEcef({22.3 * M_PI / 180, 114.17 * M_PI / 180, 30.0});
const Vec3 kSatellite(-15.5e6, 12.1e6, 17.8e6);  // a GNSS-like orbit radius (~26,600 km)

SatelliteObservation validObservation() {
  SatelliteObservation obs;
  obs.system = GnssSystem::Galileo;
  obs.prn = 11;
  obs.pseudorange = 2.3e7;
  obs.sat_position = kSatellite;
  return obs;
}

TEST(PseudorangeModel, CorrectedPseudorangeAddsSatelliteClockAndRemovesAtmosphere) {
  SatelliteObservation obs = validObservation();
  obs.satellite_clock = 120.5;
  obs.iono = 4.25;
  obs.tropo = 2.5;
  EXPECT_DOUBLE_EQ(correctedPseudorange(obs), 2.3e7 + 120.5 - 4.25 - 2.5);
}

TEST(PseudorangeModel, RangeIsDistancePlusSagnacTerm) {
  const RangePrediction p = predictRange(kSatellite, kReceiver);
  const double sagnac = kEarthRotationRate / kSpeedOfLight *
                        (kSatellite.x() * kReceiver.y() - kSatellite.y() * kReceiver.x());
  EXPECT_NEAR(p.range, (kSatellite - kReceiver).norm() + sagnac, 1e-6);
  EXPECT_DOUBLE_EQ(sagnacCorrection(kSatellite, kReceiver), sagnac);
}

TEST(PseudorangeModel, SagnacTermIsAtMostTensOfMetres) {
  // Its bound is (omega/c) * |sat_xy| * |rx_xy| ~ 2.4e-13 * 26.6e6 * 6.4e6 = 41 m.
  const double bound = kEarthRotationRate / kSpeedOfLight * 26.6e6 * 6.38e6;
  EXPECT_LT(bound, 45.0);
  double largest = 0;
  for (double lon = -180; lon < 180; lon += 15) {
    for (double lat = -60; lat <= 60; lat += 30) {
      const Vec3 rx = geodeticToEcef({lat * M_PI / 180, lon * M_PI / 180, 0.0});
      const double s = std::abs(sagnacCorrection(kSatellite, rx));
      EXPECT_LE(s, bound);
      largest = std::max(largest, s);
    }
  }
  EXPECT_GT(largest, 10.0);  // not negligible either: it must be modelled
}

TEST(PseudorangeModel, GradientMatchesCentralDifferences) {
  const RangePrediction p = predictRange(kSatellite, kReceiver);
  // 1 m steps: rounding of a 2e7 m range stays near 1e-9 and the truncation error is ~(h/r)^2.
  const double h = 1.0;
  for (int k = 0; k < 3; ++k) {
    Vec3 step = Vec3::Zero();
    step[k] = h;
    const double numeric =
        (predictRange(kSatellite, kReceiver + step).range - predictRange(kSatellite, kReceiver - step).range) / (2 * h);
    EXPECT_NEAR(p.gradient[k], numeric, 1e-8) << "axis " << k;
  }
  // The geometric part is a unit vector; the Sagnac part shifts it by only ~1e-6.
  EXPECT_NEAR(p.gradient.norm(), 1.0, 1e-5);
  EXPECT_GT((p.gradient + (kSatellite - kReceiver).normalized()).norm(), 1e-7);
}

TEST(PseudorangeModel, ValidObservationHasNoProblem) { EXPECT_FALSE(observationProblem(validObservation())); }

TEST(PseudorangeModel, NonFiniteFieldsAreNamedInTheProblem) {
  SatelliteObservation obs = validObservation();
  obs.iono = std::numeric_limits<double>::quiet_NaN();
  const auto problem = observationProblem(obs);
  ASSERT_TRUE(problem);
  EXPECT_NE(problem->find("E11"), std::string::npos) << *problem;
  EXPECT_NE(problem->find("iono"), std::string::npos) << *problem;

  obs = validObservation();
  obs.sat_position.y() = std::numeric_limits<double>::infinity();
  ASSERT_TRUE(observationProblem(obs));
  EXPECT_NE(observationProblem(obs)->find("satellite position"), std::string::npos);
}

TEST(PseudorangeModel, MissingSatellitePositionAndBadValuesAreRejected) {
  SatelliteObservation obs = validObservation();
  obs.sat_position = Vec3::Zero();
  ASSERT_TRUE(observationProblem(obs));
  EXPECT_NE(observationProblem(obs)->find("inside the Earth"), std::string::npos);

  obs = validObservation();
  obs.pseudorange = -5;
  EXPECT_TRUE(observationProblem(obs));
  obs = validObservation();
  obs.elevation = 2.0;
  EXPECT_TRUE(observationProblem(obs));
  obs = validObservation();
  obs.cn0 = -1;
  EXPECT_TRUE(observationProblem(obs));
  obs = validObservation();
  obs.system = static_cast<GnssSystem>(9);
  ASSERT_TRUE(observationProblem(obs));
  EXPECT_NE(observationProblem(obs)->find("unknown constellation"), std::string::npos);
}

}  // namespace
}  // namespace canyon
