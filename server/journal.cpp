#include "server/journal.h"

#include <fmt/format.h>
#include <zlib.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "solver/log/log_format.h"
#include "solver/log/log_issue.h"
#include "solver/log/log_reader.h"
#include "solver/log/log_writer.h"
#include "solver/storage/sqlite_database.h"

namespace canyon {
namespace {

// Row kinds (a new kind takes the next number; a number is never reused).
enum RowKind : int { kImu = 0, kPseudoranges = 1, kFix = 2, kControl = 3, kPublished = 4, kOdometry = 5 };
constexpr int kJournalFormat = 1;

constexpr const char* kSchema = R"(
CREATE TABLE IF NOT EXISTS journal_format (version INTEGER NOT NULL);
CREATE TABLE IF NOT EXISTS journal (
  id INTEGER PRIMARY KEY, vehicle TEXT NOT NULL, kind INTEGER NOT NULL, time_ns INTEGER NOT NULL,
  seq INTEGER NOT NULL, body TEXT NOT NULL, crc INTEGER NOT NULL);
CREATE INDEX IF NOT EXISTS journal_by_vehicle ON journal (vehicle, id);
CREATE INDEX IF NOT EXISTS journal_by_time ON journal (vehicle, time_ns);
)";

std::int64_t crcOf(const std::string& body) {
  return static_cast<std::int64_t>(
      crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size())));
}

// The record lines a LogWriter writes for `record`, without the log's header line.
std::string recordText(const LogRecord& record) {
  std::ostringstream out;
  LogWriter writer(out);
  writer.write(record);
  std::string text = std::move(out).str();
  return text.substr(text.find('\n') + 1);
}

struct CommandName {
  ControlCommand command;
  const char* name;
};
constexpr CommandName kCommands[] = {{ControlCommand::SetWindow, "set-window"},
                                     {ControlCommand::Enable, "enable"},
                                     {ControlCommand::Disable, "disable"},
                                     {ControlCommand::Reset, "reset"}};

// A row that does not make an entry (damaged or written by something else).
Refusal damaged(std::string reason) { return Refusal{RefusalCode::InvalidValue, std::move(reason)}; }

// The whole text as a finite number, or none.
std::optional<double> finiteNumber(std::string_view text) {
  double value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

// An adaptive order's window field: "adaptive/MIN/MAX/STEP/RECENT/FALSE_ALARM", all of its
// options, so that a restart with another config rebuilds the same policy.
constexpr std::string_view kAdaptivePrefix = "adaptive/";

std::string adaptiveField(const AdaptiveWindowOptions& a) {
  return fmt::format("adaptive/{}/{}/{}/{}/{}", a.min_s, a.max_s, a.step_s, a.recent_s, a.false_alarm);
}

OrRefusal<AdaptiveWindowOptions> adaptiveFromField(const std::string& body, std::string_view field) {
  std::vector<double> values;
  for (std::string_view rest = field.substr(kAdaptivePrefix.size());;) {
    const std::size_t slash = rest.find('/');
    const std::optional<double> value = finiteNumber(rest.substr(0, slash));
    if (!value) return damaged(fmt::format("control entry '{}': '{}' is not a number", body, rest.substr(0, slash)));
    values.push_back(*value);
    if (slash == std::string_view::npos) break;
    rest = rest.substr(slash + 1);
  }
  if (values.size() != 5)
    return damaged(
        fmt::format("control entry '{}': the adaptive window is not 'adaptive/MIN/MAX/STEP/RECENT/FALSE_ALARM'", body));
  const AdaptiveWindowOptions a{values[0], values[1], values[2], values[3], values[4]};
  if (const auto problem = a.problem()) return damaged(fmt::format("control entry '{}': {}", body, *problem));
  return a;
}

}  // namespace

std::string journalBody(const AlignedSample& sample) {
  if (const auto* imu = std::get_if<SequencedImu>(&sample)) return recordText(imu->sample);
  if (const auto* odometry = std::get_if<SequencedOdometry>(&sample)) return recordText(odometry->sample);
  return std::visit([](const auto& data) { return recordText(data); }, std::get<GnssEpoch>(sample).data);
}

std::string journalBody(const ControlOrder& order) {
  const char* name = nullptr;
  for (const CommandName& c : kCommands)
    if (c.command == order.command) name = c.name;
  if (!name) throw std::invalid_argument("only state-changing control orders are journaled");
  const std::string target = order.estimator ? std::string(estimatorName(*order.estimator)) : "all";
  // The window field: seconds in their shortest round-trip form, "inf" for batch, the adaptive
  // options, 0 for the commands that carry none.
  if (order.adaptive) return fmt::format("{} {} {}", name, target, adaptiveField(*order.adaptive));
  if (!order.window) return fmt::format("{} {} 0", name, target);
  if (order.window->isBatch()) return fmt::format("{} {} inf", name, target);
  return fmt::format("{} {} {}", name, target, order.window->seconds());
}

OrRefusal<ControlOrder> controlFromJournal(const std::string& body) {
  std::istringstream in(body);
  std::string name, target, window, extra;
  if (!(in >> name >> target >> window) || (in >> extra))
    return damaged(fmt::format("control entry '{}' is not 'COMMAND ESTIMATOR WINDOW'", body));
  ControlOrder order;
  bool known = false;
  for (const CommandName& c : kCommands)
    if (name == c.name) order.command = c.command, known = true;
  if (!known)
    return damaged(fmt::format("control entry '{}': unknown command '{}'", body, name));
  if (target != "all") {
    order.estimator = parseEstimatorKind(target);
    if (!order.estimator)
      return damaged(fmt::format("control entry '{}': unknown estimator '{}'", body, target));
  }
  if (order.command == ControlCommand::SetWindow && window.rfind(kAdaptivePrefix, 0) == 0) {
    OrRefusal<AdaptiveWindowOptions> adaptive = adaptiveFromField(body, window);
    if (!adaptive) return adaptive.refusal();
    order.adaptive = *adaptive;
    return order;
  }
  double seconds = std::numeric_limits<double>::infinity();
  if (window != "inf") {
    const std::optional<double> number = finiteNumber(window);
    if (!number) return damaged(fmt::format("control entry '{}': window '{}' is not a number", body, window));
    seconds = *number;
  }
  if (order.command != ControlCommand::SetWindow) return order;  // the field carries nothing
  if (!(seconds >= 0))
    return damaged(fmt::format("control entry '{}': window '{}' is not seconds >= 0 or inf (batch)", body, window));
  order.window = Window::ofSeconds(seconds);
  return order;
}

OrRefusal<JournalEntry> journalEntryFromRow(std::int64_t kind, std::uint64_t seq, const std::string& body,
                                            const std::string& row_name) {
  if (kind == kPublished) {
    if (body.empty()) return JournalEntry{PublishedMark{}};
    OrRefusal<InputTally> tally = tallyFromBody(body);
    if (!tally) return damaged("published mark: " + tally.reason());
    return JournalEntry{PublishedMark{*tally}};
  }
  if (kind == kControl) {
    const OrRefusal<ControlOrder> order = controlFromJournal(body);
    if (!order) return order.refusal();
    return JournalEntry{*order};
  }
  if (kind != kImu && kind != kPseudoranges && kind != kFix && kind != kOdometry)
    return Refusal{RefusalCode::UnknownCode, fmt::format("unknown kind {}", kind)};
  std::istringstream in(fmt::format("{} {}\n{}", kLogMagic, kLogVersion, body));
  const Log log = readLog(in, row_name);
  const LogIssue* error = nullptr;  // warnings (e.g. too few satellites for a fix) were the live sample's too
  for (const LogIssue& issue : log.issues)
    if (!error && issue.severity == IssueSeverity::Error) error = &issue;
  if (error || log.records.size() != 1)
    return damaged(error ? describe(*error) : fmt::format("{} records where one was expected", log.records.size()));
  const LogRecord& r = log.records.front();
  if (kind == kImu && std::holds_alternative<ImuSample>(r)) return JournalEntry{SequencedImu{seq, std::get<ImuSample>(r)}};
  if (kind == kOdometry && std::holds_alternative<OdometrySample>(r))
    return JournalEntry{SequencedOdometry{seq, std::get<OdometrySample>(r)}};
  if (kind == kPseudoranges && std::holds_alternative<PseudorangeEpoch>(r))
    return JournalEntry{GnssEpoch{seq, std::get<PseudorangeEpoch>(r)}};
  if (kind == kFix && std::holds_alternative<PositionFix>(r)) return JournalEntry{GnssEpoch{seq, std::get<PositionFix>(r)}};
  return damaged(fmt::format("kind {} does not match its content", kind));
}

struct Journal::Statements {
  explicit Statements(const std::string& path) : db(path, true) {}
  SqliteDatabase db;
  SqliteStatement insert, read, vehicles, rows, compact;
};

Journal::Journal(JournalOptions options) : options_(std::move(options)) {
  if (options_.path.empty()) throw std::invalid_argument("journal: no path");
  if (!(options_.retention_s > 0)) throw std::invalid_argument("journal: retention_s must be positive");
  db_ = std::make_unique<Statements>(options_.path);
  SqliteDatabase& db = db_->db;
  db.exec("PRAGMA journal_mode=WAL");
  db.exec(options_.sync == JournalSync::Full ? "PRAGMA synchronous=FULL" : "PRAGMA synchronous=NORMAL");
  db.exec(kSchema);
  SqliteStatement format(db, "SELECT version FROM journal_format");
  if (format.step()) {
    if (format.columnInteger(0) != kJournalFormat)
      throw std::runtime_error(fmt::format("{}: journal format {} (this server reads format {})", options_.path,
                                           format.columnInteger(0), kJournalFormat));
  } else {
    db.exec(fmt::format("INSERT INTO journal_format VALUES ({})", kJournalFormat).c_str());
  }
  db_->insert = SqliteStatement(db, "INSERT INTO journal (vehicle, kind, time_ns, seq, body, crc) VALUES (?,?,?,?,?,?)");
  db_->read = SqliteStatement(db, "SELECT id, kind, time_ns, seq, body, crc FROM journal WHERE vehicle = ? ORDER BY id");
  db_->vehicles = SqliteStatement(db, "SELECT vehicle FROM journal GROUP BY vehicle ORDER BY MIN(id)");
  db_->rows = SqliteStatement(db, "SELECT COUNT(*) FROM journal WHERE vehicle = ?");
  // Control orders are kept: a rebuilt vehicle must start with the window it was given.
  db_->compact = SqliteStatement(db,
      "DELETE FROM journal WHERE id IN (SELECT id FROM journal WHERE vehicle = ? AND time_ns < ? AND kind != 3 "
      "ORDER BY time_ns LIMIT ?)");
}

Journal::~Journal() {
  try {
    commit();
  } catch (const std::exception&) {
    // A destructor cannot report; the last commit() called by the server does.
  }
}

void Journal::insert(const std::string& vehicle, int kind, GpsNanos time, std::uint64_t seq, const std::string& body) {
  db_->db.begin();
  // Marks and orders carry the vehicle's newest data time, so that they expire with the samples
  // around them (orders are never deleted, see compact()).
  GpsNanos& newest = newest_[vehicle];
  if (kind != kControl && kind != kPublished) newest = std::max(newest, time);
  else time = newest;
  db_->insert.reset().text(vehicle).integer(kind).integer(time).integer(static_cast<std::int64_t>(seq)).text(body)
      .integer(crcOf(body));
  db_->insert.step();
  written_.insert(vehicle);
}

void Journal::append(const std::string& vehicle, const AlignedSample& sample) {
  if (const auto* imu = std::get_if<SequencedImu>(&sample)) {
    insert(vehicle, kImu, imu->sample.time, imu->seq, journalBody(sample));
    return;
  }
  if (const auto* odometry = std::get_if<SequencedOdometry>(&sample)) {
    insert(vehicle, kOdometry, odometry->sample.time, odometry->seq, journalBody(sample));
    return;
  }
  const GnssEpoch& epoch = std::get<GnssEpoch>(sample);
  insert(vehicle, epoch.source() == GnssSource::Pseudoranges ? kPseudoranges : kFix, epoch.time(), epoch.seq,
         journalBody(sample));
}

void Journal::append(const std::string& vehicle, const ControlOrder& order) {
  insert(vehicle, kControl, 0, 0, journalBody(order));
}

void Journal::markPublished(const std::string& vehicle, const InputTally& tally) {
  insert(vehicle, kPublished, 0, 0, tallyBody(tally));
}

void Journal::compact() {
  const GpsNanos keep = fromSeconds(options_.retention_s);
  for (const std::string& vehicle : written_) {
    const GpsNanos newest = newest_[vehicle];
    if (newest <= keep) continue;
    db_->compact.reset().text(vehicle).integer(newest - keep).integer(static_cast<std::int64_t>(options_.compact_batch));
    db_->compact.step();
  }
}

void Journal::commit() {
  if (!db_->db.inTransaction()) return;
  compact();
  written_.clear();
  db_->db.commit();
}

void Journal::forget(const std::string& vehicle) {
  commit();
  SqliteStatement erase(db_->db, "DELETE FROM journal WHERE vehicle = ?");
  erase.reset().text(vehicle);
  erase.step();
  newest_.erase(vehicle);
}

std::vector<std::string> Journal::vehicles() {
  std::vector<std::string> out;
  db_->vehicles.reset();
  while (db_->vehicles.step()) out.push_back(db_->vehicles.columnText(0));
  return out;
}

std::int64_t Journal::rows(const std::string& vehicle) {
  db_->rows.reset().text(vehicle);
  return db_->rows.step() ? db_->rows.columnInteger(0) : 0;
}

JournalContents Journal::read(const std::string& vehicle) {
  JournalContents out;
  SqliteStatement& q = db_->read;
  q.reset().text(vehicle);
  while (q.step()) {
    const std::int64_t id = q.columnInteger(0);
    const std::int64_t kind = q.columnInteger(1);
    GpsNanos& newest = newest_[vehicle];
    newest = std::max(newest, static_cast<GpsNanos>(q.columnInteger(2)));
    const std::uint64_t seq = static_cast<std::uint64_t>(q.columnInteger(3));
    const std::string body = q.columnText(4);
    auto refuse = [&](const std::string& why) { out.issues.push_back(fmt::format("journal row {}: {}", id, why)); };
    if (crcOf(body) != q.columnInteger(5)) {
      refuse("its checksum does not match its content (damaged): not read");
      continue;
    }
    OrRefusal<JournalEntry> entry = journalEntryFromRow(kind, seq, body, fmt::format("journal row {}", id));
    if (entry)
      out.entries.push_back(std::move(*entry));
    else
      refuse(entry.reason());
  }
  return out;
}

}  // namespace canyon
