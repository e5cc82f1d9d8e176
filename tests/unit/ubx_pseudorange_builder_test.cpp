// RXM-RAWX -> PseudorangeEpoch: one signal per satellite by preference, satellite state at the
// transmission time, the signal's group delay in the satellite clock, corrections from the
// builder's own position, and the reasons for every signal left out.
#include "clients/adapters/pseudorange_builder.h"

#include <gtest/gtest.h>

#include <cmath>

#include "solver/geodesy.h"
#include "solver/gnss/ephemeris_orbit.h"
#include "solver/gnss/gnss_ephemeris_time.h"
#include "solver/gnss/pseudorange_model.h"
#include "solver/gnss/spp.h"

namespace canyon {
namespace {

constexpr double kDeg = M_PI / 180.0;
const GpsNanos kEpoch = gpsTimeFromWeekTow(2381, 408700.0);
const Vec3 kReceiver = geodeticToEcef(Geodetic{40.0967 * kDeg, -105.1472 * kDeg, 1580.0});

// Circular MEO orbits whose nodes and phases spread the satellites over the sky.
BroadcastEphemeris ephemeris(GnssSystem system, int prn, double node, double phase) {
  BroadcastEphemeris e;
  e.system = system;
  e.prn = prn;
  e.toe = e.toc = kEpoch - fromSeconds(600);
  e.toe_sow = system == GnssSystem::BeiDou ? beidouSowOf(e.toe) : gpsTowOf(e.toe);
  e.sqrt_a = system == GnssSystem::BeiDou ? 5282.6 : system == GnssSystem::Galileo ? 5440.6 : 5153.7;
  e.e = 0.01;
  e.i0 = 55 * kDeg;
  e.omega0 = node;
  e.m0 = phase;
  e.af0 = 1e-4 * prn;
  e.group_delay_1 = -5e-9;
  e.group_delay_2 = 3e-9;
  e.iode = 7;
  return e;
}

// A pseudorange that the model reproduces exactly: range with Sagnac at the transmission time,
// plus a receiver clock of 3e-4 s, minus the satellite clock (with the signal's group delay).
RawxMeasurement measure(const BroadcastEphemeris& e, std::uint8_t gnss_id, std::uint8_t sig_id, double group_delay) {
  double pr = 2.2e7;
  for (int i = 0; i < 5; ++i) {
    const GpsNanos t_tx = kEpoch - fromSeconds(pr / kSpeedOfLight);
    SatelliteState s = satelliteState(e, t_tx);
    s = satelliteState(e, t_tx - fromSeconds(s.clock_bias));
    pr = predictRange(s.position, kReceiver).range + 3e-4 * kSpeedOfLight - (s.clock_bias - group_delay) * kSpeedOfLight;
  }
  RawxMeasurement m;
  m.pseudorange_m = pr;
  m.gnss_id = gnss_id;
  m.sv_id = static_cast<std::uint8_t>(e.prn);
  m.sig_id = sig_id;
  m.cn0_dbhz = 45;
  m.tracking_status = 0x01;
  return m;
}

struct Scene {
  EphemerisStore store;
  RawxEpoch rawx;
  std::vector<BroadcastEphemeris> sats;  // aligned with rawx.measurements
  std::size_t firstGps() const {
    for (std::size_t i = 0; i < sats.size(); ++i) {
      if (sats[i].system == GnssSystem::GPS) return i;
    }
    return sats.size();
  }
};

// Up to 8 visible satellites of GPS and Galileo (and one BeiDou B3I), all with ephemerides.
Scene scene() {
  Scene s;
  s.rawx.week = gpsWeekOf(kEpoch);
  s.rawx.receiver_tow_s = gpsTowOf(kEpoch);
  int prn = 1;
  for (double node = 0; node < 2 * M_PI; node += M_PI / 3) {
    for (double phase = 0; phase < 2 * M_PI; phase += M_PI / 4) {
      const GnssSystem system = prn % 3 == 0 ? GnssSystem::Galileo : GnssSystem::GPS;
      const BroadcastEphemeris e = ephemeris(system, prn, node, phase);
      ++prn;
      if (lookAngles(kReceiver, satelliteState(e, kEpoch).position).elevation < 10 * kDeg) continue;
      s.store.add(e);
      s.sats.push_back(e);
      const std::uint8_t gnss = system == GnssSystem::GPS ? 0 : 2;
      s.rawx.measurements.push_back(measure(e, gnss, 0, e.group_delay_1));
    }
  }
  return s;
}

TEST(UbxPseudorangeBuilderTest, CorrectedPseudorangesReproduceTheReceiverPosition) {
  Scene s = scene();
  ASSERT_GE(s.rawx.measurements.size(), 6u);
  PseudorangeBuilderOptions options;
  options.apply_ionosphere = false;  // the synthetic pseudoranges have no atmosphere
  options.apply_troposphere = false;
  PseudorangeBuilder builder(options);
  const PseudorangeEpoch epoch = builder.build(s.rawx, s.store, IonosphereCoefficients{});
  ASSERT_EQ(epoch.observations.size(), s.rawx.measurements.size());
  EXPECT_EQ(epoch.time, kEpoch);
  const auto spp = solveSpp(epoch, SppOptions{});
  ASSERT_TRUE(spp);
  EXPECT_LT((spp->position - kReceiver).norm(), 1e-3);
  EXPECT_NEAR(spp->clock_bias[index(GnssSystem::GPS)], 3e-4 * kSpeedOfLight, 1e-3);
  for (const SatelliteObservation& o : epoch.observations) {
    EXPECT_NEAR(o.elevation, lookAngles(kReceiver, o.sat_position).elevation, 1e-6);
    EXPECT_EQ(o.cn0, 45);
  }
}

TEST(UbxPseudorangeBuilderTest, OneSignalPerSatelliteByPreferenceWithItsGroupDelay) {
  Scene s = scene();
  ASSERT_LT(s.firstGps(), s.sats.size());
  const BroadcastEphemeris gps = s.sats[s.firstGps()];
  const std::size_t gps_index = s.firstGps();
  // The same GPS satellite on L2 CL and L5 Q: not in GPS's list, left out.
  s.rawx.measurements.push_back(measure(gps, 0, 3, 0));
  s.rawx.measurements.push_back(measure(gps, 0, 7, 0));
  // A BeiDou satellite on B1C (not chosen) and B3I (chosen: no group delay).
  const BroadcastEphemeris bds = ephemeris(GnssSystem::BeiDou, 23, s.sats[0].omega0, s.sats[0].m0 + 0.2);
  s.store.add(bds);
  s.rawx.measurements.push_back(measure(bds, 3, 5, 0));
  s.rawx.measurements.push_back(measure(bds, 3, 4, 0));
  PseudorangeBuilderOptions options;
  options.apply_ionosphere = options.apply_troposphere = false;
  PseudorangeBuilder builder(options);
  const PseudorangeEpoch epoch = builder.build(s.rawx, s.store, IonosphereCoefficients{});
  int gps_count = 0;
  const SatelliteObservation* beidou = nullptr;
  for (const auto& o : epoch.observations) {
    if (o.system == GnssSystem::GPS && o.prn == gps.prn) ++gps_count;
    if (o.system == GnssSystem::BeiDou) beidou = &o;
  }
  EXPECT_EQ(gps_count, 1);
  ASSERT_NE(beidou, nullptr);
  EXPECT_DOUBLE_EQ(beidou->pseudorange, s.rawx.measurements.back().pseudorange_m);  // the B3I one
  const SatelliteState state = satelliteState(bds, kEpoch - fromSeconds(beidou->pseudorange / kSpeedOfLight));
  EXPECT_NEAR(beidou->satellite_clock, state.clock_bias * kSpeedOfLight, 1e-3);  // B3I: no TGD
  const auto& skipped = builder.summary().skipped;
  EXPECT_EQ(skipped.at("GPS L2 CL: signal not used (one signal per satellite)"), 1);
  EXPECT_EQ(skipped.at("GPS L5 Q: signal not used (one signal per satellite)"), 1);
  EXPECT_EQ(skipped.at("BeiDou B1 Cp: signal not used (one signal per satellite)"), 1);
  // GPS L1C/A carries TGD: satellite_clock = c (clock - TGD).
  const SatelliteObservation& first = epoch.observations[gps_index];
  ASSERT_EQ(first.prn, gps.prn);
  const SatelliteState g = satelliteState(gps, kEpoch - fromSeconds(first.pseudorange / kSpeedOfLight));
  EXPECT_NEAR(first.satellite_clock, (g.clock_bias - gps.group_delay_1) * kSpeedOfLight, 1e-3);
}

TEST(UbxPseudorangeBuilderTest, SatelliteStateIsTakenAtTheTransmissionTime) {
  Scene s = scene();
  PseudorangeBuilder builder;
  const PseudorangeEpoch epoch = builder.build(s.rawx, s.store, IonosphereCoefficients{});
  const SatelliteObservation& o = epoch.observations.front();
  const BroadcastEphemeris& e = s.sats.front();
  const SatelliteState at_reception = satelliteState(e, kEpoch);
  // About 70 ms of flight at 3-4 km/s: the two positions are some 250 m apart.
  EXPECT_GT((o.sat_position - at_reception.position).norm(), 150.0);
  // t_tx = t_rx - pr / c - dt_sv (IS-GPS-200 20.3.3.3.3.1: t = t_sv - dt_sv).
  const SatelliteState at_tx = satelliteState(e, kEpoch - fromSeconds(o.pseudorange / kSpeedOfLight + at_reception.clock_bias));
  EXPECT_LT((o.sat_position - at_tx.position).norm(), 0.01);
  EXPECT_LT((o.sat_velocity - at_tx.velocity).norm(), 1e-4);
}

TEST(UbxPseudorangeBuilderTest, AtmosphericTermsAreFilledFromTheOwnPositionEstimate) {
  Scene s = scene();
  IonosphereCoefficients iono;
  iono.beidou = KlobucharCoefficients{{1.2e-8, 1.5e-8, -6.0e-8, -1.2e-7}, {1.1e5, 1.3e5, -6.6e4, -4.0e5}};
  PseudorangeBuilder builder;
  const PseudorangeEpoch epoch = builder.build(s.rawx, s.store, iono);
  for (const SatelliteObservation& o : epoch.observations) {
    EXPECT_GT(o.tropo, 1.9 / std::sin(o.elevation) - 0.2);
    EXPECT_GT(o.iono, 0.0);
  }
  EXPECT_EQ(builder.summary().epochs_without_ionosphere, 0);
  PseudorangeBuilder without;
  without.build(s.rawx, s.store, IonosphereCoefficients{});
  EXPECT_EQ(without.summary().epochs_without_ionosphere, 1);
}

TEST(UbxPseudorangeBuilderTest, SignalsWithoutEphemerisHealthOrValidityAreLeftOutWithTheirReason) {
  Scene s = scene();
  ASSERT_LT(s.firstGps(), s.sats.size());
  const RawxMeasurement gps = s.rawx.measurements[s.firstGps()];
  RawxMeasurement invalid = gps;
  invalid.sv_id = 60;
  invalid.tracking_status = 0;  // prValid clear
  s.rawx.measurements.push_back(invalid);
  RawxMeasurement unknown = gps;
  unknown.sv_id = 61;  // no ephemeris
  s.rawx.measurements.push_back(unknown);
  BroadcastEphemeris sick = ephemeris(GnssSystem::GPS, 62, 0, 0);
  sick.health = 0x3F;
  s.store.add(sick);
  RawxMeasurement ill = gps;
  ill.sv_id = 62;
  s.rawx.measurements.push_back(ill);
  RawxMeasurement sbas = gps;
  sbas.gnss_id = 1;
  s.rawx.measurements.push_back(sbas);
  PseudorangeBuilder builder;
  const PseudorangeEpoch epoch = builder.build(s.rawx, s.store, IonosphereCoefficients{});
  EXPECT_EQ(epoch.observations.size(), s.sats.size());
  const auto& skipped = builder.summary().skipped;
  EXPECT_EQ(skipped.at("GPS L1C/A: pseudorange not valid (trkStat)"), 1);
  EXPECT_EQ(skipped.at("GPS: no ephemeris received yet"), 1);
  EXPECT_EQ(skipped.at("GPS: ephemeris marks the satellite unhealthy"), 1);
  EXPECT_EQ(skipped.at("SBAS: constellation not estimated"), 1);
}

TEST(UbxPseudorangeBuilderTest, ElevationMaskLeavesOutLowSatellites) {
  Scene s = scene();
  PseudorangeBuilderOptions options;
  options.elevation_mask = 40 * kDeg;
  PseudorangeBuilder builder(options);
  const PseudorangeEpoch epoch = builder.build(s.rawx, s.store, IonosphereCoefficients{});
  int low = 0;
  for (const auto& e : s.sats) low += lookAngles(kReceiver, satelliteState(e, kEpoch).position).elevation < 40 * kDeg;
  ASSERT_GT(low, 0);
  EXPECT_EQ(static_cast<int>(epoch.observations.size()), static_cast<int>(s.sats.size()) - low);
  for (const auto& o : epoch.observations) EXPECT_GE(o.elevation, 40 * kDeg);
  EXPECT_EQ(builder.summary().skipped.at("below the elevation mask"), low);
}

}  // namespace
}  // namespace canyon
