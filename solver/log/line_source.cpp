#include "solver/log/line_source.h"

#include <exception>
#include <string>

namespace canyon {

LineSource::LineSource(std::istream& in, std::size_t max_line_bytes)
    : in_(in), max_line_bytes_(max_line_bytes) {
  line_.reserve(256);
}

LineSource::Status LineSource::next() {
  line_.clear();
  if (ended_) return Status::End;
  // Characters come straight from the stream buffer: no per-line allocation beyond the cap and
  // no stream state changes that could throw when the caller enabled stream exceptions.
  std::streambuf* buffer = in_.rdbuf();
  if (buffer == nullptr || !in_.good()) {
    ended_ = true;
    read_failed_ = buffer == nullptr || in_.bad();
    return Status::End;
  }
  using Traits = std::char_traits<char>;
  bool too_long = false;
  bool got_any = false;
  try {
    for (;;) {
      const Traits::int_type c = buffer->sbumpc();
      if (Traits::eq_int_type(c, Traits::eof())) {
        ended_ = true;
        break;
      }
      got_any = true;
      const char ch = Traits::to_char_type(c);
      if (ch == '\n') break;
      if (too_long) continue;  // drain the rest of the line without keeping it
      if (line_.size() == max_line_bytes_) {
        too_long = true;
        line_.clear();
        continue;
      }
      line_.push_back(ch);
    }
  } catch (const std::exception&) {
    // A stream buffer that throws is an I/O failure, not bad content: end the input here.
    ended_ = true;
    read_failed_ = true;
  }
  if (!got_any) return Status::End;
  ++line_number_;
  if (too_long) {
    line_.clear();
    return Status::TooLong;
  }
  if (!line_.empty() && line_.back() == '\r') line_.pop_back();
  return Status::Line;
}

}  // namespace canyon
