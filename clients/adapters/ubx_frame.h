#pragma once
// u-blox UBX framing. A frame is: sync chars 0xB5 0x62, class, id, payload length (little-endian
// uint16), the payload, and the 8-bit Fletcher checksum CK_A, CK_B over class..payload.
//
// UbxFrameReader scans a byte stream fed in chunks of any size (a file, a pipe, a serial port).
// It returns every frame whose announced length is plausible and whose checksum matches; after
// a frame that fails either test it resynchronises one byte after that frame's sync chars, so a
// real frame hidden inside a corrupted one is still found. Bytes outside frames (NMEA sentences,
// line noise) are counted and passed over. It never reads past what it was given: a frame cut by
// the end of the input waits for more bytes, and finish() reports it as truncated.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace canyon {

struct UbxFrame {
  std::uint8_t msg_class = 0;
  std::uint8_t msg_id = 0;
  std::vector<std::uint8_t> payload;
  std::uint64_t offset = 0;  // stream offset of the first sync char
};

struct UbxFrameReaderOptions {
  // Frames announcing a longer payload are rejected at once (not waited for). RXM-RAWX with 255
  // measurements, the largest message canyon reads, has 16 + 32 x 255 = 8176 bytes.
  std::size_t max_payload_bytes = 8192;
  // Problems kept for takeProblems() between two calls; further ones are only counted.
  std::size_t max_pending_problems = 1000;
};

struct UbxFrameProblem {
  enum class Kind { BadChecksum, LengthTooLarge, Truncated };
  Kind kind = Kind::BadChecksum;
  std::uint64_t offset = 0;  // stream offset of the frame's first sync char
  std::string reason;
};

struct UbxFrameStats {
  std::uint64_t frames = 0;               // frames returned
  std::uint64_t bad_checksums = 0;
  std::uint64_t oversized_lengths = 0;
  std::uint64_t truncated = 0;            // frames cut by the end of the input
  std::uint64_t bytes_outside_frames = 0; // skipped while looking for a sync pattern
  std::uint64_t unrecorded_problems = 0;  // problems beyond max_pending_problems
};

class UbxFrameReader {
 public:
  explicit UbxFrameReader(UbxFrameReaderOptions options = {});

  // Appends bytes to the stream.
  void feed(const std::uint8_t* data, std::size_t size);
  // The next complete, valid frame from what was fed; nullopt when more bytes are needed (or,
  // after finish(), when the input is exhausted).
  std::optional<UbxFrame> next();
  // Marks the end of the input. Call next() until nullopt afterwards: a frame cut by the end is
  // reported as truncated and scanning resumes one byte after its sync chars.
  void finish() { ended_ = true; }

  // Problems found since the last call, in stream order.
  std::vector<UbxFrameProblem> takeProblems();
  const UbxFrameStats& stats() const { return stats_; }
  // Stream offset one past the last byte fed.
  std::uint64_t bytesFed() const { return base_offset_ + buffer_.size(); }

 private:
  void problem(UbxFrameProblem::Kind kind, std::uint64_t offset, std::string reason);
  void reportTruncated(std::uint64_t offset, std::size_t available);
  void skip(std::size_t bytes);  // drops bytes from the front of the unread data
  void compact();
  bool ended_ = false;

  UbxFrameReaderOptions options_;
  std::vector<std::uint8_t> buffer_;
  std::size_t start_ = 0;           // first unread byte in buffer_
  std::uint64_t base_offset_ = 0;   // stream offset of buffer_[0]
  std::vector<UbxFrameProblem> problems_;
  UbxFrameStats stats_;
};

// CK_A, CK_B of the 8-bit Fletcher algorithm over `size` bytes (class, id, length, payload).
std::pair<std::uint8_t, std::uint8_t> ubxChecksum(const std::uint8_t* data, std::size_t size);

// A complete frame with sync chars and checksum (for tests and tools that write UBX).
std::vector<std::uint8_t> encodeUbxFrame(std::uint8_t msg_class, std::uint8_t msg_id,
                                         const std::vector<std::uint8_t>& payload);

}  // namespace canyon
