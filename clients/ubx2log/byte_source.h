#pragma once
// Where UBX bytes come from: a regular file, standard input ("-"), a FIFO, or a serial device.
// A terminal device is switched to raw 8N1 at the requested speed (no echo, no line editing, no
// flow control) so the binary stream arrives unchanged. read() blocks until bytes arrive and
// returns 0 at the end of the input; a signal interrupts it so the caller can stop cleanly.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "solver/or_refusal.h"

namespace canyon {

class ByteSource {
 public:
  // Opens `path` ("-" is standard input). baud applies only to terminal devices.
  // Refused (the reason names the path) when it cannot be opened or set up.
  static OrRefusal<ByteSource> open(const std::string& path, int baud);
  ByteSource(ByteSource&& other) noexcept;
  ByteSource& operator=(ByteSource&&) = delete;
  ByteSource(const ByteSource&) = delete;
  ~ByteSource();

  // Bytes read (> 0), 0 at the end of the input, -1 when interrupted by a signal; refused (the
  // system's error text) when reading fails.
  OrRefusal<long> read(std::uint8_t* buffer, std::size_t size);

  bool isTerminal() const { return terminal_; }

 private:
  ByteSource(int fd, bool owned, bool terminal) : fd_(fd), owned_(owned), terminal_(terminal) {}
  int fd_ = -1;
  bool owned_ = false;
  bool terminal_ = false;
};

}  // namespace canyon
