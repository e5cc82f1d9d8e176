// RINEX 3 navigation and observation readers on small hand-written files: fields land where the
// format puts them, and each kind of bad input (wrong version, missing header fields, bad numbers,
// cut records) is reported as file:line with the reason while everything else is still read.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <sstream>

#include "clients/adapters/rinex_conversion.h"
#include "clients/adapters/rinex_navigation.h"
#include "clients/adapters/rinex_observation.h"
#include "clients/adapters/rinex_signals.h"
#include "solver/gnss/gnss_ephemeris_time.h"

namespace canyon {
namespace {

std::string header(const std::string& content, const std::string& label) {
  return fmt::format("{:<60}{:<20}\n", content, label);
}

std::string navHeader(const std::string& version = "3.04") {
  return header(fmt::format("{:>9}           N: GNSS NAV DATA    M: Mixed", version), "RINEX VERSION / TYPE") +
         header("GPSA   1.1176E-08  7.4506E-09 -5.9605E-08 -5.9605E-08", "IONOSPHERIC CORR") +
         header("GPSB   9.0112E+04  1.6384E+04 -1.9661E+05 -6.5536E+04", "IONOSPHERIC CORR") +
         header("", "END OF HEADER");
}

std::string orbitLine(double a, double b, double c, double d) {
  return fmt::format("    {:19.12E}{:19.12E}{:19.12E}{:19.12E}\n", a, b, c, d);
}

// A Keplerian record (GPS, Galileo, BeiDou layout) with recognisable values: slot 3 of line 6
// (IODC, BGD E5b/E1, TGD2) is `last_group`, line 5 slot 1 `line5_slot1`.
std::string keplerRecord(const std::string& sat, const std::string& epoch, double line5_slot1 = 0,
                         double last_group = 4) {
  return fmt::format("{} {}{:19.12E}{:19.12E}{:19.12E}\n", sat, epoch, -3.4e-4, 1.3e-11, 0.0) +
         orbitLine(83, -16.78, 4.7e-9, 2.73) + orbitLine(-8.9e-7, 8.6e-3, 5.6e-6, 5153.64) +
         orbitLine(410400, 1.1e-8, 2.24, -1.6e-7) + orbitLine(0.9657, 271.7, -2.06, -7.96e-9) +
         orbitLine(9.7e-11, line5_slot1, 2381, 0) + orbitLine(2, 0, 9.3e-9, last_group) + orbitLine(408756, 4, 0, 0);
}

RinexNavigation readNav(const std::string& text) {
  std::istringstream in(text);
  return readRinexNavigation(in, "test.nav");
}

std::string issuesText(const std::vector<LogIssue>& issues) {
  std::string out;
  for (const auto& i : issues) out += describe(i) + "\n";
  return out;
}

TEST(RinexNavigationTest, ReadsGpsGalileoBeidouRecordsAndKlobuchar) {
  const std::string glonass = "R05 2025 08 28 17 45 00 1.0E-05 0.0 0.0\n" + orbitLine(1, 2, 3, 4) +
                              orbitLine(1, 2, 3, 4) + orbitLine(1, 2, 3, 4);
  const auto nav = readNav(navHeader() + keplerRecord("G32", "2025 08 28 18 00 00") + glonass +
                           keplerRecord("E07", "2025 08 28 18 00 00", 517, 5e-9) +
                           keplerRecord("C21", "2025 08 28 18 00 00", 0, 6e-9));
  EXPECT_TRUE(nav.issues.empty()) << issuesText(nav.issues);
  ASSERT_EQ(nav.ephemerides.size(), 3u);
  const BroadcastEphemeris& g = nav.ephemerides[0];
  EXPECT_EQ(g.system, GnssSystem::GPS);
  EXPECT_EQ(g.prn, 32);
  EXPECT_DOUBLE_EQ(g.af0, -3.4e-4);
  EXPECT_DOUBLE_EQ(g.sqrt_a, 5153.64);
  EXPECT_DOUBLE_EQ(g.i0, 0.9657);
  EXPECT_DOUBLE_EQ(g.omega_dot, -7.96e-9);
  EXPECT_EQ(g.iode, 83);
  EXPECT_EQ(g.iodc, 4);
  EXPECT_DOUBLE_EQ(g.group_delay_1, 9.3e-9);
  const GpsNanos toc = *gpsTimeFromGpstCalendar({2025, 8, 28, 18, 0, 0});
  EXPECT_EQ(g.toc, toc);
  EXPECT_EQ(g.toe, toc);  // 410400 s of week is 18:00 on that Thursday
  const BroadcastEphemeris& e = nav.ephemerides[1];
  EXPECT_EQ(e.system, GnssSystem::Galileo);
  EXPECT_DOUBLE_EQ(e.group_delay_1, 5e-9);    // BGD(E5b,E1)
  EXPECT_DOUBLE_EQ(e.group_delay_2, 9.3e-9);  // BGD(E5a,E1)
  EXPECT_EQ(e.iodc, -1);
  const BroadcastEphemeris& c = nav.ephemerides[2];
  EXPECT_EQ(c.system, GnssSystem::BeiDou);
  EXPECT_EQ(c.toc, toc + 14 * kNanosPerSecond);  // the epoch is BDT
  EXPECT_DOUBLE_EQ(c.group_delay_2, 6e-9);
  EXPECT_EQ(c.iodc, 4);
  ASSERT_TRUE(nav.ionosphere.gps.has_value());
  EXPECT_DOUBLE_EQ(nav.ionosphere.gps->alpha[0], 1.1176e-8);
  EXPECT_DOUBLE_EQ(nav.ionosphere.gps->beta[3], -6.5536e4);
  EXPECT_FALSE(nav.ionosphere.beidou.has_value());
  EXPECT_EQ(nav.skipped.size(), 1u);
}

TEST(RinexNavigationTest, GalileoFnavRecordsArePassedOver) {
  const auto nav = readNav(navHeader() + keplerRecord("E07", "2025 08 28 18 00 00", 258));
  EXPECT_TRUE(nav.issues.empty()) << issuesText(nav.issues);
  EXPECT_TRUE(nav.ephemerides.empty());
  EXPECT_EQ(nav.skipped.size(), 1u);
}

TEST(RinexNavigationTest, BadNumberDropsOnlyItsRecord) {
  std::string bad = keplerRecord("G10", "2025 08 28 18 00 00");
  const std::size_t at = bad.find('\n') + 1 + 4 + 19;  // Crs, line 2 of the record
  bad.replace(at, 19, "        12.3.4E+01");
  const auto nav = readNav(navHeader() + bad + keplerRecord("G23", "2025 08 28 18 00 00"));
  ASSERT_EQ(nav.issues.size(), 1u);
  EXPECT_EQ(nav.issues[0].line, 5);  // the record's first line, after four header lines
  EXPECT_NE(nav.issues[0].reason.find("Crs"), std::string::npos) << nav.issues[0].reason;
  EXPECT_NE(describe(nav.issues[0]).find("test.nav:5:"), std::string::npos) << describe(nav.issues[0]);
  ASSERT_EQ(nav.ephemerides.size(), 1u);
  EXPECT_EQ(nav.ephemerides[0].prn, 23);
}

TEST(RinexNavigationTest, WholeNumberFieldsOutOfRangeDropTheRecord) {
  std::string bad = keplerRecord("G10", "2025 08 28 18 00 00");
  const std::size_t at = bad.find('\n') + 1 + 4;  // IODE, line 2 of the record
  bad.replace(at, 19, " 8.300000000000E+41");
  const auto nav = readNav(navHeader() + bad + keplerRecord("G23", "2025 08 28 18 00 00"));
  ASSERT_EQ(nav.issues.size(), 1u) << issuesText(nav.issues);
  EXPECT_NE(nav.issues[0].reason.find("issue of data"), std::string::npos) << nav.issues[0].reason;
  ASSERT_EQ(nav.ephemerides.size(), 1u);
  EXPECT_EQ(nav.ephemerides[0].prn, 23);
}

TEST(RinexNavigationTest, OrbitAndClockFarOutOfRangeDropTheRecord) {
  std::string bad = keplerRecord("G10", "2025 08 28 18 00 00");
  bad.replace(4 + 19, 19, " 3.000000000000E+22");  // af0
  const auto nav = readNav(navHeader() + bad + keplerRecord("G23", "2025 08 28 18 00 00"));
  ASSERT_EQ(nav.issues.size(), 1u) << issuesText(nav.issues);
  EXPECT_NE(nav.issues[0].reason.find("clock out of range"), std::string::npos) << nav.issues[0].reason;
  ASSERT_EQ(nav.ephemerides.size(), 1u);
}

TEST(RinexNavigationTest, RecordCutByTheEndIsReported) {
  std::string cut = keplerRecord("G23", "2025 08 28 18 00 00");
  cut.resize(cut.find("    ", cut.find('\n') + 1 + 3 * 81));
  const auto nav = readNav(navHeader() + keplerRecord("G10", "2025 08 28 18 00 00") + cut);
  ASSERT_EQ(nav.issues.size(), 1u) << issuesText(nav.issues);
  EXPECT_NE(nav.issues[0].reason.find("cut short"), std::string::npos) << nav.issues[0].reason;
  ASSERT_EQ(nav.ephemerides.size(), 1u);
  EXPECT_EQ(nav.ephemerides[0].prn, 10);
}

TEST(RinexNavigationTest, WrongVersionOrTypeOrNoEndOfHeaderIsRefused) {
  for (const char* version : {"2.11", "4.01"}) {
    const auto nav = readNav(navHeader(version) + keplerRecord("G10", "2025 08 28 18 00 00"));
    ASSERT_EQ(nav.issues.size(), 1u);
    EXPECT_EQ(nav.issues[0].line, 1);
    EXPECT_NE(nav.issues[0].reason.find("not supported"), std::string::npos) << nav.issues[0].reason;
    EXPECT_TRUE(nav.ephemerides.empty());
  }
  const auto obs_type = readNav(header("     3.04           OBSERVATION DATA    M", "RINEX VERSION / TYPE") +
                                header("", "END OF HEADER"));
  ASSERT_EQ(obs_type.issues.size(), 1u);
  EXPECT_NE(obs_type.issues[0].reason.find("navigation"), std::string::npos) << obs_type.issues[0].reason;
  const auto no_end = readNav(header("     3.04           N: GNSS NAV DATA    M", "RINEX VERSION / TYPE"));
  ASSERT_EQ(no_end.issues.size(), 1u);
  EXPECT_NE(no_end.issues[0].reason.find("END OF HEADER"), std::string::npos) << no_end.issues[0].reason;
}

std::string obsHeader(const std::string& time_system = "GPS", bool with_types = true) {
  std::string h = header("     3.04           OBSERVATION DATA    M: Mixed", "RINEX VERSION / TYPE");
  if (with_types) {
    h += header("G    4 C1C L1C D1C S1C", "SYS / # / OBS TYPES");
    h += header("C    2 C2I C6I", "SYS / # / OBS TYPES");
    h += header("R    1 C1C", "SYS / # / OBS TYPES");
  }
  h += header(fmt::format("  2025    08    28    17    30   39.7480000     {}", time_system), "TIME OF FIRST OBS");
  return h + header("", "END OF HEADER");
}

std::string epochLine(const std::string& seconds, int count, int flag = 0) {
  return fmt::format("> 2025 08 28 17 30 {:>10}  {}{:3d}\n", seconds, flag, count);
}

std::vector<RinexEpoch> readAll(const std::string& text, std::vector<LogIssue>* issues, bool* header_ok = nullptr) {
  std::istringstream in(text);
  RinexObservationReader reader(in, "test.obs");
  std::vector<RinexEpoch> out;
  while (auto e = reader.next()) out.push_back(*e);
  *issues = reader.issues();
  if (header_ok) *header_ok = reader.headerOk();
  return out;
}

const std::string kG10 = "G10  20576396.770   108129693.9341       1064.326          51.000\n";
const std::string kC21 = fmt::format("C21{:14.3f}  {:14.3f}\n", 21000000.125, 22000000.250);

TEST(RinexObservationTest, ReadsValuesByCodeAndEpochTimes) {
  std::vector<LogIssue> issues;
  const auto epochs =
      readAll(obsHeader() + epochLine("39.7480000", 2) + kG10 + kC21 + epochLine("39.9980000", 1) + kG10, &issues);
  EXPECT_TRUE(issues.empty()) << issuesText(issues);
  ASSERT_EQ(epochs.size(), 2u);
  EXPECT_EQ(epochs[0].time, *gpsTimeFromGpstCalendar({2025, 8, 28, 17, 30, 39.748}));
  EXPECT_EQ(epochs[1].time - epochs[0].time, GpsNanos{250'000'000});
  ASSERT_EQ(epochs[0].satellites.size(), 2u);
  const auto& g = epochs[0].satellites[0];
  EXPECT_EQ(g.system, 'G');
  EXPECT_EQ(g.prn, 10);
  EXPECT_DOUBLE_EQ(g.values.at("C1C"), 20576396.770);
  EXPECT_DOUBLE_EQ(g.values.at("D1C"), 1064.326);
  EXPECT_DOUBLE_EQ(g.values.at("L1C"), 108129693.934);  // the loss-of-lock and strength digits are not part of it
  EXPECT_DOUBLE_EQ(g.values.at("S1C"), 51.0);
  EXPECT_DOUBLE_EQ(epochs[0].satellites[1].values.at("C6I"), 22000000.250);
  EXPECT_EQ(epochs[0].satellites[1].values.count("C2I"), 1u);
}

TEST(RinexObservationTest, BeidouTimeIsFourteenSecondsBehindGps) {
  std::vector<LogIssue> issues;
  const auto epochs = readAll(obsHeader("BDT") + epochLine("39.7480000", 1) + kC21, &issues);
  ASSERT_EQ(epochs.size(), 1u);
  EXPECT_EQ(epochs[0].time, *gpsTimeFromGpstCalendar({2025, 8, 28, 17, 30, 39.748}) + 14 * kNanosPerSecond);
}

TEST(RinexObservationTest, TrailingBlanksAreNoValuesButAnExtraValueDropsTheSatellite) {
  std::vector<LogIssue> issues;
  const std::string padded = kC21.substr(0, kC21.size() - 1) + std::string(40, ' ') + "\n";
  const std::string extra = kC21.substr(0, kC21.size() - 1) + "  23000000.500\n";
  const auto epochs = readAll(obsHeader() + epochLine("39.7480000", 2) + padded + kG10 + epochLine("39.9980000", 2) +
                                  extra + kG10,
                              &issues);
  ASSERT_EQ(issues.size(), 1u) << issuesText(issues);
  EXPECT_EQ(issues[0].line, 11);
  EXPECT_NE(issues[0].reason.find("more values"), std::string::npos) << issues[0].reason;
  ASSERT_EQ(epochs.size(), 2u);
  EXPECT_EQ(epochs[0].satellites.size(), 2u);
  ASSERT_EQ(epochs[1].satellites.size(), 1u);
  EXPECT_EQ(epochs[1].satellites[0].prn, 10);
}

TEST(RinexObservationTest, BadValueDropsOnlyThatValue) {
  std::string bad = kG10;
  bad.replace(3, 14, "  20576x96.770");
  std::vector<LogIssue> issues;
  const auto epochs = readAll(obsHeader() + epochLine("39.7480000", 2) + bad + kC21, &issues);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].line, 8);
  EXPECT_NE(issues[0].reason.find("G10 C1C"), std::string::npos) << issues[0].reason;
  ASSERT_EQ(epochs.size(), 1u);
  ASSERT_EQ(epochs[0].satellites.size(), 2u);
  EXPECT_EQ(epochs[0].satellites[0].values.count("C1C"), 0u);
  EXPECT_EQ(epochs[0].satellites[0].values.count("D1C"), 1u);
}

TEST(RinexObservationTest, CutAndMiscountedEpochsAreDroppedAndTheRestRead) {
  std::vector<LogIssue> issues;
  // Epoch 1 announces 3 satellites but the next epoch starts after 1; epoch 3 is cut by the end.
  const auto epochs = readAll(obsHeader() + epochLine("39.7480000", 3) + kG10 + epochLine("39.9980000", 1) + kG10 +
                                  epochLine("40.2480000", 2) + kG10,
                              &issues);
  ASSERT_EQ(issues.size(), 2u) << issuesText(issues);
  EXPECT_EQ(issues[0].line, 7);
  EXPECT_NE(issues[0].reason.find("next epoch starts"), std::string::npos) << issues[0].reason;
  EXPECT_EQ(issues[1].line, 11);
  EXPECT_NE(issues[1].reason.find("cut short"), std::string::npos) << issues[1].reason;
  ASSERT_EQ(epochs.size(), 1u);
  EXPECT_EQ(epochs[0].line, 9);
}

TEST(RinexObservationTest, BadEpochRecordsAreDroppedWithTheirSatellites) {
  std::vector<LogIssue> issues;
  std::string bad_date = epochLine("39.7480000", 1);
  bad_date.replace(7, 2, "13");  // month 13
  const auto epochs =
      readAll(obsHeader() + bad_date + kG10 + epochLine("39.9980000", 1) + kG10 + epochLine("39.9980000", 1) + kG10 +
                  epochLine("40.0000000", 2, 4) + "comment\n" + "comment\n" + epochLine("40.2480000", 1) + kG10,
              &issues);
  ASSERT_EQ(issues.size(), 2u) << issuesText(issues);
  EXPECT_EQ(issues[0].line, 7);
  EXPECT_NE(issues[0].reason.find("2025-13-28"), std::string::npos) << issues[0].reason;
  EXPECT_EQ(issues[1].line, 11);
  EXPECT_NE(issues[1].reason.find("not after"), std::string::npos) << issues[1].reason;
  ASSERT_EQ(epochs.size(), 2u);
  EXPECT_EQ(epochs[1].line, 16);
}

TEST(RinexObservationTest, BadHeadersAreRefusedWithTheReason) {
  std::vector<LogIssue> issues;
  bool ok = true;
  readAll(obsHeader("GPS", false) + epochLine("39.7480000", 1) + kG10, &issues, &ok);
  EXPECT_FALSE(ok);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_NE(issues[0].reason.find("SYS / # / OBS TYPES"), std::string::npos) << issues[0].reason;
  std::string v2 = obsHeader();
  v2.replace(5, 4, "2.11");
  readAll(v2, &issues, &ok);
  EXPECT_FALSE(ok);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_NE(issues[0].reason.find("2.11 is not supported"), std::string::npos) << issues[0].reason;
  readAll(obsHeader("GLO"), &issues, &ok);
  EXPECT_FALSE(ok);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_NE(issues[0].reason.find("GLO"), std::string::npos) << issues[0].reason;
  const std::string cut = obsHeader();
  readAll(cut.substr(0, cut.find("END OF HEADER") - 60), &issues, &ok);
  EXPECT_FALSE(ok);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_NE(issues[0].reason.find("END OF HEADER"), std::string::npos) << issues[0].reason;
}

TEST(RinexConversionTest, PseudorangesFarOutOfRangeAreLeftOut) {
  PseudorangeBuilder builder;
  TrackedSignal huge;
  huge.pseudorange_m = 2.99e22;
  const auto epoch = builder.build(0, {huge}, EphemerisStore{}, IonosphereCoefficients{});
  EXPECT_TRUE(epoch.observations.empty());
  EXPECT_EQ(builder.summary().skipped.count("pseudorange outside (0, 1e9) m"), 1u);
}

TEST(RinexSignalsTest, ChoosesTheUbxPathsSignalsWithTheirGroupDelays) {
  RinexEpoch epoch;
  epoch.satellites = {
      {'G', 10, {{"C2L", 2.1e7}, {"C1C", 2.0e7}, {"S1C", 45}, {"D1C", -100}}},
      {'E', 7, {{"C1X", 2.3e7}, {"C1C", 2.2e7}}},
      {'C', 21, {{"C6I", 2.5e7}, {"S6I", 40}}},
      {'C', 22, {{"C6I", 2.5e7}, {"C2I", 2.4e7}}},
      {'R', 5, {{"C1C", 2.0e7}}},
      {'G', 11, {{"C2L", 2.1e7}}},
  };
  std::map<std::string, int> skipped;
  const auto signals = chooseRinexSignals(epoch, &skipped);
  ASSERT_EQ(signals.size(), 4u);
  EXPECT_DOUBLE_EQ(signals[0].pseudorange_m, 2.0e7);
  EXPECT_DOUBLE_EQ(signals[0].cn0_dbhz, 45);
  EXPECT_DOUBLE_EQ(signals[0].doppler_hz, -100);
  EXPECT_EQ(signals[0].group_delay, GroupDelayTerm::First);
  EXPECT_DOUBLE_EQ(signals[1].pseudorange_m, 2.2e7);        // E1 C before E1 B+C
  EXPECT_EQ(signals[2].group_delay, GroupDelayTerm::None);  // B3I
  EXPECT_DOUBLE_EQ(signals[2].cn0_dbhz, 40);
  EXPECT_DOUBLE_EQ(signals[3].pseudorange_m, 2.4e7);  // B1I before B3I
  EXPECT_EQ(signals[3].group_delay, GroupDelayTerm::First);
  EXPECT_EQ(skipped.size(), 2u);  // GLONASS, and G11 without L1 C/A
}

}  // namespace
}  // namespace canyon
