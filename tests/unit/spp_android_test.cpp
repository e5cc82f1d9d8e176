// SPP on real smartphone data from the Google Smartphone Decimeter Challenge (corrected
// pseudoranges derived by the dataset) against its reference trajectories, and the Android
// reader's handling of every kind of line.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "clients/adapters/android_derived.h"
#include "solver/geodesy.h"
#include "solver/gnss/gnss_ephemeris_time.h"
#include "solver/gnss/spp.h"
#include "shared_data.h"

namespace canyon {
namespace {

namespace fs = std::filesystem;

fs::path fixtureDir(const char* year_folder) { return test::sharedData() / "gsdc_android_fixtures" / year_folder; }

#define SKIP_WITHOUT(dir) CANYON_NEEDS_DATA(fs::is_directory(dir), "GSDC Android fixtures", dir)

// Nearest reference point within 0.5 s (the references are at 1 Hz on the same millisecond grid).
const GroundTruth* truthAt(const std::vector<GroundTruth>& truth, GpsNanos t) {
  const GroundTruth* best = nullptr;
  for (const auto& g : truth) {
    if (!best || std::llabs(g.time - t) < std::llabs(best->time - t)) best = &g;
  }
  if (!best || std::llabs(best->time - t) > kNanosPerSecond / 2) return nullptr;
  return best;
}

struct Errors {
  std::vector<double> horizontal;  // m, per epoch
  double horizontal_rms = 0;
  double mean_up = 0;
};

Errors sppErrors(const std::vector<PseudorangeEpoch>& epochs, const std::vector<GroundTruth>& truth) {
  Errors out;
  double sum_h2 = 0, sum_up = 0;
  for (const auto& epoch : epochs) {
    const auto s = solveSpp(epoch, SppOptions{});
    EXPECT_TRUE(s) << s.reason();
    const GroundTruth* g = truthAt(truth, epoch.time);
    EXPECT_NE(g, nullptr) << "no reference within 0.5 s of " << toSeconds(epoch.time) << " s";
    if (!s || !g) continue;
    const Vec3 enu = EnuFrame(g->position).toEnu(s->position);
    out.horizontal.push_back(std::hypot(enu.x(), enu.y()));
    sum_h2 += enu.x() * enu.x() + enu.y() * enu.y();
    sum_up += enu.z();
  }
  if (!out.horizontal.empty()) {
    out.horizontal_rms = std::sqrt(sum_h2 / out.horizontal.size());
    out.mean_up = sum_up / out.horizontal.size();
  }
  return out;
}

// 2021 Pixel 4, stationary, 7 epochs of GPS L1, GLONASS G1 and Galileo E1 (20-22 satellites,
// HDOP 0.6), default SppOptions. The derived file has no C/N0, so only elevation weights apply.
// The fit residuals are 5-13 m RMS per epoch with +-10 m scatter even at high elevation (phone
// code noise and multipath): HDOP times that is a 1-sigma horizontal error of about 4-5 m.
// Measured horizontal errors: 13.9, 4.4, 6.4, 5.9, 4.7, 9.8, 1.5 m (RMS 7.6 m); without the
// Sagnac term they would be 19-40 m (RMS 28.7 m). GPS + Galileo alone would give RMS 3.7 m:
// GLONASS signals carry inter-frequency biases the single GLONASS ISRB does not remove.
// Bounds: 15 m per epoch, 9 m RMS.
// Heights: SPP sits 11.6 m below the reference on average after the dataset's documented 61 m
// height correction (72.6 m below without it); the bound of 20 m checks that correction.
TEST(SppAndroid, Pixel4In2021HasHorizontalErrorBelow15mPerEpochAnd9mRms) {
  const fs::path dir = fixtureDir("google_decimeter_2021");
  SKIP_WITHOUT(dir);
  std::string why;
  const auto gnss = readAndroidGnss((dir / "Pixel4_derived.csv").string(), AndroidDerivedOptions{});
  why = gnss.reason();
  ASSERT_TRUE(gnss) << why;
  const auto truth = readAndroidGroundTruth((dir / "Pixel4_ground_truth.csv").string(), {});
  why = truth.reason();
  ASSERT_TRUE(truth) << why;
  EXPECT_EQ(gnss->summary.malformed_lines, 0);
  EXPECT_EQ(truth->summary.malformed_lines, 0);
  EXPECT_EQ(truth->points.size(), 199u);
  ASSERT_EQ(gnss->epochs.size(), 7u);
  // Every satellite with L5/E5a also has L1/E1 here: each second-band signal is counted once.
  EXPECT_EQ(gnss->summary.skipped.at("other band of a satellite already used"), 50);

  const Errors e = sppErrors(gnss->epochs, truth->points);
  ASSERT_EQ(e.horizontal.size(), 7u);
  for (size_t k = 0; k < e.horizontal.size(); ++k) EXPECT_LT(e.horizontal[k], 15.0) << "epoch " << k;
  EXPECT_LT(e.horizontal_rms, 9.0);
  EXPECT_LT(std::abs(e.mean_up), 20.0);
}

// 2022 device_gnss.csv, 6 epochs with C/N0 and elevations from the dataset,
// so (17) weights apply in full; 20 satellites of four systems used, QZSS skipped.
// Measured horizontal errors: 8.8, 7.2, 5.5, 1.5, 3.2, 1.8 m (RMS 5.4 m). Bounds: 10 m, 7 m RMS.
TEST(SppAndroid, DeviceGnssIn2022HasHorizontalErrorBelow10mPerEpochAnd7mRms) {
  const fs::path dir = fixtureDir("google_decimeter_2022");
  SKIP_WITHOUT(dir);
  std::string why;
  const auto gnss = readAndroidGnss((dir / "device_gnss.csv").string(), AndroidDerivedOptions{});
  why = gnss.reason();
  ASSERT_TRUE(gnss) << why;
  const auto truth = readAndroidGroundTruth((dir / "ground_truth.csv").string(), {});
  why = truth.reason();
  ASSERT_TRUE(truth) << why;
  EXPECT_EQ(gnss->summary.malformed_lines, 0);
  ASSERT_EQ(gnss->epochs.size(), 6u);
  EXPECT_GT(gnss->summary.skipped.at("constellation not estimated: QZSS"), 0);
  for (const auto& obs : gnss->epochs.front().observations) {
    EXPECT_GT(obs.cn0, 0.0);
    EXPECT_NE(obs.elevation, 0.0);
  }
  const Errors e = sppErrors(gnss->epochs, truth->points);
  ASSERT_EQ(e.horizontal.size(), 6u);
  for (size_t k = 0; k < e.horizontal.size(); ++k) EXPECT_LT(e.horizontal[k], 10.0) << "epoch " << k;
  EXPECT_LT(e.horizontal_rms, 7.0);
}

// 2023 Pixel 7 Pro, 5 epochs, 21 satellites. Measured: 2.5, 2.5, 3.2, 4.4, 0.7 m (RMS 2.9 m).
// Bounds: 6 m per epoch, 4 m RMS.
TEST(SppAndroid, Pixel7ProIn2023HasHorizontalErrorBelow6mPerEpochAnd4mRms) {
  const fs::path dir = fixtureDir("google_decimeter_2023_pixel7pro");
  SKIP_WITHOUT(dir);
  std::string why;
  const auto gnss = readAndroidGnss((dir / "device_gnss.csv").string(), AndroidDerivedOptions{});
  why = gnss.reason();
  ASSERT_TRUE(gnss) << why;
  const auto truth = readAndroidGroundTruth((dir / "ground_truth.csv").string(), {});
  why = truth.reason();
  ASSERT_TRUE(truth) << why;
  ASSERT_EQ(gnss->epochs.size(), 5u);
  const Errors e = sppErrors(gnss->epochs, truth->points);
  ASSERT_EQ(e.horizontal.size(), 5u);
  for (size_t k = 0; k < e.horizontal.size(); ++k) EXPECT_LT(e.horizontal[k], 6.0) << "epoch " << k;
  EXPECT_LT(e.horizontal_rms, 4.0);
}

// ---- the reader on small hand-written files -----------------------------------------------------

const char* kDerivedHeader =
    "collectionName,phoneName,millisSinceGpsEpoch,constellationType,svid,signalType,receivedSvTimeInGpsNanos,"
    "xSatPosM,ySatPosM,zSatPosM,xSatVelMps,ySatVelMps,zSatVelMps,satClkBiasM,satClkDriftMps,rawPrM,rawPrUncM,"
    "isrbM,ionoDelayM,tropoDelayM\n";

// A derived line for epoch stamp 1e12 ms, received satellite time chosen for a travel time of
// `travel_ms` after the one-epoch shift.
std::string derivedLine(int constellation, int svid, const char* signal, double raw_pr, double isrb,
                        double travel_ms = 75, long long stamp_ms = 1'000'000'000'000LL) {
  const double received_ns = (stamp_ms - 1000) * 1e6 - travel_ms * 1e6;
  return fmt::format("trace,Pixel4,{},{},{},{},{:.0f},-2179862.557,-26154875.769,-3437694.371,325.5,-419.7,3129.0,"
                     "-3793.067,-0.001,{},4.2,{},7.554,5.704\n",
                     stamp_ms, constellation, svid, signal, received_ns, raw_pr, isrb);
}

fs::path writeFile(const std::string& name, const std::string& text) {
  const fs::path path = fs::path(testing::TempDir()) / name;
  std::ofstream(path) << text;
  return path;
}

TEST(AndroidDerivedReader, MapsTimeCorrectionsAndConstellations) {
  const fs::path path = writeFile("derived_ok.csv", std::string(kDerivedHeader) +
                                                        derivedLine(1, 5, "GPS_L1", 23052313.867, 0) +
                                                        derivedLine(3, 24, "GLO_G1", 23794983.727, 1134.758) +
                                                        derivedLine(6, 13, "GAL_E5A", 23522506.859, -2350.5));
  std::string why;
  const auto data = readAndroidGnss(path.string(), AndroidDerivedOptions{});
  why = data.reason();
  ASSERT_TRUE(data) << why;
  ASSERT_EQ(data->epochs.size(), 1u);
  const PseudorangeEpoch& e = data->epochs[0];
  EXPECT_EQ(e.time, 1'000'000'000'000LL * 1'000'000 - kNanosPerSecond);  // one epoch earlier
  ASSERT_EQ(e.observations.size(), 3u);
  EXPECT_EQ(e.observations[0].system, GnssSystem::GPS);
  EXPECT_EQ(e.observations[1].system, GnssSystem::GLONASS);
  EXPECT_EQ(e.observations[2].system, GnssSystem::Galileo);
  EXPECT_EQ(e.observations[1].prn, 24);
  // ISRB leaves the measurement; the other corrections travel with it.
  EXPECT_NEAR(e.observations[1].pseudorange, 23794983.727 - 1134.758, 1e-6);
  EXPECT_NEAR(e.observations[2].pseudorange, 23522506.859 + 2350.5, 1e-6);
  EXPECT_DOUBLE_EQ(e.observations[0].satellite_clock, -3793.067);
  EXPECT_DOUBLE_EQ(e.observations[0].iono, 7.554);
  EXPECT_DOUBLE_EQ(e.observations[0].tropo, 5.704);
  EXPECT_DOUBLE_EQ(e.observations[0].sat_position.y(), -26154875.769);
  EXPECT_DOUBLE_EQ(e.observations[0].sat_velocity.z(), 3129.0);
  EXPECT_EQ(e.observations[0].cn0, 0.0);  // the 2021 format has none
  EXPECT_EQ(data->summary.data_lines, 3);
  EXPECT_EQ(data->summary.observations, 3);
  EXPECT_TRUE(data->summary.skipped.empty());
}

TEST(AndroidDerivedReader, KeepsOneSignalPerSatelliteOnThePreferredBand) {
  const std::string text = std::string(kDerivedHeader) + derivedLine(1, 24, "GPS_L5", 2.3e7 + 10, -2352.9) +
                           derivedLine(1, 24, "GPS_L1", 2.3e7, 0) + derivedLine(6, 7, "GAL_E5A", 2.4e7, -2350.5);
  const fs::path path = writeFile("derived_bands.csv", text);
  const auto l1 = readAndroidGnss(path.string(), AndroidDerivedOptions{});
  ASSERT_TRUE(l1);
  ASSERT_EQ(l1->epochs.size(), 1u);
  ASSERT_EQ(l1->epochs[0].observations.size(), 2u);  // G24 on L1, E07 on E5a (its only signal)
  EXPECT_NEAR(l1->epochs[0].observations[0].pseudorange, 2.3e7, 1e-6);
  EXPECT_EQ(l1->epochs[0].observations[1].prn, 7);
  EXPECT_EQ(l1->summary.skipped.at("other band of a satellite already used"), 1);

  AndroidDerivedOptions prefer_l5;
  prefer_l5.preferred_band = AndroidBand::L5;
  const auto l5 = readAndroidGnss(path.string(), prefer_l5);
  ASSERT_TRUE(l5);
  ASSERT_EQ(l5->epochs.size(), 1u);
  EXPECT_NEAR(l5->epochs[0].observations[0].pseudorange, 2.3e7 + 10 + 2352.9, 1e-6);
}

TEST(AndroidDerivedReader, SkipsUnsupportedConstellationsAndTimingOutliersWithCounts) {
  const std::string text = std::string(kDerivedHeader) + derivedLine(2, 131, "SBAS_L1", 3.8e7, 0) +
                           derivedLine(4, 194, "QZS_J1", 3.9e7, 0) + derivedLine(4, 195, "QZS_J1", 3.9e7, 0) +
                           derivedLine(1, 9, "GPS_L1", 2.2e7, 0, /*travel_ms=*/450) + derivedLine(1, 10, "GPS_L1", 2.2e7, 0);
  const auto data = readAndroidGnss(writeFile("derived_skips.csv", text).string(), AndroidDerivedOptions{});
  ASSERT_TRUE(data);
  EXPECT_EQ(data->summary.skipped.at("constellation not estimated: SBAS"), 1);
  EXPECT_EQ(data->summary.skipped.at("constellation not estimated: QZSS"), 2);
  EXPECT_EQ(data->summary.skipped.at("implausible signal travel time"), 1);
  ASSERT_EQ(data->epochs.size(), 1u);
  ASSERT_EQ(data->epochs[0].observations.size(), 1u);
  EXPECT_EQ(data->epochs[0].observations[0].prn, 10);
}

TEST(AndroidDerivedReader, MalformedLinesAreReportedWithFileAndLineAndSkipped) {
  std::string bad_number = derivedLine(1, 5, "GPS_L1", 2.3e7, 0);
  bad_number.replace(bad_number.find("23000000"), 8, "2300x000");
  const std::string text = std::string(kDerivedHeader) + derivedLine(1, 2, "GPS_L1", 2.2e7, 0) +  // line 2
                           bad_number +                                                           // line 3
                           "trace,Pixel4,1000000000000,1,6\n" +                                   // line 4
                           "\n" +                                                                 // blank: ignored
                           derivedLine(1, 7, "GPS_L1", -5.0, 0);                                  // line 6
  const fs::path path = writeFile("derived_bad.csv", text);
  std::string why;
  const auto data = readAndroidGnss(path.string(), AndroidDerivedOptions{});
  why = data.reason();
  ASSERT_TRUE(data) << why;
  EXPECT_EQ(data->summary.malformed_lines, 3);
  ASSERT_EQ(data->summary.problems.size(), 3u);
  EXPECT_EQ(data->summary.problems[0].rfind(path.string() + ":3: rawPrM '2300x000", 0), 0u) << data->summary.problems[0];
  EXPECT_NE(data->summary.problems[1].find(":4: 5 fields where the header has 20"), std::string::npos)
      << data->summary.problems[1];
  EXPECT_NE(data->summary.problems[2].find(":6: rawPrM -5 is not positive"), std::string::npos) << data->summary.problems[2];
  ASSERT_EQ(data->epochs.size(), 1u);
  EXPECT_EQ(data->epochs[0].observations.size(), 1u);
}

TEST(AndroidDerivedReader, MissingFileOrColumnsFailTheRead) {
  std::string why;
  why = readAndroidGnss("/nonexistent/derived.csv", AndroidDerivedOptions{}).reason();
  EXPECT_FALSE(why.empty());
  EXPECT_NE(why.find("/nonexistent/derived.csv: cannot open"), std::string::npos) << why;

  std::string header = kDerivedHeader;
  header.replace(header.find(",isrbM"), 6, "");
  why = readAndroidGnss(writeFile("derived_noisrb.csv", header).string(), AndroidDerivedOptions{}).reason();
  EXPECT_FALSE(why.empty());
  EXPECT_NE(why.find("lacks column(s) isrbM"), std::string::npos) << why;

  why = readAndroidGnss(writeFile("not_gnss.csv", "a,b,c\n1,2,3\n").string(), AndroidDerivedOptions{}).reason();
  EXPECT_FALSE(why.empty());
  EXPECT_NE(why.find(":1: header is neither"), std::string::npos) << why;
  why = readAndroidGnss(writeFile("empty.csv", "").string(), AndroidDerivedOptions{}).reason();
  EXPECT_FALSE(why.empty());
  EXPECT_NE(why.find("empty"), std::string::npos) << why;
}

TEST(AndroidGroundTruthReader, ConvertsGeodeticToEcefWithThe2021HeightCorrection) {
  const std::string text =
      "collectionName,phoneName,millisSinceGpsEpoch,latDeg,lngDeg,heightAboveWgs84EllipsoidM,timeSinceFirstFixSeconds,"
      "hDop,vDop,speedMps,courseDegree\n"
      "trace,Pixel4,1273529463442,37.4235759540,-122.0941320350,33.21,551.44,1.10,0.00,2.00,90.0\n"
      "trace,Pixel4,1273529464442,97.0,-122.09,33.21,552.44,1.10,0.00,0.00,12.70\n";
  const fs::path path = writeFile("truth_2021.csv", text);
  std::string why;
  const auto data = readAndroidGroundTruth(path.string(), {});
  why = data.reason();
  ASSERT_TRUE(data) << why;
  ASSERT_EQ(data->points.size(), 1u);
  const GroundTruth& g = data->points[0];
  EXPECT_EQ(g.time, 1273529463442LL * 1'000'000);
  const Vec3 expected = geodeticToEcef({37.4235759540 * M_PI / 180, -122.0941320350 * M_PI / 180, 33.21 - 61.0});
  EXPECT_LT((g.position - expected).norm(), 1e-6);
  // 2 m/s on course 90 deg is due east.
  EXPECT_LT((g.velocity - 2.0 * enuToEcefRotation(g.position).col(0)).norm(), 1e-9);
  ASSERT_EQ(data->summary.problems.size(), 1u);
  EXPECT_NE(data->summary.problems[0].find(":3: latitude 97"), std::string::npos) << data->summary.problems[0];

  AndroidGroundTruthOptions as_is;
  as_is.height_offset_2021_m = 0;
  const auto raw = readAndroidGroundTruth(path.string(), as_is);
  ASSERT_TRUE(raw);
  ASSERT_EQ(raw->points.size(), 1u);
  EXPECT_NEAR(ecefToGeodetic(raw->points[0].position).height, 33.21, 1e-6);
}

TEST(AndroidTime, UnixMillisecondsMapToGpsTimeWithLeapSeconds) {
  // 2021-04-29: GPS - UTC = 18 s. The 2022 device_gnss.csv fixture stamps this instant
  // utcTimeMillis 1619735725999 and ArrivalTimeNanosSinceGpsEpoch 1.3037709439996923e18.
  EXPECT_EQ(gpsTimeFromUnixMillis(1619735725999LL), 1303770943999LL * 1'000'000);
  // 2016-06-01 00:00:00 UTC: 17 s.
  EXPECT_EQ(gpsTimeFromUnixMillis(1464739200000LL), (1464739200000LL - 315964800000LL + 17000) * 1'000'000);
  // The GPS epoch itself, and before it.
  EXPECT_EQ(gpsTimeFromUnixMillis(315964800000LL), 0);
  EXPECT_FALSE(gpsTimeFromUnixMillis(315964799999LL));
}

}  // namespace
}  // namespace canyon
