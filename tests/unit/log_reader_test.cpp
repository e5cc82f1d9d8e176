// LogReader: every case of the bad-input corpus is reported where and why, the good records
// around it survive, arbitrary bytes never crash it, and it streams.
#include "solver/log/log_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <streambuf>

#include "solver/log/log_writer.h"
#include "solver/log/record_checks.h"

namespace canyon {
namespace {

namespace fs = std::filesystem;

const fs::path kCorpus = fs::path(CANYON_TEST_DATA_DIR) / "bad_logs";

// The expectations a corpus file states in its leading comments.
struct CorpusCase {
  std::string expect;    // substring of the reason
  int line = -1;         // line the issue names
  int records = -1;      // valid records the reader must still return
  int satellites = -1;   // satellites in the epochs it returns (-1: not stated)
  IssueSeverity severity = IssueSeverity::Error;
};

CorpusCase readExpectations(const fs::path& path) {
  CorpusCase c;
  std::ifstream in(path);
  std::string line;
  auto value = [&](std::string_view key) -> std::optional<std::string> {
    if (line.rfind(key, 0) != 0) return std::nullopt;
    return line.substr(key.size());
  };
  while (std::getline(in, line) && line.rfind("#", 0) == 0) {
    if (auto v = value("# expect: ")) c.expect = *v;
    if (auto v = value("# line: ")) c.line = std::stoi(*v);
    if (auto v = value("# records: ")) c.records = std::stoi(*v);
    if (auto v = value("# satellites: ")) c.satellites = std::stoi(*v);
    if (auto v = value("# severity: ")) {
      c.severity = *v == "warning" ? IssueSeverity::Warning : IssueSeverity::Error;
    }
  }
  return c;
}

std::vector<fs::path> corpusFiles() {
  std::vector<fs::path> files;
  if (!fs::is_directory(kCorpus)) return files;
  for (const auto& entry : fs::directory_iterator(kCorpus)) {
    if (entry.path().extension() == ".log") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// What must hold for anything the reader returns, whatever it was fed.
void expectSaneOutput(const Log& log, int lines_in_input) {
  std::array<std::optional<GpsNanos>, kNumRecordKinds> latest;
  for (const LogRecord& r : log.records) {
    const auto problem = recordProblem(r);
    EXPECT_FALSE(problem.has_value()) << *problem;
    auto& last = latest[static_cast<int>(recordKind(r))];
    if (last) {
      EXPECT_GT(recordTime(r), *last);
    }
    last = recordTime(r);
  }
  for (const LogIssue& i : log.issues) {
    EXPECT_GE(i.line, 0);
    EXPECT_LE(i.line, lines_in_input);
    EXPECT_FALSE(i.reason.empty());
  }
}

Log readText(const std::string& text, const std::string& name = "test.log") {
  std::istringstream in(text);
  return readLog(in, name);
}

int countLines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n')) +
         (!text.empty() && text.back() != '\n');
}

std::string validLog() {
  std::ostringstream out;
  LogWriter w(out);
  w.comment("a small valid log");
  for (int k = 0; k < 6; ++k) {
    const GpsNanos t = 1'000'000'000 + k * 100'000'000LL;
    ImuSample imu;
    imu.time = t;
    imu.specific_force = Vec3(0.1 * k, -0.2, 9.81);
    imu.angular_rate = Vec3(0.001, 0.002 * k, -0.003);
    if (k % 2) imu.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * k, Vec3::UnitZ()));
    w.write(imu);
    PseudorangeEpoch e;
    e.time = t;
    for (int s = 0; s < 5; ++s) {
      SatelliteObservation o;
      o.system = kAllSystems[s % kNumSystems];
      o.prn = 3 + s;
      o.pseudorange = 2.1e7 + 1234.5678 * s;
      o.sat_position = Vec3(-1.2e7, 1.5e7 + s, 1.8e7);
      o.sat_velocity = Vec3(100.5, -2000.25, 1500);
      o.satellite_clock = 12.5;
      o.iono = 3.25;
      o.tropo = 2.375;
      o.elevation = 0.1 * (s + 1);
      o.azimuth = 0.7 * s;
      o.cn0 = 30 + s;
      o.doppler = -1234.5;
      e.observations.push_back(o);
    }
    w.write(e);
    PositionFix fix;
    fix.time = t;
    fix.position = Vec3(-2418000.5, 5386000.25, 2405000.75 + k);
    fix.hdop = 1.2;
    fix.num_satellites = 8;
    if (k % 2 == 0) fix.covariance = Mat3::Identity() * (4.0 + k);
    w.write(fix);
    GroundTruth truth;
    truth.time = t;
    truth.position = fix.position;
    truth.velocity = Vec3(1.5, -0.5, 0.25);
    truth.fixed = k != 3;
    w.write(truth);
    OdometrySample odometry;
    odometry.time = t;
    odometry.speed = 8.5 + 0.25 * k;
    odometry.yaw_rate = -0.0125 * k;
    odometry.speed_variance = 0.0025;
    odometry.yaw_rate_variance = 3e-6;
    if (k % 2) odometry.body_velocity = Vec3(odometry.speed, 0.125, -0.0625);
    w.write(odometry);
  }
  return out.str();
}

TEST(LogReaderCorpus, HoldsAtLeastFifteenCasesEachWithItsExpectations) {
  const auto files = corpusFiles();
  EXPECT_GE(files.size(), 15u) << "corpus folder: " << kCorpus;
  for (const fs::path& f : files) {
    const CorpusCase c = readExpectations(f);
    EXPECT_FALSE(c.expect.empty()) << f << " lacks '# expect: '";
    EXPECT_GT(c.line, 0) << f << " lacks '# line: '";
    EXPECT_GE(c.records, 0) << f << " lacks '# records: '";
  }
}

TEST(LogReaderCorpus, EveryCaseIsReportedAtItsLineWithItsReasonAndKeepsTheGoodRecords) {
  for (const fs::path& f : corpusFiles()) {
    SCOPED_TRACE(f.filename().string());
    const CorpusCase c = readExpectations(f);
    const Log log = readLogFile(f.string());
    const auto match = std::find_if(log.issues.begin(), log.issues.end(), [&](const LogIssue& i) {
      return i.line == c.line && i.severity == c.severity &&
             i.reason.find(c.expect) != std::string::npos;
    });
    std::string found;
    for (const LogIssue& i : log.issues) found += describe(i) + "\n";
    EXPECT_NE(match, log.issues.end()) << "expected at line " << c.line << ": " << c.expect
                                       << "\nfound:\n" << found;
    if (match != log.issues.end()) {
      EXPECT_EQ(match->source, f.string());
    }
    EXPECT_EQ(static_cast<int>(log.records.size()), c.records) << found;
    if (c.satellites >= 0) {
      int satellites = 0;
      for (const LogRecord& r : log.records) {
        if (auto* e = std::get_if<PseudorangeEpoch>(&r)) satellites += e->observations.size();
      }
      EXPECT_EQ(satellites, c.satellites) << found;
    }
    std::ifstream in(f);
    std::stringstream text;
    text << in.rdbuf();
    expectSaneOutput(log, countLines(text.str()));
  }
}

TEST(LogReader, ReadsAValidLogWithoutIssues) {
  const Log log = readText(validLog());
  for (const LogIssue& i : log.issues) ADD_FAILURE() << describe(i);
  EXPECT_EQ(log.records.size(), 30u);
  ASSERT_TRUE(std::holds_alternative<PseudorangeEpoch>(log.records[1]));
  EXPECT_EQ(std::get<PseudorangeEpoch>(log.records[1]).observations.size(), 5u);
}

TEST(LogReader, AcceptsCrLfLineEndingsTrailingCommentsAndBlankLines) {
  const std::string text =
      "# recorded by hand\r\n\r\ncanyon-log 1\r\n"
      "   \t\r\n"
      "IMU 5 0 0 9.8 0 0 0   # at rest\r\n"
      "TRUTH 5 1 2 3 +0.5 0 0 1\r\n";
  const Log log = readText(text);
  for (const LogIssue& i : log.issues) ADD_FAILURE() << describe(i);
  ASSERT_EQ(log.records.size(), 2u);
  EXPECT_EQ(std::get<GroundTruth>(log.records[1]).velocity.x(), 0.5);
}

TEST(LogReader, ConvertsAnglesFromDegreesInTheFileToRadiansInMemory) {
  const Log log = readText(
      "canyon-log 1\nGNSS 7 1\nSAT R07 2e7 1 2 3 0 0 0 0 0 0 30 -90 45.5 0\n");
  ASSERT_EQ(log.records.size(), 1u);
  const SatelliteObservation& o = std::get<PseudorangeEpoch>(log.records[0]).observations[0];
  EXPECT_EQ(o.system, GnssSystem::GLONASS);
  EXPECT_EQ(o.prn, 7);
  EXPECT_NEAR(o.elevation, M_PI / 6, 1e-15);
  EXPECT_NEAR(o.azimuth, -M_PI / 2, 1e-15);
  EXPECT_EQ(o.cn0, 45.5);
}

TEST(LogReader, BadGnssHeaderSkipsItsSatLinesWithOneIssue) {
  const Log log = readText(
      "canyon-log 1\nGNSS 7 1\nSAT G01 2e7 1 2 3 0 0 0 0 0 0 30 0 40 0\n"
      "GNSS 5 2\nSAT G01 2e7 1 2 3 0 0 0 0 0 0 30 0 40 0\nSAT G02 2e7 1 2 3 0 0 0 0 0 0 30 0 40 0\n"
      "IMU 1 0 0 9.8 0 0 0\n");
  ASSERT_EQ(log.records.size(), 2u);
  std::vector<LogIssue> errors;
  std::copy_if(log.issues.begin(), log.issues.end(), std::back_inserter(errors),
               [](const LogIssue& i) { return i.severity == IssueSeverity::Error; });
  ASSERT_EQ(errors.size(), 1u);  // the one-satellite epoch at line 2 is only a warning
  EXPECT_NE(errors[0].reason.find("time going backwards"), std::string::npos);
  EXPECT_EQ(errors[0].line, 4);
}

TEST(LogReader, RejectsOverlongLinesAndReadsOn) {
  const std::string long_comment = "# " + std::string(kDefaultMaxLineBytes - 2, 'x');  // at the cap
  const std::string text = "canyon-log 1\nIMU 1 0 0 9.8 0 0 0\n" + long_comment + "\n" +
                           "IMU 2 " + std::string(3 * kDefaultMaxLineBytes, '7') + "\n" +
                           "IMU 3 0 0 9.8 0 0 0\n";
  const Log log = readText(text);
  ASSERT_EQ(log.issues.size(), 1u);
  EXPECT_EQ(log.issues[0].line, 4);
  EXPECT_NE(log.issues[0].reason.find("longer than 65536 bytes"), std::string::npos);
  ASSERT_EQ(log.records.size(), 2u);
  EXPECT_EQ(recordTime(log.records[1]), 3);
}

TEST(LogReader, ReportsAnEmptyInputAsMissingHeader) {
  const Log log = readText("# only a comment\n");
  ASSERT_EQ(log.issues.size(), 1u);
  EXPECT_NE(log.issues[0].reason.find("missing header"), std::string::npos);
  EXPECT_TRUE(log.records.empty());
}

TEST(LogReader, UnreadableFileGivesOneErrorAndNoRecords) {
  for (const std::string& path : {std::string("/nonexistent/canyon/none.log"), kCorpus.string()}) {
    const Log log = readLogFile(path);
    EXPECT_TRUE(log.records.empty());
    ASSERT_EQ(log.issues.size(), 1u) << path;
    EXPECT_EQ(log.issues[0].severity, IssueSeverity::Error);
    EXPECT_EQ(log.issues[0].source, path);
    EXPECT_NE(log.issues[0].reason.find("cannot read log"), std::string::npos);
  }
}

TEST(LogReader, StopsStoringIssuesAtTheCapButKeepsCounting) {
  std::string text = "canyon-log 1\n";
  for (int i = 0; i < 20; ++i) text += "BOGUS\n";
  text += "IMU 1 0 0 9.8 0 0 0\n";
  std::istringstream in(text);
  LogReaderOptions options;
  options.max_issues = 5;
  LogReader reader(in, "capped", options);
  int records = 0;
  while (reader.next()) ++records;
  EXPECT_EQ(records, 1);
  ASSERT_EQ(reader.issues().size(), 6u);
  EXPECT_EQ(reader.issues().back().severity, IssueSeverity::Warning);
  EXPECT_EQ(reader.unrecordedIssueCount(), 15u);
}

TEST(LogIssue, DescribesWhereAndHowBad) {
  EXPECT_EQ(describe({"a.log", 12, IssueSeverity::Error, "bad"}), "a.log:12: error: bad");
  EXPECT_EQ(describe({"a.log", 3, IssueSeverity::Warning, "few"}), "a.log:3: warning: few");
  EXPECT_EQ(describe({"a.log", 0, IssueSeverity::Error, "gone"}), "a.log: error: gone");
}

// Produces a long valid log one line per underflow and counts the lines handed out, so a test
// can see how far ahead of the records the reader has read.
class GeneratedLog : public std::streambuf {
 public:
  explicit GeneratedLog(int records) : records_(records) {}
  int linesProduced() const { return lines_; }

 protected:
  int_type underflow() override {
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    if (!nextLine()) return traits_type::eof();
    setg(line_.data(), line_.data(), line_.data() + line_.size());
    return traits_type::to_int_type(*gptr());
  }

 private:
  bool nextLine() {
    if (lines_ == 0) {
      line_ = "canyon-log 1\n";
    } else if (pending_sats_ > 0) {
      line_ = "SAT G" + std::to_string(10 - pending_sats_) +
              " 21000000.5 -1.2e7 1.5e7 1.8e7 100 -2000 1500 12.5 3.2 2.4 45 120 42 -1234\n";
      --pending_sats_;
    } else if (made_ < records_) {
      const long long t = 1'000'000'000LL + made_ * 10'000'000LL;
      switch (made_ % 10) {
        case 0:
          line_ = "GNSS " + std::to_string(t) + " 8\n";
          pending_sats_ = 8;
          break;
        case 5: line_ = "FIX " + std::to_string(t) + " -2418000 5386000 2405000 1.1 8\n"; break;
        case 7: line_ = "TRUTH " + std::to_string(t) + " -2418000 5386000 2405000 1 0 0 1\n"; break;
        default: line_ = "IMU " + std::to_string(t) + " 0.1 -0.2 9.81 0.001 0.002 -0.003\n";
      }
      ++made_;
    } else {
      return false;
    }
    ++lines_;
    return true;
  }

  int records_;
  int made_ = 0;
  int pending_sats_ = 0;
  int lines_ = 0;
  std::string line_;
};

TEST(LogReader, StreamsAHundredThousandLineLogWithoutReadingAhead) {
  constexpr int kRecords = 56000;  // every tenth is an epoch of 8 SAT lines: 100801 lines in all
  GeneratedLog source(kRecords);
  std::istream in(&source);
  LogReader reader(in, "generated");
  int records = 0, epochs = 0;
  int max_lines_ahead = 0;
  while (auto r = reader.next()) {
    ++records;
    epochs += std::holds_alternative<PseudorangeEpoch>(*r);
    // The reader has consumed exactly the lines of the records returned so far.
    max_lines_ahead = std::max(max_lines_ahead, source.linesProduced() - reader.lineNumber());
  }
  EXPECT_EQ(records, kRecords);
  EXPECT_EQ(epochs, kRecords / 10);
  EXPECT_EQ(source.linesProduced(), 1 + kRecords + 8 * (kRecords / 10));
  EXPECT_GE(source.linesProduced(), 100000);
  EXPECT_EQ(reader.lineNumber(), source.linesProduced());
  EXPECT_EQ(max_lines_ahead, 0);
  EXPECT_TRUE(reader.issues().empty());
}

TEST(LogReaderRobustness, SurvivesRandomBytes) {
  std::mt19937_64 rng(1234);
  std::uniform_int_distribution<int> byte(0, 255), length(0, 3000);
  for (int i = 0; i < 300; ++i) {
    std::string text(static_cast<std::size_t>(length(rng)), '\0');
    for (char& c : text) c = static_cast<char>(byte(rng));
    if (i % 2) text = "canyon-log 1\n" + text;  // get past the header half of the time
    expectSaneOutput(readText(text), countLines(text));
  }
}

TEST(LogReaderRobustness, SurvivesLinesOfShuffledValidTokens) {
  // Random bytes rarely form a tag; these lines reach the record parsers with bad fields.
  const std::vector<std::string> tokens = {
      "IMU", "GNSS", "SAT", "FIX", "TRUTH", "canyon-log", "1", "0", "-1", "4", "1e9", "nan",
      "inf", "-0", "1e999", "G05", "R64", "X01", "C", "90", "91", "-3.5", "1000000000", "#", "+",
      "9223372036854775808", "0x10", "", "\xff\xfe", "2405000.75"};
  std::mt19937_64 rng(99);
  std::uniform_int_distribution<std::size_t> pick(0, tokens.size() - 1);
  std::uniform_int_distribution<int> fields(0, 18), lines(1, 60);
  for (int i = 0; i < 300; ++i) {
    std::string text = "canyon-log 1\n";
    const int n = lines(rng);
    for (int l = 0; l < n; ++l) {
      const int count = fields(rng);
      for (int f = 0; f < count; ++f) text += tokens[pick(rng)] + " ";
      text += "\n";
    }
    expectSaneOutput(readText(text), countLines(text));
  }
}

TEST(LogReaderRobustness, TruncationsOfAValidLogKeepTheRecordsBeforeTheCut) {
  const std::string full = validLog();
  const Log whole = readText(full);
  ASSERT_TRUE(whole.issues.empty());
  for (std::size_t cut = 0; cut <= full.size(); cut += 3) {
    const std::string text = full.substr(0, cut);
    const Log part = readText(text);
    expectSaneOutput(part, countLines(text));
    ASSERT_LE(part.records.size(), whole.records.size());
    // A line cut inside a number can still be a valid (shorter) number: only the last differs.
    for (std::size_t k = 0; k + 1 < part.records.size(); ++k) {
      ASSERT_EQ(recordTime(part.records[k]), recordTime(whole.records[k])) << "cut " << cut;
      ASSERT_EQ(part.records[k].index(), whole.records[k].index()) << "cut " << cut;
    }
  }
}

TEST(LogReaderRobustness, SurvivesRandomByteChangesInAValidLog) {
  const std::string full = validLog();
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<std::size_t> where(0, full.size() - 1);
  std::uniform_int_distribution<int> byte(0, 255), changes(1, 20);
  for (int i = 0; i < 300; ++i) {
    std::string text = full;
    const int n = changes(rng);
    for (int c = 0; c < n; ++c) text[where(rng)] = static_cast<char>(byte(rng));
    expectSaneOutput(readText(text), countLines(text));
  }
}

}  // namespace
}  // namespace canyon
