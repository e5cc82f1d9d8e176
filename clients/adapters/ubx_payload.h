#pragma once
// Little-endian field access into a UBX payload with a bounds check on every read, so that a
// parser that got an offset wrong throws std::out_of_range instead of reading past the buffer.
// The message parsers check the payload length before reading, so in practice nothing throws.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace canyon {

class UbxPayloadReader {
 public:
  explicit UbxPayloadReader(const std::vector<std::uint8_t>& payload) : data_(payload) {}

  std::size_t size() const { return data_.size(); }

  std::uint8_t u1(std::size_t offset) const { return read<std::uint8_t>(offset); }
  std::int8_t i1(std::size_t offset) const { return read<std::int8_t>(offset); }
  std::uint16_t u2(std::size_t offset) const { return read<std::uint16_t>(offset); }
  std::int16_t i2(std::size_t offset) const { return read<std::int16_t>(offset); }
  std::uint32_t u4(std::size_t offset) const { return read<std::uint32_t>(offset); }
  std::int32_t i4(std::size_t offset) const { return read<std::int32_t>(offset); }
  float r4(std::size_t offset) const { return read<float>(offset); }
  double r8(std::size_t offset) const { return read<double>(offset); }

 private:
  template <typename T>
  T read(std::size_t offset) const {
    if (offset > data_.size() || data_.size() - offset < sizeof(T)) {
      throw std::out_of_range("UBX payload read of " + std::to_string(sizeof(T)) + " bytes at offset " +
                              std::to_string(offset) + " past its " + std::to_string(data_.size()) + " bytes");
    }
    // UBX is little-endian, as is every platform canyon builds for (x86-64, aarch64).
    T value;
    std::memcpy(&value, data_.data() + offset, sizeof(T));
    return value;
  }

  const std::vector<std::uint8_t>& data_;
};

}  // namespace canyon
