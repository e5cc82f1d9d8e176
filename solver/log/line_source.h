#pragma once
// Reads a stream one line at a time with a cap on line length. An over-long line is skipped to
// its end without being stored, so memory stays bounded whatever the input holds. Line numbers
// are 1-based and count every physical line, including skipped ones.
#include <cstddef>
#include <istream>
#include <string>
#include <string_view>

namespace canyon {

class LineSource {
 public:
  enum class Status {
    Line,     // line() holds the next line (without "\n" or a trailing "\r")
    TooLong,  // the line exceeded the cap and was skipped; line() is empty
    End,      // no more input (plain end, or a read error: see readFailed())
  };

  LineSource(std::istream& in, std::size_t max_line_bytes);

  Status next();
  std::string_view line() const { return line_; }
  int lineNumber() const { return line_number_; }
  bool readFailed() const { return read_failed_; }

 private:
  std::istream& in_;
  std::size_t max_line_bytes_;
  std::string line_;
  int line_number_ = 0;
  bool ended_ = false;
  bool read_failed_ = false;
};

}  // namespace canyon
