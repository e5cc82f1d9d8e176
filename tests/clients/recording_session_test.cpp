// Opening a recording for canyon-record: an existing one is refused unless appended to or
// replaced; appending keeps every row, cuts a half-written last line and leaves no scratch files;
// row identities skip what the recording already holds. SQLite holds the same rows.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>

#include "child_process.h"
#include "clients/record/recording_session.h"
#include "clients/record/row_keys.h"
#include "clients/record/sqlite_recording.h"
#include "solver/evaluation/recording_reader.h"

namespace canyon {
namespace {

namespace fs = std::filesystem;

RecordedEstimate estimate(GpsNanos t, double x = 6.4e6) {
  RecordedEstimate e;
  e.vehicle_id = "car1";
  e.estimator = EstimatorKind::FgoTc;
  e.time = t;
  e.position = Vec3(x, 1.0, 2.0);
  e.window = Window::ofSeconds(10);
  return e;
}

RecordedStatus status(GpsNanos t) {
  RecordedStatus s;
  s.vehicle_id = "car1";
  s.time = t;
  s.estimator = EstimatorKind::FgoTc;
  s.window = Window::batch();
  s.received_imu = 10;
  return s;
}

void writeTwoRows(const std::string& dir) {
  OpenedRecording r = openRecording(dir, RecordingMode::New);
  r.writer->write(estimate(1));
  r.writer->write(estimate(2));
  r.writer->write(status(2));
  r.writer->close();
}

TEST(RecordingSession, NewModeRefusesADirectoryHoldingARecording) {
  const std::string dir = test::freshDirectory("session_new");
  writeTwoRows(dir);
  try {
    openRecording(dir, RecordingMode::New);
    FAIL() << "an existing recording was opened in New mode";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--append"), std::string::npos) << e.what();
  }
  EXPECT_EQ(readRecording(dir).estimates.size(), 2u);  // untouched
}

TEST(RecordingSession, ReplaceModeStartsOver) {
  const std::string dir = test::freshDirectory("session_replace");
  writeTwoRows(dir);
  openRecording(dir, RecordingMode::Replace).writer->close();
  EXPECT_TRUE(readRecording(dir).estimates.empty());
}

TEST(RecordingSession, AppendKeepsEveryRowAndContinuesAfterThem) {
  const std::string dir = test::freshDirectory("session_append");
  writeTwoRows(dir);
  OpenedRecording r = openRecording(dir, RecordingMode::Append);
  ASSERT_EQ(r.existing.estimates.size(), 2u);
  ASSERT_EQ(r.existing.status.size(), 1u);
  r.writer->write(estimate(3));
  r.writer->close();
  const Recording back = readRecording(dir);
  ASSERT_EQ(back.estimates.size(), 3u);
  EXPECT_EQ(back.estimates[0].time, 1);
  EXPECT_EQ(back.estimates[2].time, 3);
  EXPECT_EQ(back.status[0].window, Window::batch());
  EXPECT_FALSE(fs::exists(fs::path(dir) / ".canyon-record-append"));
}

TEST(RecordingSession, AppendCutsTheHalfWrittenLastLineOfAKilledRecorder) {
  const std::string dir = test::freshDirectory("session_cut");
  writeTwoRows(dir);
  {
    std::ofstream out(fs::path(dir) / "estimates.csv", std::ios::app);
    out << "car1,fgo-tc,realtime,3,6400000,1,";  // killed mid-row
  }
  OpenedRecording r = openRecording(dir, RecordingMode::Append);
  EXPECT_EQ(r.cut_partial_lines, 1u);
  EXPECT_EQ(r.existing.estimates.size(), 2u);
  r.writer->close();
  EXPECT_EQ(readRecording(dir).estimates.size(), 2u);
}

TEST(RecordingSession, AppendToAnEmptyDirectoryStartsARecording) {
  const std::string dir = test::freshDirectory("session_append_empty");
  OpenedRecording r = openRecording(dir, RecordingMode::Append);
  EXPECT_TRUE(r.existing.estimates.empty());
  r.writer->write(estimate(1));
  r.writer->close();
  EXPECT_EQ(readRecording(dir).estimates.size(), 1u);
}

TEST(RowKeys, AnEstimateIsNewOncePerVehicleEstimatorKindAndTime) {
  RowKeys keys;
  EXPECT_TRUE(keys.firstTime(estimate(1)));
  EXPECT_FALSE(keys.firstTime(estimate(1, 7.0)));  // same identity, other value
  RecordedEstimate final_row = estimate(1);
  final_row.kind = EstimateRowKind::Final;
  EXPECT_TRUE(keys.firstTime(final_row));
  RecordedEstimate other_vehicle = estimate(1);
  other_vehicle.vehicle_id = "car2";
  EXPECT_TRUE(keys.firstTime(other_vehicle));
  EXPECT_TRUE(keys.firstTime(status(1)));
  EXPECT_FALSE(keys.firstTime(status(1)));
  RecordedStatus more = status(1);
  more.received_imu = 11;  // a later snapshot at the same data time
  EXPECT_TRUE(keys.firstTime(more));
}

std::int64_t count(sqlite3* db, const char* sql) {
  sqlite3_stmt* st = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql, -1, &st, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  std::int64_t n = -1;
  if (sqlite3_step(st) == SQLITE_ROW) n = sqlite3_column_int64(st, 0);
  sqlite3_finalize(st);
  return n;
}

TEST(SqliteRecording, HoldsTheRowsWithNullForEmptyCellsAndIgnoresDuplicates) {
  const std::string path = test::freshDirectory("sqlite") + "/rec.sqlite";
  {
    SqliteRecording db(path, RecordingMode::New);
    EXPECT_TRUE(db.write(estimate(1)));
    EXPECT_TRUE(db.write(estimate(2)));
    EXPECT_FALSE(db.write(estimate(2)));
    RecordedResidual r{"car1", EstimatorKind::EkfLc, 2, std::nullopt, 1, 0.5, std::nullopt, std::nullopt};
    EXPECT_TRUE(db.write(r));
    EXPECT_TRUE(db.write(status(2)));
    db.close();
  }
  EXPECT_THROW(SqliteRecording(path, RecordingMode::New), std::runtime_error);
  {
    SqliteRecording db(path, RecordingMode::Append);
    EXPECT_FALSE(db.write(estimate(1)));
    EXPECT_TRUE(db.write(estimate(3)));
    db.close();
  }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM estimates"), 3);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM estimates WHERE vx IS NULL AND cov_xx IS NULL AND window_s = 10"), 3);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM residuals WHERE system = 'L' AND prn = 1 AND sigma_m IS NULL"), 1);
  EXPECT_EQ(count(db, "SELECT COUNT(*) FROM status WHERE window_s = -1 AND received_imu = 10"), 1);
  sqlite3_close(db);
}

}  // namespace
}  // namespace canyon
