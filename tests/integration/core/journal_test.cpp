// The server's input journal: every kind of entry reads back bit for bit after a reopen; a damaged
// row is refused naming it while the others are read; a transaction cut by a killed process is not
// in the journal; expired samples leave in bounded batches while control orders stay; and a
// session rebuilt from the journal of another continues exactly as the original does.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>

#include "server/journal.h"
#include "server/vehicle_session.h"
#include "support/simulated_drive.h"

namespace canyon {
namespace {

namespace fs = std::filesystem;

class JournalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / fmt::format("canyon_journal_test_{}_{}", ::getpid(),
                                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  JournalOptions options() const {
    JournalOptions o;
    o.path = (dir_ / "journal.db").string();
    return o;
  }
  fs::path dir_;
};

SequencedImu imuAt(GpsNanos t, std::uint64_t seq) {
  SequencedImu s;
  s.seq = seq;
  s.sample.time = t;
  s.sample.specific_force = Vec3(0.1 + 1e-17, -9.80665, 1.0 / 3.0);
  s.sample.angular_rate = Vec3(1e-9, -2e-5, 0.5);
  return s;
}

GnssEpoch pseudorangesAt(GpsNanos t, std::uint64_t seq) {
  PseudorangeEpoch e;
  e.time = t;
  for (int prn = 1; prn <= 3; ++prn) {
    SatelliteObservation o;
    o.system = prn == 3 ? GnssSystem::Galileo : GnssSystem::GPS;
    o.prn = prn;
    o.pseudorange = 2.2e7 + prn / 7.0;
    o.sat_position = Vec3(1.5e7 + prn, -2e7 / 3.0, 1e7 * prn);
    o.satellite_clock = 1e-4 * prn / 3.0;
    o.elevation = 0.3 * prn;
    o.cn0 = 40 + prn;
    e.observations.push_back(o);
  }
  return GnssEpoch{seq, e};
}

GnssEpoch fixAt(GpsNanos t, std::uint64_t seq) {
  PositionFix f;
  f.time = t;
  f.position = Vec3(-2418000.123456789, 5385000.987654321, 2405000.5 / 3.0);
  f.hdop = 1.7;
  return GnssEpoch{seq, f};
}

template <class T>
bool sameBits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

TEST_F(JournalTest, EveryKindOfEntryReadsBackBitForBitAfterAReopen) {
  const ControlOrder window{ControlCommand::SetWindow, EstimatorKind::FgoTc, Window::ofSeconds(7.25)};
  const ControlOrder batch{ControlCommand::SetWindow, std::nullopt, Window::batch()};
  const ControlOrder reset{ControlCommand::Reset, EstimatorKind::EkfLc, std::nullopt};
  const InputTally tally{{3, 1, 2}, {4, 0, 4}, {0, 0, 0}, {1ull << 40, 7, 1}};
  {
    Journal j(options());
    j.append("car 1", imuAt(1'000'000'001, 5));
    j.append("car 1", pseudorangesAt(1'010'000'000, 6));
    j.append("car 1", fixAt(1'010'000'000, 7));
    j.append("car 1", window);
    j.append("car 1", batch);
    j.append("car 1", reset);
    j.markPublished("car 1", tally);
    j.append("other", imuAt(5, 0));
    j.commit();
  }
  Journal j(options());
  EXPECT_EQ(j.vehicles(), (std::vector<std::string>{"car 1", "other"}));
  const JournalContents c = j.read("car 1");
  ASSERT_TRUE(c.issues.empty()) << c.issues.front();
  ASSERT_EQ(c.entries.size(), 7u);
  const auto& imu = std::get<SequencedImu>(c.entries[0]);
  EXPECT_EQ(imu.seq, 5u);
  EXPECT_EQ(imu.sample.time, 1'000'000'001);
  EXPECT_TRUE(sameBits(imu.sample.specific_force, imuAt(0, 0).sample.specific_force));
  EXPECT_TRUE(sameBits(imu.sample.angular_rate, imuAt(0, 0).sample.angular_rate));
  const auto& epoch = std::get<GnssEpoch>(c.entries[1]);
  EXPECT_EQ(epoch.seq, 6u);
  const auto& pr = std::get<PseudorangeEpoch>(epoch.data);
  const GnssEpoch reference = pseudorangesAt(0, 0);
  const auto& want = std::get<PseudorangeEpoch>(reference.data);
  ASSERT_EQ(pr.observations.size(), want.observations.size());
  for (std::size_t i = 0; i < pr.observations.size(); ++i) {
    EXPECT_EQ(pr.observations[i].system, want.observations[i].system);
    EXPECT_EQ(pr.observations[i].pseudorange, want.observations[i].pseudorange);
    EXPECT_TRUE(sameBits(pr.observations[i].sat_position, want.observations[i].sat_position));
    EXPECT_EQ(pr.observations[i].satellite_clock, want.observations[i].satellite_clock);
  }
  const auto& fix = std::get<PositionFix>(std::get<GnssEpoch>(c.entries[2]).data);
  const GnssEpoch reference_fix = fixAt(0, 0);
  EXPECT_TRUE(sameBits(fix.position, std::get<PositionFix>(reference_fix.data).position));
  const auto& w = std::get<ControlOrder>(c.entries[3]);
  EXPECT_EQ(w.command, ControlCommand::SetWindow);
  EXPECT_EQ(w.estimator, EstimatorKind::FgoTc);
  EXPECT_EQ(w.window, Window::ofSeconds(7.25));
  EXPECT_FALSE(std::get<ControlOrder>(c.entries[4]).estimator);
  EXPECT_EQ(std::get<ControlOrder>(c.entries[4]).window, Window::batch());
  EXPECT_EQ(std::get<ControlOrder>(c.entries[5]).command, ControlCommand::Reset);
  ASSERT_TRUE(std::holds_alternative<PublishedMark>(c.entries[6]));
  EXPECT_TRUE(std::get<PublishedMark>(c.entries[6]).tally == tally);
  EXPECT_EQ(j.read("other").entries.size(), 1u);
}

TEST_F(JournalTest, DamagedRowIsRefusedNamingItAndTheOthersAreRead) {
  {
    Journal j(options());
    for (int i = 0; i < 3; ++i) j.append("car", imuAt(1'000'000'000 + i, static_cast<std::uint64_t>(i)));
    j.commit();
  }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(options().path.c_str(), &db), SQLITE_OK);
  // One digit of the second sample's text changes, as a bad sector would change it.
  ASSERT_EQ(sqlite3_exec(db, "UPDATE journal SET body = replace(body, '1000000001', '1000000009') WHERE id = 2",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  Journal j(options());
  const JournalContents c = j.read("car");
  ASSERT_EQ(c.issues.size(), 1u);
  EXPECT_NE(c.issues[0].find("journal row 2"), std::string::npos) << c.issues[0];
  EXPECT_NE(c.issues[0].find("checksum"), std::string::npos) << c.issues[0];
  ASSERT_EQ(c.entries.size(), 2u);
  EXPECT_EQ(std::get<SequencedImu>(c.entries[1]).sample.time, 1'000'000'002);
}

TEST_F(JournalTest, TransactionCutByAKilledProcessIsNotInTheJournal) {
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    Journal j(options());
    j.append("car", imuAt(1, 0));
    j.commit();
    for (int i = 2; i < 500; ++i) j.append("car", imuAt(i, static_cast<std::uint64_t>(i)));  // never committed
    ::kill(::getpid(), SIGKILL);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  Journal j(options());
  const JournalContents c = j.read("car");
  EXPECT_TRUE(c.issues.empty());
  ASSERT_EQ(c.entries.size(), 1u) << "only the committed sample";
  EXPECT_EQ(std::get<SequencedImu>(c.entries[0]).sample.time, 1);
}

TEST_F(JournalTest, ExpiredSamplesLeaveInBoundedBatchesAndControlOrdersStay) {
  JournalOptions o = options();
  o.retention_s = 10;
  o.compact_batch = 5;
  Journal j(o);
  j.append("car", ControlOrder{ControlCommand::SetWindow, EstimatorKind::FgoTc, Window::ofSeconds(3.0)});
  for (int s = 0; s <= 30; ++s) j.append("car", fixAt(fromSeconds(1000.0 + s), static_cast<std::uint64_t>(s)));
  j.commit();
  EXPECT_EQ(j.rows("car"), 32 - 5) << "one commit deletes at most compact_batch rows";
  for (int i = 0; i < 10; ++i) {
    j.markPublished("car", InputTally{});
    j.commit();
  }
  const JournalContents c = j.read("car");
  ASSERT_FALSE(c.entries.empty());
  EXPECT_TRUE(std::holds_alternative<ControlOrder>(c.entries.front())) << "the window order is kept";
  GpsNanos oldest = std::numeric_limits<GpsNanos>::max();
  for (const JournalEntry& e : c.entries)
    if (const auto* g = std::get_if<GnssEpoch>(&e)) oldest = std::min(oldest, g->time());
  EXPECT_EQ(oldest, fromSeconds(1020.0)) << "samples older than the newest (1030 s) minus 10 s are gone";
}

TEST_F(JournalTest, BadControlEntriesAreRefusedWithTheReason) {
  const auto refusedFor = [](const std::string& body) {
    const OrRefusal<ControlOrder> order = controlFromJournal(body);
    EXPECT_FALSE(order.ok()) << body;
    return order.reason();
  };
  EXPECT_NE(refusedFor("set-window fgo-tc").find("COMMAND ESTIMATOR WINDOW"), std::string::npos);
  EXPECT_NE(refusedFor("explode all 1").find("unknown command 'explode'"), std::string::npos);
  EXPECT_NE(refusedFor("enable gtsam 1").find("unknown estimator 'gtsam'"), std::string::npos);
  EXPECT_NE(refusedFor("set-window all 1x").find("not a number"), std::string::npos);
  EXPECT_NE(refusedFor("set-window all -2").find("not seconds >= 0"), std::string::npos);
  EXPECT_FALSE(controlFromJournal("enable all 0")->window.has_value()) << "only set-window carries a window";
  EXPECT_THROW(journalBody(ControlOrder{ControlCommand::GetWindow, std::nullopt, std::nullopt}), std::invalid_argument);
}

TEST_F(JournalTest, BadCountersInAMarkAreRefusedWithTheReason) {
  const auto refusedFor = [](const std::string& body) {
    const OrRefusal<InputTally> tally = tallyFromBody(body);
    EXPECT_FALSE(tally.ok()) << body;
    return tally.reason();
  };
  const std::string good = "imu 3 1 2 epochs 0 0 0 fixes 0 0 0 odometry 0 0 0";
  ASSERT_TRUE(tallyFromBody(good).ok());
  EXPECT_EQ(tallyFromBody(good)->imu.unjournaled, 2u);
  EXPECT_NE(refusedFor("imu 3 1").find("are not 'imu R L U"), std::string::npos);
  EXPECT_NE(refusedFor("imu 3 1 4 epochs 0 0 0 fixes 0 0 0 odometry 0 0 0").find("U <= R"), std::string::npos)
      << "more never journaled than rejected";
  EXPECT_NE(refusedFor("imu -3 1 2 epochs 0 0 0 fixes 0 0 0 odometry 0 0 0").find("are not"), std::string::npos);
  EXPECT_NE(refusedFor(good + " 5").find("'5' after the last"), std::string::npos);
  EXPECT_FALSE(journalEntryFromRow(4, 0, "imu x", "row 9").ok()) << "a mark with bad counters is refused";
  EXPECT_FALSE(std::get<PublishedMark>(*journalEntryFromRow(4, 0, "", "row 9")).tally)
      << "a mark written before the counters were journaled has none";
}

// Feeds `records` [from, to) to `session` one step per GNSS epoch (flushing, so nothing waits).
std::vector<EpochOutcome> feed(VehicleSession& session, const std::vector<LogRecord>& records, std::size_t from,
                               std::size_t to) {
  std::vector<EpochOutcome> out;
  const auto now = WallClock::now();
  std::uint64_t seq = from;
  for (std::size_t i = from; i < to; ++i) {
    const LogRecord& r = records[i];
    if (const auto* imu = std::get_if<ImuSample>(&r)) {
      EXPECT_FALSE(session.addImu(SequencedImu{seq++, *imu}, now));
      continue;
    }
    if (const auto* e = std::get_if<PseudorangeEpoch>(&r)) EXPECT_FALSE(session.addEpoch(GnssEpoch{seq++, *e}, now));
    if (const auto* f = std::get_if<PositionFix>(&r)) EXPECT_FALSE(session.addEpoch(GnssEpoch{seq++, *f}, now));
    SessionStep step = session.step(now, true, true);
    for (EpochOutcome& o : step.epochs) out.push_back(std::move(o));
  }
  return out;
}

TEST_F(JournalTest, AnAdaptiveWindowOrderReadsBackWithAllItsOptions) {
  const AdaptiveWindowOptions a{4.5, 21.25, 0.1, 1.5, 3e-4};  // min, max, step, recent, false alarm
  const ControlOrder order{ControlCommand::SetWindow, EstimatorKind::FgoLc, std::nullopt, a};
  EXPECT_EQ(journalBody(order), "set-window fgo-lc adaptive/4.5/21.25/0.1/1.5/0.0003");
  {
    Journal j(options());
    j.append("car", order);
    j.append("car", ControlOrder{ControlCommand::SetWindow, EstimatorKind::FgoLc, Window::ofSeconds(7)});
    j.commit();
  }
  const JournalContents c = Journal(options()).read("car");
  ASSERT_TRUE(c.issues.empty()) << c.issues.front();
  ASSERT_EQ(c.entries.size(), 2u);
  const auto& back = std::get<ControlOrder>(c.entries[0]);
  EXPECT_EQ(back.command, ControlCommand::SetWindow);
  EXPECT_EQ(back.estimator, EstimatorKind::FgoLc);
  EXPECT_FALSE(back.window);
  ASSERT_TRUE(back.adaptive);
  EXPECT_EQ(back.adaptive->min_s, a.min_s);
  EXPECT_EQ(back.adaptive->max_s, a.max_s);
  EXPECT_EQ(back.adaptive->step_s, a.step_s);
  EXPECT_EQ(back.adaptive->recent_s, a.recent_s);
  EXPECT_EQ(back.adaptive->false_alarm, a.false_alarm);
  EXPECT_FALSE(std::get<ControlOrder>(c.entries[1]).adaptive) << "a fixed window after it stays fixed";
  EXPECT_EQ(std::get<ControlOrder>(c.entries[1]).window, Window::ofSeconds(7));
}

TEST_F(JournalTest, BadAdaptiveEntriesAreRefusedWithTheReason) {
  const auto refusedFor = [](const std::string& body) {
    const OrRefusal<ControlOrder> order = controlFromJournal(body);
    EXPECT_FALSE(order.ok()) << body;
    return order.reason();
  };
  EXPECT_NE(refusedFor("set-window all adaptive/5/30").find("adaptive/MIN/MAX/STEP/RECENT/FALSE_ALARM"),
            std::string::npos);
  EXPECT_NE(refusedFor("set-window all adaptive/5/x/5/2/0.001").find("'x' is not a number"), std::string::npos);
  EXPECT_NE(refusedFor("set-window all adaptive/30/5/5/2/0.001").find("max_s 5 must be"), std::string::npos);
  EXPECT_NE(refusedFor("set-window all adaptive/5/30/5/2/0.001/9").find("adaptive/MIN/MAX"), std::string::npos);
}

// Feeds the first half of the drive with `order` given at a quarter, rebuilds a session from the
// journal, and checks that both continue bit for bit alike.
void expectRebuiltContinuesLikeTheOriginal(const JournalOptions& journal_options, const ControlOrder& order,
                                           const std::function<void(const VehicleSession&)>& check_rebuilt) {
  std::vector<LogRecord> records;
  for (const LogRecord& r : test::streamedRecords(test::simulatedDrive()))
    if (!std::holds_alternative<GroundTruth>(r)) records.push_back(r);
  const std::size_t half = records.size() / 2;
  SessionOptions so;
  so.estimator.smoother.window = Window::ofSeconds(10);
  Journal journal(journal_options);
  VehicleSession original("car", so);
  original.journalTo(&journal);
  feed(original, records, 0, half / 2);
  ASSERT_TRUE(original.control(order).ok);
  feed(original, records, half / 2, half);
  journal.commit();

  VehicleSession rebuilt("car", so);
  const JournalContents contents = journal.read("car");
  ASSERT_TRUE(contents.issues.empty());
  for (const JournalEntry& e : contents.entries) rebuilt.replay(e);
  check_rebuilt(rebuilt);
  EXPECT_EQ(rebuilt.newestEpochTime(), original.newestEpochTime());

  // The IMU the original still held (after its newest epoch) was never processed, so never
  // journaled: the client sends it again (canyon-replay --resume starts after the newest epoch).
  std::size_t resume = 0;
  for (std::size_t i = 0; i < half; ++i)
    if (!std::holds_alternative<ImuSample>(records[i]) && recordTime(records[i]) <= rebuilt.newestEpochTime())
      resume = i + 1;
  ASSERT_LT(resume, half) << "the original held IMU after its newest epoch";
  const std::vector<EpochOutcome> a = feed(original, records, half, records.size());
  const std::vector<EpochOutcome> b = feed(rebuilt, records, resume, records.size());
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 50u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].estimators.size(), b[i].estimators.size());
    for (std::size_t k = 0; k < a[i].estimators.size(); ++k) {
      const VecX& x = a[i].estimators[k].result.newest.state;
      const VecX& y = b[i].estimators[k].result.newest.state;
      ASSERT_EQ(x.size(), y.size());
      ASSERT_EQ(std::memcmp(x.data(), y.data(), sizeof(double) * x.size()), 0)
          << estimatorName(a[i].estimators[k].kind) << " at epoch " << i << " after the rebuild";
    }
  }
}

TEST_F(JournalTest, SessionRebuiltFromTheJournalContinuesBitForBitLikeTheOriginal) {
  expectRebuiltContinuesLikeTheOriginal(
      options(), {ControlCommand::SetWindow, EstimatorKind::FgoTc, Window::ofSeconds(5.0)},
      [](const VehicleSession& rebuilt) {
        EXPECT_EQ(rebuilt.window(EstimatorKind::FgoTc), Window::ofSeconds(5.0)) << "the window order was journaled";
      });
}

TEST_F(JournalTest, SessionRebuiltWithAnAdaptiveWindowContinuesBitForBitLikeTheOriginal) {
  AdaptiveWindowOptions bounds;
  bounds.min_s = 4;
  bounds.max_s = 16;
  const ControlOrder order{ControlCommand::SetWindow, std::nullopt, std::nullopt, bounds};
  expectRebuiltContinuesLikeTheOriginal(options(), order, [](const VehicleSession& rebuilt) {
    const EstimatorState fgo = rebuilt.estimatorStates()[static_cast<std::size_t>(EstimatorKind::FgoTc)];
    ASSERT_TRUE(fgo.adaptive) << "the adaptive order was journaled";
    EXPECT_EQ(fgo.adaptive->max_s, 16);
  });
}

}  // namespace
}  // namespace canyon
