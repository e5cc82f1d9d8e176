#pragma once
// A navigation message as one bit string, first transmitted bit first. Decoders append the data
// bits of each word and then read fields by position and width, most significant bit first, as
// the interface documents number them. Reads outside the string throw std::out_of_range (the
// decoders only read fixed positions of strings they built to a fixed length).
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace canyon {

class NavBits {
 public:
  // Appends the `count` low bits of `value`, most significant first (count <= 32).
  void append(std::uint32_t value, int count) {
    for (int i = count - 1; i >= 0; --i) bits_.push_back(static_cast<std::uint8_t>((value >> i) & 1u));
  }
  int size() const { return static_cast<int>(bits_.size()); }

  // Unsigned field of `count` bits (<= 32) starting at bit `start` (0-based).
  std::uint32_t u(int start, int count) const {
    check(start, count);
    std::uint32_t v = 0;
    for (int i = 0; i < count; ++i) v = (v << 1) | bits_[start + i];
    return v;
  }
  // Two's complement field.
  std::int64_t s(int start, int count) const {
    const std::uint32_t v = u(start, count);
    const bool negative = count > 0 && ((v >> (count - 1)) & 1u);
    return negative ? static_cast<std::int64_t>(v) - (std::int64_t{1} << count) : static_cast<std::int64_t>(v);
  }
  // Unsigned / two's complement value made of two fields (most significant part first), for
  // parameters that the message splits across words.
  std::uint64_t u2(int start1, int count1, int start2, int count2) const {
    return (static_cast<std::uint64_t>(u(start1, count1)) << count2) | u(start2, count2);
  }
  std::int64_t s2(int start1, int count1, int start2, int count2) const {
    const std::uint64_t v = u2(start1, count1, start2, count2);
    const int count = count1 + count2;
    const bool negative = (v >> (count - 1)) & 1u;
    return negative ? static_cast<std::int64_t>(v) - (std::int64_t{1} << count) : static_cast<std::int64_t>(v);
  }

 private:
  void check(int start, int count) const {
    if (start < 0 || count < 0 || count > 32 || start + count > size()) {
      throw std::out_of_range("navigation message field outside the bit string");
    }
  }
  std::vector<std::uint8_t> bits_;
};

}  // namespace canyon
