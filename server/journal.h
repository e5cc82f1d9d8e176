#pragma once
// Journal: what a vehicle's estimators were fed and told, in the order they were, so that a
// restarted server (after a crash, kill -9 included) rebuilds every vehicle exactly as it was.
//
// What: each sample the time aligner released to the estimators (IMU, odometry, pseudorange epoch,
// position fix, with the seq it carried), each state-changing control order (set-window, enable,
// disable, reset; an adaptive set-window with all its options, "set-window all
// adaptive/5/30/5/2/0.001"), and after each step's outputs were published a "published" mark
// (with the Status counters the samples do not give, server/input_tally.h). Replaying the entries
// in order through VehicleSession::replay gives, bit for bit, the estimators of the uninterrupted
// run (the aligner's wall-clock decisions are already made: the journal holds their result).
// Samples the aligner still held were not processed and not acknowledged: the client sends them
// again (canyon-replay --resume asks the newest processed epoch).
//
// Where: one SQLite database (WAL) for the server, one row per entry; the payload is the
// canonical log text of the sample (docs/log-format.md, exact to the bit) and a CRC-32 of it, so
// a damaged row is refused with the reason, never read. A transaction is committed per step before
// any output of that step is published; a commit that a crash (or power cut) tore is not in the
// database at all (SQLite's WAL frames carry checksums). Sync: `normal` (WAL, synchronous=NORMAL:
// a commit survives a killed process; a power cut may lose the newest commits, which the client
// then sends again after the restart) or `full` (an fsync per commit: nothing acknowledged is lost
// even to a power cut; its cost is in docs/performance.md).
// Rows older than the newest epoch by more than retention_s are deleted, a bounded batch per
// commit, so compaction never pauses estimation; a vehicle rebuilt from a compacted journal
// starts from its oldest kept sample.
#include <cstdint>
#include <map>
#include <set>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "server/control_order.h"
#include "server/input_tally.h"
#include "server/time_aligner.h"
#include "solver/or_refusal.h"

namespace canyon {

// The outputs of every entry up to this one were published; the Status counters that the
// journal's samples do not give were these (none in marks written before they were journaled).
struct PublishedMark {
  std::optional<InputTally> tally;
};

using JournalEntry = std::variant<SequencedImu, GnssEpoch, ControlOrder, PublishedMark, SequencedOdometry>;

struct JournalContents {
  std::vector<JournalEntry> entries;  // in the order they were written
  std::vector<std::string> issues;    // rows refused (damaged), each "journal row N: why"
};

class Journal {
 public:
  // Opens or creates the journal; throws std::runtime_error naming the file when it cannot.
  explicit Journal(JournalOptions options);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  void append(const std::string& vehicle, const AlignedSample& sample);
  void append(const std::string& vehicle, const ControlOrder& order);
  void markPublished(const std::string& vehicle, const InputTally& tally);
  // Ends the open transaction (if any), after deleting a bounded batch of expired rows.
  void commit();
  // Deletes every row of `vehicle` (its drive ended cleanly: nothing to rebuild). Commits.
  void forget(const std::string& vehicle);

  std::vector<std::string> vehicles();  // in the order they first appear
  JournalContents read(const std::string& vehicle);
  std::int64_t rows(const std::string& vehicle);
  const JournalOptions& options() const { return options_; }

 private:
  struct Statements;
  void insert(const std::string& vehicle, int kind, GpsNanos time, std::uint64_t seq, const std::string& body);
  void compact();

  JournalOptions options_;
  std::unique_ptr<Statements> db_;
  std::map<std::string, GpsNanos> newest_;  // newest data time journaled, per vehicle
  std::set<std::string> written_;           // vehicles written to since the last commit
};

// The canonical log text of a journaled sample and back (exposed for the tests and the fuzz target).
std::string journalBody(const AlignedSample& sample);
std::string journalBody(const ControlOrder& order);
OrRefusal<ControlOrder> controlFromJournal(const std::string& body);
// One row's entry from its kind, seq and payload, or the refusal saying why they do not make one.
OrRefusal<JournalEntry> journalEntryFromRow(std::int64_t kind, std::uint64_t seq, const std::string& body,
                                            const std::string& row_name);

}  // namespace canyon
