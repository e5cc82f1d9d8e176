#pragma once
// Reads a recording directory (docs/recording-format.md). Columns are found by their header
// name, so their order is free; every column of the format must be there (except the few that
// isOptionalColumn names) and no other. Evaluation must not silently drop data, so the first
// malformed row stops reading with a RecordingError that says where (file:line), which column
// and why. Blank lines are skipped; "\r\n" line endings are accepted.
#include <cstddef>
#include <istream>
#include <string>
#include <vector>

#include "solver/evaluation/csv_table_reader.h"  // RecordingError
#include "solver/evaluation/recording.h"

namespace canyon {

struct RecordingReaderOptions {
  std::size_t max_line_bytes = 65536;  // longer lines are an error (a row is a few hundred bytes)
};

// The three tables of `directory`; each must exist (a table may hold only its header).
Recording readRecording(const std::string& directory, const RecordingReaderOptions& options = {});

// One table from a stream; `source_name` (a file name) starts every error message.
std::vector<RecordedEstimate> readEstimates(std::istream& in, const std::string& source_name,
                                            const RecordingReaderOptions& options = {});
std::vector<RecordedResidual> readResiduals(std::istream& in, const std::string& source_name,
                                            const RecordingReaderOptions& options = {});
std::vector<RecordedStatus> readStatus(std::istream& in, const std::string& source_name,
                                       const RecordingReaderOptions& options = {});

}  // namespace canyon
