#pragma once
// OwnedSample<T>: one wire sample (a generated C struct, zero-initialised) that owns the heap
// memory its sequences point to, and frees it with dds_sample_free(DDS_FREE_CONTENTS) on
// destruction. Buffers put into its sequences must come from dds_alloc with _release = true
// (allocateSequence does that). Move-only: a copy would free the same buffers twice.
#include <dds/dds.h>

#include <cstring>
#include <new>
#include <type_traits>

#include "idl/topic_traits.h"

namespace canyon {

template <class T>
class OwnedSample {
  static_assert(std::is_trivially_copyable_v<T>, "wire types are plain C structs");

 public:
  OwnedSample() : value_{} {}
  ~OwnedSample() { dds_sample_free(&value_, TopicTraits<T>::descriptor(), DDS_FREE_CONTENTS); }

  OwnedSample(const OwnedSample&) = delete;
  OwnedSample& operator=(const OwnedSample&) = delete;
  OwnedSample(OwnedSample&& other) noexcept : value_(other.value_) { other.value_ = T{}; }
  OwnedSample& operator=(OwnedSample&& other) noexcept {
    if (this != &other) {
      dds_sample_free(&value_, TopicTraits<T>::descriptor(), DDS_FREE_CONTENTS);
      value_ = other.value_;
      other.value_ = T{};
    }
    return *this;
  }

  T& operator*() { return value_; }
  const T& operator*() const { return value_; }
  T* operator->() { return &value_; }
  const T* operator->() const { return &value_; }
  T* get() { return &value_; }
  const T* get() const { return &value_; }

 private:
  T value_;
};

// Gives a generated sequence (dds_sequence_*) a zeroed buffer of `length` elements it owns.
// The sequence must be empty (as in a fresh OwnedSample). Throws std::bad_alloc.
template <class Sequence>
void allocateSequence(Sequence& sequence, std::uint32_t length) {
  using Element = std::remove_pointer_t<decltype(sequence._buffer)>;
  sequence._buffer = nullptr;
  sequence._length = 0;
  sequence._maximum = 0;
  sequence._release = false;
  if (length == 0) return;
  void* buffer = dds_alloc(sizeof(Element) * length);
  if (buffer == nullptr) throw std::bad_alloc();
  std::memset(buffer, 0, sizeof(Element) * length);
  sequence._buffer = static_cast<Element*>(buffer);
  sequence._length = length;
  sequence._maximum = length;
  sequence._release = true;
}

}  // namespace canyon
