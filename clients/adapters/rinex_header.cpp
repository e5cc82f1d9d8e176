#include "clients/adapters/rinex_header.h"

#include <fmt/format.h>

#include "clients/adapters/rinex_fields.h"

namespace canyon {

std::string_view rinexHeaderLabel(std::string_view line) { return rinexField(line, 60, 20); }

OrRefusal<RinexVersionLine> parseRinexVersionLine(std::string_view line, char expected_type) {
  auto refuse = [](std::string reason) { return Refusal{RefusalCode::InvalidValue, std::move(reason)}; };
  if (rinexHeaderLabel(line) != "RINEX VERSION / TYPE")
    return refuse("the file does not start with a RINEX VERSION / TYPE line: not a RINEX file, or cut at its start");
  const OrRefusal<double> version = parseRinexNumber(rinexField(line, 0, 9));
  if (!version) return refuse("RINEX version: " + version.reason());
  // 3.05 written as 3.05 may read back as 3.0499999: compare with a margin.
  if (*version < kRinexMinVersion - 1e-6 || *version > kRinexMaxVersion + 1e-6)
    return refuse(fmt::format("RINEX version {} is not supported: canyon reads 3.00 to 3.05", *version));
  RinexVersionLine v;
  v.version = *version;
  v.file_type = line.size() > 20 ? line[20] : ' ';
  v.system = line.size() > 40 ? line[40] : ' ';
  if (v.file_type != expected_type)
    return refuse(fmt::format("file type '{}' where '{}' ({}) was expected", v.file_type, expected_type,
                              expected_type == 'O' ? "observation" : "navigation"));
  return v;
}

std::optional<RinexVersionLine> readRinexHeader(
    LineSource& lines, char expected_type, const std::string& source, std::vector<LogIssue>* issues,
    const std::function<void(std::string_view line, std::string_view label)>& on_line) {
  auto error = [&](std::string reason) {
    issues->push_back(LogIssue{source, lines.lineNumber(), IssueSeverity::Error, std::move(reason)});
  };
  std::optional<RinexVersionLine> version;
  while (true) {
    const auto status = lines.next();
    if (status == LineSource::Status::End) {
      error(version ? "the header has no END OF HEADER line (file cut short?)" : "the file is empty");
      return std::nullopt;
    }
    if (status == LineSource::Status::TooLong) {
      error("header line too long: skipped");
      if (!version) return std::nullopt;
      continue;
    }
    const std::string_view line = lines.line();
    if (!version) {
      const OrRefusal<RinexVersionLine> first = parseRinexVersionLine(line, expected_type);
      if (!first) {
        error(first.reason() + "; the file is not read");
        return std::nullopt;
      }
      version = *first;
      continue;
    }
    const std::string_view label = rinexHeaderLabel(line);
    if (label == "END OF HEADER") return version;
    on_line(line, label);
  }
}

}  // namespace canyon
