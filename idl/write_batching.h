#pragma once
// Write batching for a process that streams many small samples (canyon-replay's IMU): while a
// WriteBatching lives, Cyclone keeps each writer's samples in its packet until the writer is
// flushed or the packet is full, so that dozens of IMU samples share one UDP datagram instead of
// one each (the writer's sendmsg and the reader's receive thread cost per datagram, not per byte).
// Cyclone 0.10 switches this for every writer of the process (dds_write_set_batch); Writer<T>::write
// flushes after each sample, so only writeDeferred() is batched and nothing else waits.
#include <dds/dds.h>

#include <mutex>

namespace canyon {

// Counted: batching stays on while any WriteBatching of the process lives.
class WriteBatching {
 public:
  WriteBatching() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (users_++ == 0) dds_write_set_batch(true);
  }
  ~WriteBatching() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (--users_ == 0) dds_write_set_batch(false);
  }
  WriteBatching(const WriteBatching&) = delete;
  WriteBatching& operator=(const WriteBatching&) = delete;

 private:
  static inline std::mutex mutex_;
  static inline int users_ = 0;
};

}  // namespace canyon
