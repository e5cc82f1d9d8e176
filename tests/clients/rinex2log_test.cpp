// canyon-rinex2log as a program: a RINEX pair becomes a canonical log, a bad line is reported as
// file:line on stderr without losing the rest, and the exit status says what happened.
#include <gtest/gtest.h>

#include <fstream>

#include "child_process.h"

namespace canyon {
namespace {

#ifdef CANYON_RINEX2LOG_EXE
const char* const kNav =
    "     3.04           N: GNSS NAV DATA    M: Mixed            RINEX VERSION / TYPE\n"
    "                                                            END OF HEADER\n"
    "G10 2025 08 28 18 00 00-5.162092857060E-04-8.185452315956E-12 0.000000000000E+00\n"
    "     9.700000000000E+01-1.396875000000E+01 3.787300613420E-09-2.260700875560E+00\n"
    "    -9.294599294660E-07 1.041801378600E-02 8.814036846160E-06 5.153649108890E+03\n"
    "     4.104000000000E+05 1.601874828340E-07 1.215330910860E+00-5.215406417850E-08\n"
    "     9.903313160970E-01 2.230000000000E+02-2.319574603410E+00-7.509598519210E-09\n"
    "     4.935919886590E-10 1.000000000000E+00 2.381000000000E+03 0.000000000000E+00\n"
    "     2.000000000000E+00 0.000000000000E+00 2.328306436540E-09 9.700000000000E+01\n"
    "     4.087560000000E+05 4.000000000000E+00\n";

const char* const kObs =
    "     3.04           OBSERVATION DATA    M: Mixed            RINEX VERSION / TYPE\n"
    "G    2 C1C S1C                                              SYS / # / OBS TYPES\n"
    "                                                            END OF HEADER\n"
    "> 2025 08 28 17 30 39.7480000  0  1\n"
    "G10  20576396.770          51.000\n"
    "> 2025 08 28 17 30 39.9980000  0  1\n"
    "G10  2057x346.113          51.000\n"
    "> 2025 08 28 17 30 40.2480000  0  1\n"
    "G10  20576295.524          51.000\n";

std::string write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(Rinex2Log, ConvertsAndReportsBadLinesByFileAndLine) {
  const std::string dir = test::freshDirectory("rinex2log");
  const std::string nav = write(dir, "t.nav", kNav), obs = write(dir, "t.obs", kObs);
  const auto r = test::run(CANYON_RINEX2LOG_EXE, {"--obs", obs, "--nav", nav, "-o", dir + "/t.log"}, dir + "/run");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find(obs + ":7: error: satellite G10 C1C"), std::string::npos) << r.err;
  const std::string log = test::readFile(dir + "/t.log");
  EXPECT_EQ(log.rfind("canyon-log 1\n", 0), 0u) << log;
  std::size_t sats = 0;
  for (std::size_t at = log.find("\nSAT G10 "); at != std::string::npos; at = log.find("\nSAT G10 ", at + 1)) ++sats;
  EXPECT_EQ(sats, 2u) << log;  // the epoch whose only pseudorange is bad has nothing to write
}

TEST(Rinex2Log, UnreadableNavigationAndBadCommandLinesExitWithTheirStatus) {
  const std::string dir = test::freshDirectory("rinex2log_bad");
  std::string v2 = kNav;
  v2.replace(5, 4, "2.11");
  const std::string nav = write(dir, "v2.nav", v2), obs = write(dir, "t.obs", kObs);
  const auto r = test::run(CANYON_RINEX2LOG_EXE, {"--obs", obs, "--nav", nav, "-o", dir + "/t.log"}, dir + "/run");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(nav + ":1: error: RINEX version 2.11 is not supported"), std::string::npos) << r.err;
  const auto missing = test::run(CANYON_RINEX2LOG_EXE, {"--obs", obs}, dir + "/missing");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("--nav"), std::string::npos) << missing.err;
}
#else
TEST(Rinex2Log, ConvertsAndReportsBadLinesByFileAndLine) { GTEST_SKIP() << "canyon-rinex2log is not built"; }
#endif

}  // namespace
}  // namespace canyon
