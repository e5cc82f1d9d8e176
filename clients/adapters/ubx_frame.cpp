#include "clients/adapters/ubx_frame.h"

#include <fmt/format.h>

#include <stdexcept>

namespace canyon {
namespace {

constexpr std::uint8_t kSync1 = 0xB5;
constexpr std::uint8_t kSync2 = 0x62;
constexpr std::size_t kHeaderBytes = 6;    // sync, sync, class, id, length
constexpr std::size_t kChecksumBytes = 2;

}  // namespace

std::pair<std::uint8_t, std::uint8_t> ubxChecksum(const std::uint8_t* data, std::size_t size) {
  std::uint8_t a = 0, b = 0;
  for (std::size_t i = 0; i < size; ++i) {
    a = static_cast<std::uint8_t>(a + data[i]);
    b = static_cast<std::uint8_t>(b + a);
  }
  return {a, b};
}

std::vector<std::uint8_t> encodeUbxFrame(std::uint8_t msg_class, std::uint8_t msg_id,
                                         const std::vector<std::uint8_t>& payload) {
  if (payload.size() > 0xFFFF) throw std::invalid_argument("encodeUbxFrame: payload longer than 65535 bytes");
  std::vector<std::uint8_t> frame = {kSync1, kSync2, msg_class, msg_id,
                                     static_cast<std::uint8_t>(payload.size() & 0xFF),
                                     static_cast<std::uint8_t>(payload.size() >> 8)};
  frame.insert(frame.end(), payload.begin(), payload.end());
  const auto [a, b] = ubxChecksum(frame.data() + 2, frame.size() - 2);
  frame.push_back(a);
  frame.push_back(b);
  return frame;
}

UbxFrameReader::UbxFrameReader(UbxFrameReaderOptions options) : options_(options) {}

void UbxFrameReader::feed(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return;
  compact();
  buffer_.insert(buffer_.end(), data, data + size);
}

void UbxFrameReader::compact() {
  // Drop consumed bytes once they dominate the buffer, so memory stays bounded by the largest
  // frame plus one chunk.
  if (start_ > 0 && start_ >= buffer_.size() / 2) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start_));
    base_offset_ += start_;
    start_ = 0;
  }
}

void UbxFrameReader::skip(std::size_t bytes) {
  start_ += bytes;
  stats_.bytes_outside_frames += bytes;
}

void UbxFrameReader::reportTruncated(std::uint64_t offset, std::size_t available) {
  ++stats_.truncated;
  problem(UbxFrameProblem::Kind::Truncated, offset,
          fmt::format("UBX frame cut by the end of the input after {} bytes", available));
  skip(1);
}

void UbxFrameReader::problem(UbxFrameProblem::Kind kind, std::uint64_t offset, std::string reason) {
  if (problems_.size() >= options_.max_pending_problems) {
    ++stats_.unrecorded_problems;
    return;
  }
  problems_.push_back({kind, offset, std::move(reason)});
}

std::optional<UbxFrame> UbxFrameReader::next() {
  while (start_ < buffer_.size()) {
    const std::size_t available = buffer_.size() - start_;
    const std::uint8_t* p = buffer_.data() + start_;
    if (p[0] != kSync1 || (available >= 2 && p[1] != kSync2)) {
      skip(1);
      continue;
    }
    const std::uint64_t offset = base_offset_ + start_;
    if (available < kHeaderBytes) {
      if (!ended_) return std::nullopt;  // wait for the rest of the header
      reportTruncated(offset, available);
      continue;
    }
    const std::size_t length = static_cast<std::size_t>(p[4]) | (static_cast<std::size_t>(p[5]) << 8);
    if (length > options_.max_payload_bytes) {
      ++stats_.oversized_lengths;
      problem(UbxFrameProblem::Kind::LengthTooLarge, offset,
              fmt::format("UBX 0x{:02x} 0x{:02x} announces a {}-byte payload, more than the {} accepted; "
                          "resynchronising", p[2], p[3], length, options_.max_payload_bytes));
      skip(1);
      continue;
    }
    const std::size_t total = kHeaderBytes + length + kChecksumBytes;
    if (available < total) {
      if (!ended_) return std::nullopt;  // wait for the rest of the frame
      reportTruncated(offset, available);
      continue;
    }
    const auto [a, b] = ubxChecksum(p + 2, kHeaderBytes - 2 + length);
    if (a != p[kHeaderBytes + length] || b != p[kHeaderBytes + length + 1]) {
      ++stats_.bad_checksums;
      problem(UbxFrameProblem::Kind::BadChecksum, offset,
              fmt::format("UBX 0x{:02x} 0x{:02x} ({} bytes) fails its checksum (computed {:02x} {:02x}, frame has "
                          "{:02x} {:02x}); resynchronising", p[2], p[3], length, a, b, p[kHeaderBytes + length],
                          p[kHeaderBytes + length + 1]));
      skip(1);
      continue;
    }
    UbxFrame frame;
    frame.msg_class = p[2];
    frame.msg_id = p[3];
    frame.payload.assign(p + kHeaderBytes, p + kHeaderBytes + length);
    frame.offset = offset;
    start_ += total;
    ++stats_.frames;
    return frame;
  }
  return std::nullopt;
}

std::vector<UbxFrameProblem> UbxFrameReader::takeProblems() {
  std::vector<UbxFrameProblem> out;
  out.swap(problems_);
  return out;
}

}  // namespace canyon
