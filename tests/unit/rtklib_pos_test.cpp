// RTKLIB .pos solution files as ground truth: layouts (calendar or week/tow time, GPST or UTC,
// geodetic or ECEF, with or without velocity), fixed marking, and every malformed line reported
// with file:line and its reason.
#include "clients/adapters/rtklib_pos.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "solver/geodesy.h"
#include "solver/gnss/gnss_ephemeris_time.h"
#include "shared_data.h"

namespace canyon {
namespace {

namespace fs = std::filesystem;

fs::path writeTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("canyon_rtklib_pos_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

const char* kHeader =
    "% program   : RTKLIB ver.demo5\n"
    "% (lat/lon/height=WGS84/ellipsoidal,Q=1:fix,2:float,3:sbas,4:dgps,5:single,6:ppp,ns=# of satellites)\n"
    "%  GPST            latitude(deg) longitude(deg) height(m) Q  ns  sdn(m) sde(m) sdu(m) sdne(m) sdeu(m) "
    "sdun(m) age(s) ratio vn(m/s) ve(m/s) vu(m/s) sdvn sdve sdvu sdvne sdveu sdvun\n";

std::string line(const std::string& time, int q, double vn = 0, double ve = 0) {
  return time + " 40.0966916 -105.1471665 1601.4350 " + std::to_string(q) +
         " 25 0.0099 0.0099 0.0100 0 0 0 0 0 " + std::to_string(vn) + " " + std::to_string(ve) +
         " 0.027 0.05 0.05 0.05 0 0 0\n";
}

TEST(RtklibPosTest, ReadsGpstCalendarLinesAndMarksQ1AsFixed) {
  const fs::path p = writeTemp("good.pos", std::string(kHeader) + line("2025/08/28 17:30:39.749", 1, 1.0, 0) +
                                              line("2025/08/28 17:30:39.999", 2));
  std::string why;
  const auto data = readRtklibPos(p.string(), {});
  why = data.reason();
  ASSERT_TRUE(data) << why;
  ASSERT_EQ(data->points.size(), 2u);
  EXPECT_TRUE(data->points[0].fixed);
  EXPECT_FALSE(data->points[1].fixed);
  EXPECT_EQ(data->summary.fixed, 1);
  EXPECT_EQ(data->summary.time_system, "GPST");
  EXPECT_TRUE(data->summary.has_velocity);
  // 2025-08-28 17:30:39.749 GPST is week 2381, 408639.749 s.
  EXPECT_EQ(data->points[0].time, gpsTimeFromWeekTow(2381, 408639.749));
  const Geodetic g = ecefToGeodetic(data->points[0].position);
  EXPECT_NEAR(g.latitude * 180 / M_PI, 40.0966916, 1e-10);
  EXPECT_NEAR(g.height, 1601.435, 1e-6);
  // 1 m/s north, as an ECEF vector.
  const Vec3 enu = enuToEcefRotation(data->points[0].position).transpose() * data->points[0].velocity;
  EXPECT_NEAR(enu.y(), 1.0, 1e-9);
  EXPECT_NEAR(enu.x(), 0.0, 1e-9);
  EXPECT_NEAR(enu.z(), 0.027, 1e-9);
  fs::remove(p);
}

TEST(RtklibPosTest, UtcTimesGetTheLeapSecondsAndWeekTowTimesAreRead) {
  const std::string utc_header = "%  UTC             latitude(deg) longitude(deg) height(m) Q ns\n";
  const fs::path p = writeTemp("utc.pos", utc_header + "2025/08/28 17:30:21.749 40.1 -105.1 1600 5 10\n");
  const auto data = readRtklibPos(p.string());
  ASSERT_TRUE(data);
  ASSERT_EQ(data->points.size(), 1u);
  EXPECT_EQ(data->points[0].time, gpsTimeFromWeekTow(2381, 408639.749));  // GPS = UTC + 18 s
  EXPECT_FALSE(data->summary.has_velocity);
  EXPECT_EQ(data->points[0].velocity, Vec3::Zero());
  const std::string ecef_header = "%  GPST          x-ecef(m)      y-ecef(m)      z-ecef(m)   Q  ns\n";
  const fs::path q = writeTemp("ecef.pos", ecef_header + "2381 408639.749 -1283000.5 -4717000.25 4085000.75 1 20\n");
  const auto ecef = readRtklibPos(q.string());
  ASSERT_TRUE(ecef);
  ASSERT_EQ(ecef->points.size(), 1u);
  EXPECT_EQ(ecef->points[0].time, gpsTimeFromWeekTow(2381, 408639.749));
  EXPECT_EQ(ecef->points[0].position, Vec3(-1283000.5, -4717000.25, 4085000.75));
  fs::remove(p);
  fs::remove(q);
}

TEST(RtklibPosTest, MalformedLinesAreSkippedWithFileLineAndReason) {
  const std::string text = std::string(kHeader) +                      // lines 1-3
                           line("2025/08/28 17:30:39.749", 1) +          // 4 good
                           "2025/08/28 17:30:39.999 40.0966916 -105.1471665\n" +  // 5 truncated
                           line("2025/08/28 17:30:40.249", 1).replace(24, 10, "4O.0966916") +  // 6 letter O
                           line("2025/02/30 17:30:40.499", 1) +          // 7 no such date
                           line("2025/08/28 17:30:39.000", 1) +          // 8 back in time
                           line("2025/08/28 17:30:40.749", 9) +          // 9 bad Q
                           line("2025/08/28 17:30:40.999", 2);           // 10 good
  const fs::path p = writeTemp("bad.pos", text);
  const auto data = readRtklibPos(p.string());
  ASSERT_TRUE(data);
  EXPECT_EQ(data->points.size(), 2u);
  EXPECT_EQ(data->summary.data_lines, 7);
  ASSERT_EQ(data->summary.problems.size(), 5u);
  const std::string f = p.string();
  auto expectProblem = [&](int i, int line_number, const std::string& reason) {
    EXPECT_EQ(data->summary.problems[i].rfind(f + ":" + std::to_string(line_number) + ": ", 0), 0u)
        << data->summary.problems[i];
    EXPECT_NE(data->summary.problems[i].find(reason), std::string::npos) << data->summary.problems[i];
  };
  expectProblem(0, 5, "fields, the header announces 24");
  expectProblem(1, 6, "'4O.0966916' is not a number");
  expectProblem(2, 7, "not a valid date");
  expectProblem(3, 8, "does not increase");
  expectProblem(4, 9, "Q '9'");
  fs::remove(p);
}

TEST(RtklibPosTest, FilesWithoutAUsableHeaderAreRefusedWithTheReason) {
  std::string why;
  why = readRtklibPos("/nonexistent/x.pos", {}).reason();
  EXPECT_FALSE(why.empty());
  EXPECT_NE(why.find("cannot open"), std::string::npos);
  const fs::path a = writeTemp("noheader.pos", "2025/08/28 17:30:39.749 40 -105 1600 1 20\n");
  why = readRtklibPos(a.string(), {}).reason();
  EXPECT_FALSE(why.empty());
  EXPECT_NE(why.find(":1: data before the column header"), std::string::npos) << why;
  const fs::path b = writeTemp("dms.pos", "%  GPST  latitude(d'\") longitude(d'\") height(m) Q ns\n");
  why = readRtklibPos(b.string(), {}).reason();
  EXPECT_FALSE(why.empty());
  EXPECT_NE(why.find("degrees-minutes-seconds"), std::string::npos) << why;
  const fs::path c = writeTemp("noq.pos", "%  GPST  latitude(deg) longitude(deg) height(m) ns\n");
  why = readRtklibPos(c.string(), {}).reason();
  EXPECT_FALSE(why.empty());
  EXPECT_NE(why.find("no Q"), std::string::npos) << why;
  for (const auto& p : {a, b, c}) fs::remove(p);
}

TEST(RtklibPosTest, WalkReferenceHas536PointsOf349Fixed) {
  const fs::path p = test::sharedData() / "rtklibexplorer_gnss_imu" / "walk_0827" / "gnss_1730_sf.pos";
  CANYON_NEEDS_DATA(fs::is_regular_file(p), "walk_0827 reference", p);
  std::string why;
  const auto data = readRtklibPos(p.string(), {});
  why = data.reason();
  ASSERT_TRUE(data) << why;
  EXPECT_EQ(data->summary.malformed_lines, 0);
  EXPECT_EQ(data->points.size(), 536u);  // SOURCES.md: Q=1 fix 349, Q=2 float 187
  EXPECT_EQ(data->summary.fixed, 349);
  EXPECT_EQ(data->points.front().time, gpsTimeFromWeekTow(2381, 408639.749));
}

}  // namespace
}  // namespace canyon
