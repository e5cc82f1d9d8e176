#include "solver/stopwatch.h"

#include <time.h>

namespace canyon {
namespace {

double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace

UpdateStopwatch::UpdateStopwatch() : wall_start_(std::chrono::steady_clock::now()), cpu_start_(threadCpuSeconds()) {}

double UpdateStopwatch::wallSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
}

double UpdateStopwatch::cpuSeconds() const { return threadCpuSeconds() - cpu_start_; }

}  // namespace canyon
