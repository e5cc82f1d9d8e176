// The fault injector (solver/log/log_faults.h): each fault changes what it says inside its span
// and nothing outside it; ground truth is never touched; its text form is checked.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <stdexcept>

#include "clients/sim/simulator.h"
#include "solver/log/log_faults.h"

namespace canyon {
namespace {

constexpr double kStart = 10, kDuration = 12;

const std::vector<LogRecord>& clean() {
  static const std::vector<LogRecord> records = [] {
    ScenarioOptions o;
    o.drive.duration_s = 40;
    return simulate(o).records;
  }();
  return records;
}

GpsNanos first() { return recordTime(clean().front()); }
bool inSpan(GpsNanos t) { return t >= first() + fromSeconds(kStart) && t < first() + fromSeconds(kStart + kDuration); }

std::vector<LogRecord> faulted(FaultKind kind, double duration = kDuration) {
  return injectFaults(clean(), {LogFault{kind, kStart, duration}});
}

template <class T>
std::map<GpsNanos, T> byTime(const std::vector<LogRecord>& records) {
  std::map<GpsNanos, T> out;
  for (const LogRecord& r : records)
    if (const auto* x = std::get_if<T>(&r)) out.emplace(x->time, *x);
  return out;
}

TEST(LogFaults, FewSatellitesKeepsAtMostThreeAndDropsTheFixesWithoutSolution) {
  const auto epochs = byTime<PseudorangeEpoch>(faulted(FaultKind::FewSatellites));
  const auto fixes = byTime<PositionFix>(faulted(FaultKind::FewSatellites));
  const auto clean_epochs = byTime<PseudorangeEpoch>(clean());
  std::set<std::size_t> counts;
  for (const auto& [t, e] : clean_epochs) {
    const auto it = epochs.find(t);
    if (!inSpan(t)) {
      ASSERT_NE(it, epochs.end());
      EXPECT_EQ(it->second.observations.size(), e.observations.size());
      continue;
    }
    counts.insert(it == epochs.end() ? 0 : it->second.observations.size());
    if (it != epochs.end()) EXPECT_LE(it->second.observations.size(), 3u);
    EXPECT_EQ(fixes.count(t), 0u) << "a fix from fewer than 4 satellites";
  }
  EXPECT_EQ(counts, (std::set<std::size_t>{0, 1, 2, 3}));
}

TEST(LogFaults, ClockJumpMovesEveryPseudorangeButNotTheFixes) {
  const auto records = faulted(FaultKind::ClockJump, 0);  // to the end
  const auto epochs = byTime<PseudorangeEpoch>(records);
  const auto fixes = byTime<PositionFix>(records);
  const auto clean_fixes = byTime<PositionFix>(clean());
  for (const auto& [t, e] : byTime<PseudorangeEpoch>(clean())) {
    const bool after = t >= first() + fromSeconds(kStart);
    for (std::size_t i = 0; i < e.observations.size(); ++i)
      EXPECT_NEAR(epochs.at(t).observations[i].pseudorange - e.observations[i].pseudorange, after ? kClockJumpM : 0,
                  1e-6);
    if (clean_fixes.count(t)) EXPECT_LT((fixes.at(t).position - clean_fixes.at(t).position).norm(), 1e-3);
  }
}

TEST(LogFaults, SatelliteErrorIsOneSatelliteInTheSpan) {
  const auto records = faulted(FaultKind::SatelliteError);
  const auto epochs = byTime<PseudorangeEpoch>(records);
  std::set<std::pair<GnssSystem, int>> changed;
  int changed_epochs = 0;
  for (const auto& [t, e] : byTime<PseudorangeEpoch>(clean())) {
    int n = 0;
    for (std::size_t i = 0; i < e.observations.size(); ++i) {
      const double d = epochs.at(t).observations[i].pseudorange - e.observations[i].pseudorange;
      if (d == 0) continue;
      EXPECT_NEAR(d, kSatelliteErrorM, 1e-6);
      EXPECT_TRUE(inSpan(t));
      changed.insert({e.observations[i].system, e.observations[i].prn});
      ++n;
    }
    EXPECT_LE(n, 1);
    changed_epochs += n;
  }
  EXPECT_EQ(changed.size(), 1u);
  EXPECT_GT(changed_epochs, 6);
}

TEST(LogFaults, StuckImuAxisHoldsTheLastValueBeforeTheSpan) {
  const auto imu = byTime<ImuSample>(faulted(FaultKind::StuckImuAxis));
  const auto raw = byTime<ImuSample>(clean());
  std::optional<double> before;
  std::set<double> in_span_raw;
  for (const auto& [t, s] : raw) {
    const ImuSample& f = imu.at(t);
    EXPECT_EQ(f.angular_rate, s.angular_rate);
    EXPECT_EQ(f.specific_force.tail<2>(), s.specific_force.tail<2>());
    if (!inSpan(t)) {
      EXPECT_EQ(f.specific_force.x(), s.specific_force.x());
      if (t < first() + fromSeconds(kStart)) before = s.specific_force.x();
      continue;
    }
    ASSERT_TRUE(before);
    EXPECT_EQ(f.specific_force.x(), *before);
    in_span_raw.insert(s.specific_force.x());
  }
  EXPECT_GT(in_span_raw.size(), 100u) << "the clean axis was not constant";
}

TEST(LogFaults, GapRemovesEverySensorButNotTheTruth) {
  const auto records = faulted(FaultKind::Gap);
  std::size_t truth = 0, clean_truth = 0;
  for (const LogRecord& r : records) {
    if (recordKind(r) == RecordKind::Truth) ++truth;
    else EXPECT_FALSE(inSpan(recordTime(r)));
  }
  for (const LogRecord& r : clean()) clean_truth += recordKind(r) == RecordKind::Truth;
  EXPECT_EQ(truth, clean_truth);
  EXPECT_LT(records.size(), clean().size() - static_cast<std::size_t>(kDuration) * 100 * 9 / 10);
}

TEST(LogFaults, FutureStampsFollowTheirOriginalsOneDayLater) {
  const auto records = faulted(FaultKind::FutureStamps);
  const GpsNanos day = fromSeconds(kFutureStampS);
  std::map<RecordKind, int> copies;
  for (std::size_t i = 1; i < records.size(); ++i) {
    if (recordTime(records[i]) < first() + day) continue;
    const RecordKind k = recordKind(records[i]);
    ASSERT_EQ(recordKind(records[i - 1]), k);
    ASSERT_EQ(recordTime(records[i]), recordTime(records[i - 1]) + day);
    EXPECT_TRUE(inSpan(recordTime(records[i - 1])));
    ++copies[k];
  }
  EXPECT_EQ(records.size(), clean().size() + copies[RecordKind::Imu] + copies[RecordKind::Gnss] + copies[RecordKind::Fix]);
  EXPECT_EQ(copies[RecordKind::Gnss], static_cast<int>(kDuration));
  EXPECT_NEAR(copies[RecordKind::Imu], kDuration * 100 / 10, 1);
  EXPECT_EQ(copies.count(RecordKind::Truth), 0u);
}

TEST(LogFaults, TextFormIsKindStartDuration) {
  const LogFault f = parseFault("few-satellites:60:120");
  EXPECT_EQ(f.kind, FaultKind::FewSatellites);
  EXPECT_EQ(f.start_s, 60);
  EXPECT_EQ(f.duration_s, 120);
  EXPECT_EQ(parseFault("clock-jump:100:0").duration_s, 0);
  for (const char* bad : {"gap:10", "gap:10:0", "gap:-1:5", "gap:x:5", "nothing:1:2", "gap:1:2:3"})
    EXPECT_THROW(parseFault(bad), std::invalid_argument) << bad;
  try {
    parseFault("nothing:1:2");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stuck-imu-axis"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace canyon
