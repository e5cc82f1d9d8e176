#pragma once
// Field-level reading of a log line: splitting into fields and converting each field with a
// reason, naming the record and the field, when the text is not what the format requires.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "solver/time.h"

namespace canyon {

// Splits a line into whitespace-separated fields (views into `line`). A field that starts with
// '#' begins a comment running to the end of the line, so "IMU ... # note" is allowed.
void splitLogFields(std::string_view line, std::vector<std::string_view>& fields);

// A field as it should appear in a message: quoted, bytes outside printable ASCII as \xNN,
// cut after 40 characters (input may be arbitrary bytes).
std::string quoteField(std::string_view field);

// Reads the fields of one line in order. The first failure is kept (with its reason) and later
// reads return 0, so a record parser reads every field and checks ok() once at the end.
class FieldCursor {
 public:
  // `record` names the line type in messages ("IMU"); reading starts at fields[first].
  FieldCursor(std::string_view record, const std::vector<std::string_view>& fields,
              std::size_t first);

  double real(std::string_view name);        // finite double, shortest round-trip text accepted
  long double degrees(std::string_view name);  // finite, in extended precision (see log_angles.h)
  GpsNanos time(std::string_view name);      // integer nanoseconds, not negative
  long long integer(std::string_view name, long long lowest, long long highest);

  bool ok() const { return !error_.has_value(); }
  const std::string& error() const;  // empty when ok()

 private:
  std::optional<std::string_view> take(std::string_view name);
  void fail(std::string_view name, std::string_view field, std::string_view why);

  std::string_view record_;
  const std::vector<std::string_view>& fields_;
  std::size_t next_;
  std::optional<std::string> error_;
};

}  // namespace canyon
