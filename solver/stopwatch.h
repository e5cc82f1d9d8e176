#pragma once
// Wall and thread-CPU time since construction: the time of one estimator update, for
// canyon-offline --timing (solver/evaluation/update_timing.h) and the server's Status.
#include <chrono>

namespace canyon {

class UpdateStopwatch {
 public:
  UpdateStopwatch();
  double wallSeconds() const;
  double cpuSeconds() const;  // CPU time of the calling thread (the one that constructed it)

 private:
  std::chrono::steady_clock::time_point wall_start_;
  double cpu_start_ = 0;
};

}  // namespace canyon
