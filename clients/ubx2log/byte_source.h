#pragma once
// Where UBX bytes come from: a regular file, standard input ("-"), a FIFO, or a serial device.
// A terminal device is switched to raw 8N1 at the requested speed (no echo, no line editing, no
// flow control) so the binary stream arrives unchanged. read() blocks until bytes arrive and
// returns 0 at the end of the input; a signal interrupts it so the caller can stop cleanly.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace canyon {

class ByteSource {
 public:
  // Opens `path` ("-" is standard input). baud applies only to terminal devices.
  static std::optional<ByteSource> open(const std::string& path, int baud, std::string* why);
  ByteSource(ByteSource&& other) noexcept;
  ByteSource& operator=(ByteSource&&) = delete;
  ByteSource(const ByteSource&) = delete;
  ~ByteSource();

  // Bytes read (> 0), 0 at the end of the input, -1 when interrupted by a signal; on an error
  // -2 with *why set.
  long read(std::uint8_t* buffer, std::size_t size, std::string* why);

  bool isTerminal() const { return terminal_; }

 private:
  ByteSource(int fd, bool owned, bool terminal) : fd_(fd), owned_(owned), terminal_(terminal) {}
  int fd_ = -1;
  bool owned_ = false;
  bool terminal_ = false;
};

}  // namespace canyon
