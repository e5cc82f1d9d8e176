// canyon-record against a fake server over DDS (loopback config, test domain): it records every
// estimate, final state, residual and status of its vehicle, stops after N epochs or on a
// signal with everything the readers held, continues a recording without duplicates, refuses to
// overwrite one, and a window set with canyon-ctl shows in the recorded estimates and status.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <map>
#include <optional>
#include <thread>

#include "child_process.h"
#include "fake_server.h"
#include "solver/evaluation/recording_reader.h"

namespace canyon {
namespace {

using namespace std::chrono_literals;
constexpr double kOrigin[3] = {-2418193.2, 5386020.1, 2405091.7};
constexpr std::int64_t kSecond = 1'000'000'000;
constexpr std::int64_t kT0 = 1'330'581'600 * kSecond;

class RecordTest : public ::testing::Test {
 protected:
  void SetUp() override {
    participant_ = std::make_unique<Participant>(test::clientTestDomain());
    vehicle_ = "rec-" + std::to_string(::getpid());
    server_ = std::make_unique<test::FakeServer>(*participant_, vehicle_);
    work_ = test::freshDirectory(::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  std::vector<std::string> recordArgs(std::vector<std::string> extra) {
    std::vector<std::string> args = {"-o", work_ + "/rec", "--vehicle", vehicle_, "--domain",
                                     std::to_string(test::clientTestDomain())};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }
  std::unique_ptr<test::ChildProcess> startRecorder(std::vector<std::string> extra, const std::string& log) {
    auto child = std::make_unique<test::ChildProcess>(CANYON_RECORD_EXE, recordArgs(extra), work_ + "/" + log);
    // Ready once it says its readers matched the server's writers (its signal handlers are in
    // place by then) and the writers matched its readers: a volatile reader misses what is
    // written before its own side matched, and a recorder killed earlier may still count as
    // matched on the writers' side until its lease expires, so neither side alone is enough.
    for (int i = 0; i < 400 && child->running() && child->err().find("canyon-record: matched") == std::string::npos; ++i)
      std::this_thread::sleep_for(50ms);
    EXPECT_NE(child->err().find("canyon-record: matched"), std::string::npos) << "canyon-record did not match: " << child->err();
    EXPECT_TRUE(server_->waitForRecorder(10s)) << "canyon-record did not subscribe: " << child->err();
    return child;
  }
  // The recording as it is on disk now; nullopt while a row is being written.
  std::optional<Recording> recordingOnDisk() const {
    try {
      return readRecording(work_ + "/rec");
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }
  void publishEpochs(int first, int last) {
    for (int k = first; k <= last; ++k) server_->publishEpoch(kT0 + k * kSecond, kOrigin, k > 1 ? kT0 + (k - 1) * kSecond : -1);
  }
  std::unique_ptr<Participant> participant_;
  std::string vehicle_;
  std::unique_ptr<test::FakeServer> server_;
  std::string work_;
};

std::map<EstimatorKind, int> countByEstimator(const std::vector<RecordedEstimate>& rows, EstimateRowKind kind) {
  std::map<EstimatorKind, int> n;
  for (const auto& r : rows)
    if (r.kind == kind) ++n[r.estimator];
  return n;
}

TEST_F(RecordTest, StopsByItselfAfterTheFgoTcEpochsWithEveryRowOfThem) {
  auto recorder = startRecorder({"--epochs", "3", "--linger", "1", "--sqlite", work_ + "/rec.sqlite"}, "record");
  server_->publishStatus(kT0);
  publishEpochs(1, 3);
  const auto status = recorder->wait(30s);
  ASSERT_TRUE(status.has_value()) << "canyon-record did not stop after 3 epochs: " << recorder->err();
  EXPECT_EQ(*status, 0) << recorder->err();
  EXPECT_NE(recorder->err().find("stopped (3 epochs)"), std::string::npos) << recorder->err();

  const Recording rec = readRecording(work_ + "/rec");
  const auto realtime = countByEstimator(rec.estimates, EstimateRowKind::RealTime);
  for (EstimatorKind k : kAllEstimators) EXPECT_EQ(realtime.count(k) ? realtime.at(k) : 0, 3) << estimatorName(k);
  EXPECT_EQ(countByEstimator(rec.estimates, EstimateRowKind::Final)[EstimatorKind::FgoTc], 2);
  EXPECT_EQ(rec.residuals.size(), 3u * (2 * 2 + 2 * 3));  // TC: 2 satellites, LC: 3 axes
  EXPECT_EQ(rec.status.size(), 4u);
  for (const auto& e : rec.estimates) {
    if (e.kind != EstimateRowKind::RealTime) continue;
    EXPECT_EQ(e.window, isFactorGraph(e.estimator) ? std::optional<Window>(Window::ofSeconds(30)) : std::nullopt);
    EXPECT_EQ(e.clock[0].has_value(), couplingOf(e.estimator) == Coupling::Tight);
    ASSERT_TRUE(e.position_covariance.has_value());
    EXPECT_EQ((*e.position_covariance)(1, 1), 4.0);
  }
  // The LC residual (1, 2, 3) m in ENU becomes ECEF rows of the same length.
  std::map<std::pair<int, GpsNanos>, double> squared;
  for (const auto& r : rec.residuals)
    if (!r.system) squared[{static_cast<int>(r.estimator), r.time}] += r.residual * r.residual;
  ASSERT_EQ(squared.size(), 6u);
  for (const auto& [key, s] : squared) EXPECT_NEAR(std::sqrt(s), std::sqrt(14.0), 1e-9);

  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((work_ + "/rec.sqlite").c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT (SELECT COUNT(*) FROM estimates), (SELECT COUNT(*) FROM residuals), "
                                   "(SELECT COUNT(*) FROM status)", -1, &st, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int64(st, 0), static_cast<std::int64_t>(rec.estimates.size()));
  EXPECT_EQ(sqlite3_column_int64(st, 1), static_cast<std::int64_t>(rec.residuals.size()));
  EXPECT_EQ(sqlite3_column_int64(st, 2), static_cast<std::int64_t>(rec.status.size()));
  sqlite3_finalize(st);
  sqlite3_close(db);
}

TEST_F(RecordTest, SigtermKeepsEverySampleTheReadersHeldAndOnlyTheChosenVehicle) {
  test::FakeServer other(*participant_, vehicle_ + "-b");
  auto recorder = startRecorder({}, "record");
  ASSERT_TRUE(other.waitForRecorder(10s));
  publishEpochs(1, 4);
  other.publishEpoch(kT0 + kSecond, kOrigin);
  ASSERT_TRUE(server_->waitForAcks(10s));  // every sample is in the recorder's readers
  ASSERT_TRUE(other.waitForAcks(10s));
  recorder->signal(SIGTERM);
  const auto status = recorder->wait(20s);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(*status, 0) << recorder->err();
  const Recording rec = readRecording(work_ + "/rec");
  EXPECT_EQ(countByEstimator(rec.estimates, EstimateRowKind::RealTime)[EstimatorKind::EkfLc], 4);
  EXPECT_EQ(rec.estimates.size(), 4u * 4 + 3);
  for (const auto& e : rec.estimates) EXPECT_EQ(e.vehicle_id, vehicle_);
}

TEST_F(RecordTest, RestartWithAppendContinuesWithoutDuplicatesAndWithoutItIsRefused) {
  auto first = startRecorder({}, "first");
  server_->publishStatus(kT0 + 2 * kSecond);
  publishEpochs(1, 2);
  ASSERT_TRUE(server_->waitForAcks(10s));
  first->signal(SIGINT);
  ASSERT_EQ(first->wait(20s).value_or(-1), 0) << first->err();
  first.reset();
  // Until the stopped recorder's readers are unmatched, they would count as the next one's
  // (up to its 10 s lease): the epochs below would go to them alone, acked, and be lost.
  ASSERT_TRUE(server_->waitForNoRecorder(30s));

  const auto refused = test::run(CANYON_RECORD_EXE, recordArgs({"--duration", "1"}), work_ + "/refused");
  EXPECT_EQ(refused.status, 1) << refused.err;
  EXPECT_NE(refused.err.find("already there"), std::string::npos) << refused.err;

  // The restarted recorder receives the last status again (TRANSIENT_LOCAL): it must not repeat it.
  auto second = startRecorder({"--append"}, "second");
  publishEpochs(2, 4);  // epoch 2 again, as a server that re-sends would
  // Up to 30 s: a reader of the recorders that went before may count as matched until its
  // participant's lease (10 s) expires, and a reliable writer waits for its acks too.
  ASSERT_TRUE(server_->waitForAcks(30s));
  second->signal(SIGTERM);
  ASSERT_EQ(second->wait(20s).value_or(-1), 0) << second->err();
  EXPECT_NE(second->err().find("duplicates skipped"), std::string::npos);

  const Recording rec = readRecording(work_ + "/rec");
  EXPECT_EQ(countByEstimator(rec.estimates, EstimateRowKind::RealTime)[EstimatorKind::FgoTc], 4);
  EXPECT_EQ(countByEstimator(rec.estimates, EstimateRowKind::Final)[EstimatorKind::FgoTc], 3);
  EXPECT_EQ(rec.status.size(), 4u);
  EXPECT_EQ(rec.residuals.size(), 4u * (2 * 2 + 2 * 3));
}

TEST_F(RecordTest, KilledRecorderLeavesAReadableRecordingOfWholeRows) {
  constexpr int kEpochs = 20;
  auto recorder = startRecorder({}, "record");
  publishEpochs(1, kEpochs);
  ASSERT_TRUE(server_->waitForAcks(10s));
  // Every row is flushed as it is written: wait (bounded) until all epochs are on disk.
  const std::string estimates_csv = work_ + "/rec/estimates.csv";
  auto allOnDisk = [&] {
    const std::optional<Recording> now = recordingOnDisk();
    if (!now) return false;
    auto n = countByEstimator(now->estimates, EstimateRowKind::RealTime);
    for (EstimatorKind k : kAllEstimators)
      if (n[k] < kEpochs) return false;
    return true;
  };
  for (int i = 0; i < 100 && !allOnDisk(); ++i) std::this_thread::sleep_for(100ms);
  const std::string before_kill = test::readFile(estimates_csv);
  recorder->signal(SIGKILL);
  ASSERT_TRUE(recorder->wait(10s).has_value());
  Recording rec;
  try {
    rec = readRecording(work_ + "/rec");
  } catch (const std::exception& e) {
    FAIL() << "the killed recorder left an unreadable recording: " << e.what();
  }
  // The rows flushed before the kill are all there, and they are the published epochs in order.
  EXPECT_EQ(test::readFile(estimates_csv).compare(0, before_kill.size(), before_kill), 0) << "rows changed by the kill";
  std::map<EstimatorKind, std::vector<GpsNanos>> times;
  for (const auto& e : rec.estimates)
    if (e.kind == EstimateRowKind::RealTime) times[e.estimator].push_back(e.time);
  for (EstimatorKind k : kAllEstimators) {
    std::vector<GpsNanos> published;
    for (int epoch = 1; epoch <= kEpochs; ++epoch) published.push_back(kT0 + epoch * kSecond);
    EXPECT_EQ(times[k], published) << estimatorName(k);
  }
  auto again = startRecorder({"--append"}, "again");
  again->signal(SIGTERM);
  EXPECT_EQ(again->wait(20s).value_or(-1), 0) << again->err();
  EXPECT_EQ(test::readFile(estimates_csv).compare(0, before_kill.size(), before_kill), 0)
      << "rows changed by the appending recorder";
}

TEST_F(RecordTest, FinalStatesOfAVehicleWhoseEstimatesItNeverSawCarryTheWindowOfItsStatus) {
  // A recorder restarted after a vehicle's last estimate receives only the final states the
  // server publishes at its stop; the vehicle's Status says which window they left.
  auto recorder = startRecorder({}, "record");
  server_->publishStatus(kT0);
  for (int i = 0; i < 100; ++i) {
    const std::optional<Recording> now = recordingOnDisk();
    if (now && !now->status.empty()) break;
    std::this_thread::sleep_for(50ms);
  }
  server_->publishFinalState(kT0, kOrigin);
  ASSERT_TRUE(server_->waitForAcks(10s));
  recorder->signal(SIGTERM);
  ASSERT_EQ(recorder->wait(20s).value_or(-1), 0) << recorder->err();
  const Recording rec = readRecording(work_ + "/rec");
  ASSERT_FALSE(rec.status.empty());
  ASSERT_EQ(rec.estimates.size(), 1u);
  EXPECT_EQ(rec.estimates[0].kind, EstimateRowKind::Final);
  EXPECT_EQ(rec.estimates[0].window, Window::ofSeconds(30.0));
}

TEST_F(RecordTest, WindowSetWithCtlShowsInTheNextStatusAndInTheEstimatesAfterIt) {
  auto recorder = startRecorder({}, "record");
  publishEpochs(1, 2);
  server_->publishStatus(kT0 + 2 * kSecond);
  const auto ctl = test::run(CANYON_CTL_EXE,
                             {"--domain", std::to_string(test::clientTestDomain()), "--timeout", "10", "--vehicle",
                              vehicle_, "--estimator", "fgo-tc", "set-window", "10", "--json"},
                             work_ + "/ctl");
  ASSERT_EQ(ctl.status, 0) << ctl.err;
  EXPECT_NE(ctl.out.find("\"window_s\":10,\"batch\":false"), std::string::npos) << ctl.out;
  server_->publishStatus(kT0 + 2 * kSecond + 1);
  publishEpochs(3, 4);
  ASSERT_TRUE(server_->waitForAcks(10s));
  recorder->signal(SIGTERM);
  ASSERT_EQ(recorder->wait(20s).value_or(-1), 0) << recorder->err();

  const Recording rec = readRecording(work_ + "/rec");
  int checked = 0;
  for (const auto& e : rec.estimates) {
    if (e.kind != EstimateRowKind::RealTime) continue;
    if (e.estimator == EstimatorKind::FgoTc) {
      EXPECT_EQ(e.window, Window::ofSeconds(e.time <= kT0 + 2 * kSecond ? 30.0 : 10.0)) << e.time;
      ++checked;
    }
    if (e.estimator == EstimatorKind::FgoLc) {
      EXPECT_EQ(e.window, Window::ofSeconds(30.0));
    }
  }
  EXPECT_EQ(checked, 4);
  std::vector<std::optional<Window>> fgo_tc_status;
  for (const auto& s : rec.status)
    if (s.estimator == EstimatorKind::FgoTc) fgo_tc_status.push_back(s.window);
  EXPECT_EQ(fgo_tc_status, (std::vector<std::optional<Window>>{Window::ofSeconds(30), Window::ofSeconds(10)}));
}

// The Status topic keeps one snapshot per writer; the recorder must still record every snapshot
// that reaches it, also two published back to back between two of its takes.
TEST_F(RecordTest, StatusSnapshotsPublishedBackToBackAreAllRecorded) {
  auto recorder = startRecorder({}, "record");
  // The writer may see the recorder's reader before that reader sees the writer; until both have,
  // a KEEP_LAST 1 writer delivers only its newest snapshot. One snapshot on disk says both have.
  server_->publishStatus(kT0 - kSecond);
  auto warmedUp = [&] {
    const std::optional<Recording> now = recordingOnDisk();
    return now && !now->status.empty();
  };
  for (int i = 0; i < 100 && !warmedUp(); ++i) std::this_thread::sleep_for(50ms);
  ASSERT_TRUE(warmedUp()) << "the first snapshot never reached the recording: " << recorder->err();
  constexpr int kSnapshots = 5;
  for (int k = 0; k < kSnapshots; ++k) server_->publishStatus(kT0 + k * kSecond);
  ASSERT_TRUE(server_->waitForAcks(10s));
  recorder->signal(SIGTERM);
  ASSERT_EQ(recorder->wait(20s).value_or(-1), 0) << recorder->err();
  const Recording rec = readRecording(work_ + "/rec");
  std::vector<GpsNanos> fgo_tc_times;
  for (const auto& s : rec.status)
    if (s.estimator == EstimatorKind::FgoTc) fgo_tc_times.push_back(s.time);
  std::vector<GpsNanos> expected{kT0 - kSecond};
  for (int k = 0; k < kSnapshots; ++k) expected.push_back(kT0 + k * kSecond);
  EXPECT_EQ(fgo_tc_times, expected);
}

TEST_F(RecordTest, UnwritableOutputExitsOneAndSaysWhere) {
  const auto r = test::run(CANYON_RECORD_EXE, {"-o", "/proc/canyon-cannot-write-here", "--duration", "1"},
                           work_ + "/unwritable");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("/proc/canyon-cannot-write-here"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace canyon
