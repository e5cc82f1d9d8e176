// The simulator's log: deterministic from the seed, time ordered, and readable by the log reader.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "clients/sim/simulator.h"
#include "solver/log/log_reader.h"

namespace canyon {
namespace {

ScenarioOptions shortRun(std::uint64_t seed) {
  ScenarioOptions o;
  o.seed = seed;
  o.drive.duration_s = 40;
  return o;
}

std::string logText(const SimulatedLog& log) {
  std::ostringstream out;
  writeLog(log, out);
  return out.str();
}

TEST(SimLog, SameSeedGivesByteIdenticalLog) {
  const std::string a = logText(simulate(shortRun(7)));
  const std::string b = logText(simulate(shortRun(7)));
  EXPECT_GT(a.size(), 100000u);
  EXPECT_EQ(a, b);
}

TEST(SimLog, DifferentSeedGivesDifferentRecords) {
  const SimulatedLog a = simulate(shortRun(7));
  const SimulatedLog b = simulate(shortRun(8));
  EXPECT_NE(logText(a), logText(b));
  // Not only the comment: the first GNSS epoch differs.
  auto firstEpoch = [](const SimulatedLog& log) {
    for (const LogRecord& r : log.records) {
      if (const auto* e = std::get_if<PseudorangeEpoch>(&r)) return e->observations.front().pseudorange;
    }
    return 0.0;
  };
  EXPECT_NE(firstEpoch(a), firstEpoch(b));
}

TEST(SimLog, SwitchingTheImuOffLeavesTheGnssDataUnchanged) {
  ScenarioOptions with = shortRun(3), without = shortRun(3);
  without.imu.enabled = false;
  const SimulatedLog a = simulate(with), b = simulate(without);
  std::vector<double> pa, pb;
  for (const LogRecord& r : a.records) {
    if (const auto* e = std::get_if<PseudorangeEpoch>(&r)) for (const auto& o : e->observations) pa.push_back(o.pseudorange);
  }
  for (const LogRecord& r : b.records) {
    if (const auto* e = std::get_if<PseudorangeEpoch>(&r)) for (const auto& o : e->observations) pb.push_back(o.pseudorange);
  }
  EXPECT_FALSE(pa.empty());
  EXPECT_EQ(pa, pb);
  EXPECT_EQ(b.stats.imu_samples, 0);
  EXPECT_EQ(a.stats.imu_samples, 40 * 100 + 1);
}

TEST(SimLog, RecordsAreInTimeOrderWithImuFirstAtEqualTimes) {
  const SimulatedLog log = simulate(shortRun(5));
  ASSERT_FALSE(log.records.empty());
  int gnss = 0, truth = 0, imu = 0;
  for (std::size_t i = 1; i < log.records.size(); ++i) {
    const GpsNanos t0 = recordTime(log.records[i - 1]), t1 = recordTime(log.records[i]);
    ASSERT_LE(t0, t1) << "record " << i;
    if (t0 == t1) {
      EXPECT_LT(log.records[i - 1].index(), log.records[i].index()) << "record " << i;
    }
  }
  for (const LogRecord& r : log.records) {
    gnss += recordKind(r) == RecordKind::Gnss;
    truth += recordKind(r) == RecordKind::Truth;
    imu += recordKind(r) == RecordKind::Imu;
  }
  EXPECT_EQ(truth, 41);  // one TRUTH per epoch at 1 Hz over 40 s, both ends included
  EXPECT_EQ(gnss, 41 - log.stats.empty_epochs);
  EXPECT_EQ(imu, 4001);
  EXPECT_EQ(log.epoch_truth.size(), 41u);
}

TEST(SimLog, StartsAtTheConfiguredGpsTime) {
  ScenarioOptions o = shortRun(1);
  o.start_gps_week = 2100;
  o.start_time_of_week_s = 1234.5;
  const SimulatedLog log = simulate(o);
  const GpsNanos expected = 2100LL * 604800 * kNanosPerSecond + 1234500000000LL;
  EXPECT_EQ(recordTime(log.records.front()), expected);
}

TEST(SimLog, EveryWrittenRecordReadsBackWithoutErrors) {
  const SimulatedLog log = simulate(shortRun(11));
  std::istringstream in(logText(log));
  const Log back = readLog(in, "simulated.log");
  for (const LogIssue& issue : back.issues) {
    EXPECT_NE(issue.severity, IssueSeverity::Error) << describe(issue);
  }
  ASSERT_EQ(back.records.size(), log.records.size());
  for (std::size_t i = 0; i < back.records.size(); ++i) {
    ASSERT_EQ(recordTime(back.records[i]), recordTime(log.records[i]));
    ASSERT_EQ(back.records[i].index(), log.records[i].index());
  }
  // Numbers come back bit for bit.
  const auto& written = std::get<PseudorangeEpoch>(log.records[1]);
  const auto& read = std::get<PseudorangeEpoch>(back.records[1]);
  ASSERT_EQ(read.observations.size(), written.observations.size());
  EXPECT_EQ(read.observations[0].pseudorange, written.observations[0].pseudorange);
  EXPECT_EQ(read.observations[0].elevation, written.observations[0].elevation);
}

TEST(SimLog, SummaryCountsMatchTheRecords) {
  const SimulatedLog log = simulate(shortRun(2));
  int fixes = 0, observations = 0;
  for (const LogRecord& r : log.records) {
    fixes += recordKind(r) == RecordKind::Fix;
    if (const auto* e = std::get_if<PseudorangeEpoch>(&r)) observations += static_cast<int>(e->observations.size());
  }
  EXPECT_EQ(fixes, log.stats.fixes);
  EXPECT_EQ(log.stats.fixes + log.stats.failed_fixes + log.stats.implausible_fixes,
            log.stats.gnss_epochs - log.stats.empty_epochs);
  EXPECT_EQ(observations, log.stats.los + log.stats.multipath + log.stats.nlos);
  EXPECT_EQ(static_cast<std::size_t>(observations), log.observation_truth.size());
  EXPECT_NEAR(log.stats.mean_satellites, observations / 41.0, 1e-12);
  EXPECT_FALSE(describeStats(log.stats).empty());
}

}  // namespace
}  // namespace canyon
