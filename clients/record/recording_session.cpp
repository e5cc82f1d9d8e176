#include "clients/record/recording_session.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "solver/evaluation/recording_reader.h"

namespace canyon {
namespace fs = std::filesystem;

namespace {

constexpr std::string_view kTables[] = {kEstimatesFile, kResidualsFile, kStatusFile};
constexpr char kScratchDirectory[] = ".canyon-record-append";

bool holdsRecording(const fs::path& directory) {
  for (std::string_view table : kTables)
    if (fs::exists(directory / table)) return true;
  return false;
}

}  // namespace

bool cutPartialLastLine(const std::string& path) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot read its size ({})", path, ec.message()));
  if (size == 0) return false;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open for reading", path));
  // Scan backwards in blocks for the last line break.
  constexpr std::uintmax_t kBlock = 4096;
  std::uintmax_t end = size;
  std::string block;
  char last = 0;
  in.seekg(static_cast<std::streamoff>(size - 1));
  in.get(last);
  if (last == '\n') return false;
  std::uintmax_t keep = 0;
  while (end > 0) {
    const std::uintmax_t begin = end > kBlock ? end - kBlock : 0;
    block.resize(end - begin);
    in.seekg(static_cast<std::streamoff>(begin));
    in.read(block.data(), static_cast<std::streamsize>(block.size()));
    if (!in) throw std::runtime_error(fmt::format("{}: read failed", path));
    const auto pos = block.rfind('\n');
    if (pos != std::string::npos) {
      keep = begin + pos + 1;
      break;
    }
    end = begin;
  }
  in.close();
  fs::resize_file(path, keep, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot cut its unterminated last line ({})", path, ec.message()));
  return true;
}

OpenedRecording openRecording(const std::string& directory, RecordingMode mode) {
  OpenedRecording opened;
  RecordingWriterOptions options;
  options.flush_every_row = true;  // a killed recorder leaves whole rows
  const fs::path dir(directory);
  if (mode != RecordingMode::Append || !holdsRecording(dir)) {
    if (mode == RecordingMode::New && holdsRecording(dir))
      throw std::runtime_error(fmt::format("{}: a recording is already there; use --append to continue it, "
                                           "--replace to start over, or choose another directory",
                                           directory));
    options.replace_existing = (mode != RecordingMode::New);
    opened.writer = std::make_unique<RecordingWriter>(directory, options);
    opened.writer->flush();  // the header lines, so that even a recorder killed at once leaves a recording
    return opened;
  }

  for (std::string_view table : kTables) {
    const fs::path path = dir / table;
    if (!fs::exists(path))
      throw std::runtime_error(fmt::format("{}: missing, so {} is not a whole recording; cannot append",
                                           path.string(), directory));
    if (cutPartialLastLine(path.string())) ++opened.cut_partial_lines;
  }
  try {
    opened.existing = readRecording(directory);
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("cannot append to {}: {}", directory, e.what()));
  }

  const fs::path scratch = dir / kScratchDirectory;
  std::error_code ec;
  fs::remove_all(scratch, ec);  // left over by an append that was killed before its renames
  options.replace_existing = true;
  opened.writer = std::make_unique<RecordingWriter>(scratch.string(), options);
  opened.writer->write(opened.existing);
  opened.writer->flush();
  for (std::string_view table : kTables) {
    fs::rename(scratch / table, dir / table, ec);
    if (ec)
      throw std::runtime_error(fmt::format("{}: cannot replace it with its rewritten copy ({})",
                                           (dir / table).string(), ec.message()));
  }
  fs::remove(scratch, ec);
  return opened;
}

}  // namespace canyon
