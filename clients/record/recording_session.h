#pragma once
// Opens the recording directory canyon-record writes into, in one of three modes:
//   New      refuse a directory that already holds a recording (any of the three tables);
//   Replace  start the recording over;
//   Append   continue an existing recording: its rows are kept and handed back (so the caller
//            can skip rows it already has), new rows go after them. An unterminated last line
//            (a recorder killed mid-write) is cut off first, since only whole rows are data.
//            A directory without a recording is started as with New.
// Append keeps the files consistent at every moment: the existing rows are written again through
// RecordingWriter into a scratch directory inside DIR, which then replaces each table by rename
// (atomic per file), and recording continues into the renamed files.
#include <memory>
#include <string>

#include "solver/evaluation/recording.h"
#include "solver/evaluation/recording_writer.h"

namespace canyon {

enum class RecordingMode { New, Replace, Append };

struct OpenedRecording {
  std::unique_ptr<RecordingWriter> writer;  // flushes every row
  Recording existing;                       // Append: the rows already there; otherwise empty
  std::size_t cut_partial_lines = 0;        // Append: unterminated last lines removed
};

// Throws std::runtime_error naming the path and the reason (existing recording in New mode,
// unreadable or malformed recording in Append mode, no permission, ...).
OpenedRecording openRecording(const std::string& directory, RecordingMode mode);

// Cuts `path` after its last '\n' when it does not end with one. Returns whether it cut.
// Throws std::runtime_error when the file cannot be read or truncated.
bool cutPartialLastLine(const std::string& path);

}  // namespace canyon
