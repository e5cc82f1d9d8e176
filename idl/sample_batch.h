#pragma once
// SampleBatch<T>: the valid samples of one take (see Reader<T>::take), as a std::vector of the C
// struct, with the DDS sample info of each. The batch owns the sequence and string memory the
// deserializer allocated in those samples and frees it (dds_sample_free, DDS_FREE_CONTENTS) when
// destroyed. Move-only. Elements must not be copied out with their sequences: copy the values.
#include <dds/dds.h>

#include <cstddef>
#include <type_traits>
#include <vector>

#include "idl/topic_traits.h"

namespace canyon {

template <class T>
class SampleBatch {
  static_assert(std::is_trivially_copyable_v<T>, "wire types are plain C structs");

 public:
  SampleBatch() = default;
  ~SampleBatch() { freeAll(); }
  SampleBatch(const SampleBatch&) = delete;
  SampleBatch& operator=(const SampleBatch&) = delete;
  SampleBatch(SampleBatch&& other) noexcept = default;
  SampleBatch& operator=(SampleBatch&& other) noexcept {
    if (this != &other) {
      freeAll();
      samples_ = std::move(other.samples_);
      infos_ = std::move(other.infos_);
      other.samples_.clear();
      other.infos_.clear();
    }
    return *this;
  }

  std::size_t size() const { return samples_.size(); }
  bool empty() const { return samples_.empty(); }
  const T& operator[](std::size_t i) const { return samples_[i]; }
  const dds_sample_info_t& info(std::size_t i) const { return infos_[i]; }
  const std::vector<T>& samples() const { return samples_; }
  typename std::vector<T>::const_iterator begin() const { return samples_.begin(); }
  typename std::vector<T>::const_iterator end() const { return samples_.end(); }

 private:
  template <class>
  friend class Reader;

  // Appends `count` zeroed slots for dds_take to deserialize into; returns the first one's index.
  std::size_t extend(std::size_t count) {
    const std::size_t first = samples_.size();
    samples_.resize(first + count, T{});
    infos_.resize(first + count, dds_sample_info_t{});
    return first;
  }
  T* slot(std::size_t i) { return &samples_[i]; }
  dds_sample_info_t* infoSlots(std::size_t first) { return infos_.data() + first; }

  // Of the slots from `first` on, keeps the first `taken` that carry data (dropping
  // dispose/unregister notifications, which have only the key) and frees those it drops; the
  // slots dds_take did not fill are still zero and are simply cut off.
  void keepValid(std::size_t first, std::size_t taken) {
    std::size_t kept = first;
    for (std::size_t i = first; i < first + taken; ++i) {
      if (infos_[i].valid_data) {
        if (kept != i) {
          samples_[kept] = samples_[i];  // moves the buffers' ownership bitwise
          infos_[kept] = infos_[i];
          samples_[i] = T{};
        }
        ++kept;
      } else {
        freeOne(samples_[i]);
      }
    }
    samples_.resize(kept);
    infos_.resize(kept);
  }

  static void freeOne(T& sample) {
    dds_sample_free(&sample, TopicTraits<T>::descriptor(), DDS_FREE_CONTENTS);
    sample = T{};
  }
  void freeAll() {
    for (T& sample : samples_) freeOne(sample);
    samples_.clear();
    infos_.clear();
  }

  std::vector<T> samples_;
  std::vector<dds_sample_info_t> infos_;
};

}  // namespace canyon
