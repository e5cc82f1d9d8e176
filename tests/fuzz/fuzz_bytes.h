#pragma once
// FuzzBytes: reads typed values from a fuzzer's input, front to back, so one input drives every
// field of a sample or every choice of a target. Past the end it yields zeros: every input, even
// an empty one, gives a complete value, and the fuzzer's mutations stay local to the bytes they
// change.
#include <cstddef>
#include <cstdint>
#include <algorithm>
#include <cstring>

namespace canyon::fuzz {

class FuzzBytes {
 public:
  FuzzBytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  bool flag() { return (byte() & 1) != 0; }

  template <class T>
  T raw() {  // T's bytes as they stand in the input (integers, or a double's bit pattern)
    T value{};
    const std::size_t n = pos_ < size_ ? std::min(sizeof(T), size_ - pos_) : 0;
    std::memcpy(&value, data_ + pos_, n);
    pos_ += n;
    return value;
  }

  // Mostly plausible numbers (small multiples of `scale`), sometimes any bit pattern: NaN,
  // infinities, denormals and huge values are what the checks must catch.
  double number(double scale = 1.0) {
    if ((byte() & 3) == 0) return raw<double>();
    return raw<std::int16_t>() * scale / 64.0;
  }

  // A NUL-terminated string within a bounded char array, as the DDS deserialiser guarantees.
  template <std::size_t N>
  void text(char (&out)[N]) {
    const std::size_t n = byte() % N;
    for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<char>(byte());
    out[n] = '\0';
  }

  std::size_t remaining() const { return pos_ < size_ ? size_ - pos_ : 0; }
  const std::uint8_t* here() const { return data_ + std::min(pos_, size_); }
  void skip(std::size_t n) { pos_ += std::min(n, remaining()); }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

}  // namespace canyon::fuzz
