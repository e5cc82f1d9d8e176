// The RINEX path against the UBX path and against RTKLIB, on walk_0827: Debian's RTKLIB (convbin)
// converts the UBX recording to RINEX 3.04 at test time, canyon-rinex2log's conversion must give
// the same epochs and observations as canyon-ubx2log's, and canyon's SPP of those epochs must sit
// where RTKLIB's own single point solution (rnx2rtkp) puts them. Skips (fails with
// CANYON_REQUIRE_DATA=1) without the recording or without the rtklib package.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include "clients/adapters/rinex_conversion.h"
#include "clients/adapters/ubx_record_decoder.h"
#include "shared_data.h"
#include "solver/gnss/spp.h"

namespace canyon {
namespace {

namespace fs = std::filesystem;

fs::path walkUbx() { return test::sharedData() / "rtklibexplorer_gnss_imu" / "walk_0827" / "gnss_1730.ubx"; }

bool onPath(const char* program) {
  return std::system(fmt::format("command -v {} > /dev/null 2>&1", program).c_str()) == 0;
}

// convbin's RINEX of walk_0827 in a fresh folder of the build tree (one per process: ctest runs
// the tests of this file in parallel).
class RinexWalk : public ::testing::Test {
 protected:
  void SetUp() override {
    CANYON_NEEDS_DATA(fs::is_regular_file(walkUbx()), "walk_0827 recording", walkUbx());
    CANYON_NEEDS_DATA(onPath("convbin") && onPath("rnx2rtkp"), "RTKLIB's convbin and rnx2rtkp (Debian package rtklib)",
                      "PATH");
    dir_ = fs::path(CANYON_TEST_BUILD_DIR) / fmt::format("rinex_walk_{}", ::getpid());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const std::string command =
        fmt::format("convbin -r ubx -v 3.04 -od -os -o '{}' -n '{}' '{}' > '{}' 2>&1", obs().string(), nav().string(),
                    walkUbx().string(), (dir_ / "convbin.out").string());
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    ASSERT_TRUE(fs::is_regular_file(obs()) && fs::is_regular_file(nav()));
  }
  void TearDown() override {
    if (!dir_.empty() && !HasFailure()) fs::remove_all(dir_);
  }
  fs::path obs() const { return dir_ / "walk.obs"; }
  fs::path nav() const { return dir_ / "walk.nav"; }

  // Both paths with the same builder options. The ionosphere is off in both: convbin writes no
  // IONOSPHERIC CORR lines, while the UBX path decodes BeiDou's Klobuchar coefficients.
  static PseudorangeBuilderOptions builderOptions() {
    PseudorangeBuilderOptions o;
    o.apply_ionosphere = false;
    return o;
  }
  RinexConversion rinex(bool spp_fixes = false) const {
    std::ifstream navigation(nav());
    std::vector<RinexNavigation> navs{readRinexNavigation(navigation, nav().string())};
    std::ifstream observations(obs());
    RinexConversionOptions options;
    options.pseudoranges = builderOptions();
    options.spp_fixes = spp_fixes;
    return convertRinex(observations, obs().string(), navs, options);
  }
  static std::vector<PseudorangeEpoch> ubxEpochs() {
    std::ifstream in(walkUbx(), std::ios::binary);
    const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    UbxRecordDecoderOptions options;
    options.pseudoranges = builderOptions();
    options.fix_source = FixSource::None;
    UbxRecordDecoder decoder("gnss_1730.ubx", options);
    auto records = decoder.feed(bytes.data(), bytes.size());
    auto rest = decoder.finish();
    records.insert(records.end(), rest.begin(), rest.end());
    std::vector<PseudorangeEpoch> epochs;
    for (const auto& r : records)
      if (const auto* e = std::get_if<PseudorangeEpoch>(&r)) epochs.push_back(*e);
    return epochs;
  }

  fs::path dir_;
};

// Tolerances: RINEX writes epochs to 0.1 us and pseudoranges to 1 mm; the satellite states follow
// from the same ephemerides at transmission times that differ by at most that rounding.
constexpr double kEpochToleranceS = 1e-7;
constexpr double kPseudorangeToleranceM = 0.001;
constexpr double kSatellitePositionToleranceM = 0.01;
constexpr double kSatelliteClockToleranceM = 0.001;
constexpr double kTroposphereToleranceM = 0.02;  // look angles come from each path's own position
constexpr double kElevationToleranceRad = 1e-4;
constexpr double kSppToleranceM = 0.05;  // canyon SPP vs RTKLIB rnx2rtkp on the same RINEX

TEST_F(RinexWalk, GivesTheEpochsAndPseudorangesOfTheUbxPath) {
  const RinexConversion conversion = rinex();
  for (const auto& issue : conversion.summary.issues) ADD_FAILURE() << describe(issue);
  std::vector<const PseudorangeEpoch*> rinex_epochs;
  for (const auto& r : conversion.records)
    if (const auto* e = std::get_if<PseudorangeEpoch>(&r)) rinex_epochs.push_back(e);
  const std::vector<PseudorangeEpoch> ubx = ubxEpochs();
  ASSERT_FALSE(ubx.empty());
  // RINEX carries every ephemerides from the start: each RAWX epoch with a GPS observation gives
  // an epoch, the UBX path's ones (which wait for the subframes) among them.
  EXPECT_EQ(conversion.summary.epochs_read, 536);
  EXPECT_EQ(rinex_epochs.size(), 536u);

  std::size_t matched_epochs = 0, matched = 0;
  double worst_time = 0, worst_pr = 0, worst_pos = 0, worst_clock = 0, worst_tropo = 0, worst_el = 0;
  auto at = rinex_epochs.begin();
  for (const PseudorangeEpoch& u : ubx) {
    at = std::lower_bound(at, rinex_epochs.end(), u.time - 1000,
                          [](const PseudorangeEpoch* e, GpsNanos t) { return e->time < t; });
    ASSERT_NE(at, rinex_epochs.end()) << "no RINEX epoch at the UBX epoch " << u.time;
    const PseudorangeEpoch& r = **at;
    const double dt = std::abs(secondsBetween(u.time, r.time));
    ASSERT_LE(dt, kEpochToleranceS) << "UBX epoch " << u.time << " vs RINEX " << r.time;
    worst_time = std::max(worst_time, dt);
    ++matched_epochs;
    // convbin's RINEX has GPS only with both observations and ephemerides (see docs/real-data.md).
    for (const SatelliteObservation& a : u.observations) {
      if (a.system != GnssSystem::GPS) continue;
      const auto b = std::find_if(r.observations.begin(), r.observations.end(), [&](const SatelliteObservation& o) {
        return o.system == a.system && o.prn == a.prn;
      });
      ASSERT_NE(b, r.observations.end()) << "G" << a.prn << " at " << u.time << " missing from the RINEX epoch";
      ++matched;
      worst_pr = std::max(worst_pr, std::abs(a.pseudorange - b->pseudorange));
      worst_pos = std::max(worst_pos, (a.sat_position - b->sat_position).norm());
      worst_clock = std::max(worst_clock, std::abs(a.satellite_clock - b->satellite_clock));
      worst_tropo = std::max(worst_tropo, std::abs(a.tropo - b->tropo));
      worst_el = std::max(worst_el, std::abs(a.elevation - b->elevation));
    }
  }
  std::cout << fmt::format(
      "UBX vs RINEX: {} epochs, {} GPS observations matched; largest differences: epoch {:.1f} ns, "
      "pseudorange {:.4f} m, satellite position {:.4f} m, clock {:.4f} m, tropo {:.4f} m, "
      "elevation {:.2e} rad\n",
      matched_epochs, matched, worst_time * 1e9, worst_pr, worst_pos, worst_clock, worst_tropo, worst_el);
  EXPECT_EQ(matched_epochs, ubx.size());
  EXPECT_GT(matched, 1000u);
  EXPECT_LE(worst_pr, kPseudorangeToleranceM);
  EXPECT_LE(worst_pos, kSatellitePositionToleranceM);
  EXPECT_LE(worst_clock, kSatelliteClockToleranceM);
  EXPECT_LE(worst_tropo, kTroposphereToleranceM);
  EXPECT_LE(worst_el, kElevationToleranceRad);
}

// rnx2rtkp's ECEF solutions, by GPS time in seconds.
std::map<double, Vec3> readRtklibXyz(const fs::path& path) {
  std::map<double, Vec3> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '%') continue;
    std::istringstream fields(line);
    int week = 0;
    double tow = 0;
    Vec3 p;
    if (fields >> week >> tow >> p.x() >> p.y() >> p.z()) out[week * 604800.0 + tow] = p;
  }
  return out;
}

TEST_F(RinexWalk, SppMatchesRtklibSinglePointSolution) {
  // RTKLIB with the models canyon applies to this RINEX: no ionosphere (no coefficients in the
  // file; RTKLIB would otherwise fall back to built-in ones), Saastamoinen, no elevation mask.
  const fs::path conf = dir_ / "spp.conf";
  std::ofstream(conf) << "pos1-ionoopt =off\npos1-tropopt =saas\npos1-elmask =0\nout-timef =tow\nout-solformat =xyz\n";
  const fs::path pos = dir_ / "spp.pos";
  const std::string command = fmt::format("rnx2rtkp -k '{}' -p 0 -o '{}' '{}' '{}' > /dev/null 2>&1", conf.string(),
                                          pos.string(), obs().string(), nav().string());
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const auto rtklib = readRtklibXyz(pos);
  ASSERT_GT(rtklib.size(), 500u);

  const RinexConversion conversion = rinex(true);
  std::vector<double> distances;
  for (const auto& r : conversion.records) {
    const auto* fix = std::get_if<PositionFix>(&r);
    if (!fix) continue;
    // RTKLIB stamps a solution with the receiver time minus its clock offset (here about 2 ms).
    const double t = toSeconds(fix->time);
    auto it = rtklib.lower_bound(t - 0.1);
    if (it == rtklib.end() || std::abs(it->first - t) > 0.1) continue;
    distances.push_back((fix->position - it->second).norm());
  }
  ASSERT_FALSE(distances.empty());
  std::sort(distances.begin(), distances.end());
  std::cout << fmt::format(
      "canyon SPP vs rnx2rtkp: {} epochs paired of {} canyon fixes and {} RTKLIB solutions; "
      "median {:.4f} m, largest {:.4f} m\n",
      distances.size(), conversion.summary.fixes, rtklib.size(), distances[distances.size() / 2], distances.back());
  EXPECT_EQ(distances.size(), rtklib.size());
  EXPECT_LE(distances.back(), kSppToleranceM);
}

}  // namespace
}  // namespace canyon
