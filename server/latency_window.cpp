#include "server/latency_window.h"

#include <algorithm>
#include <cmath>

namespace canyon {

LatencyWindow::LatencyWindow(std::size_t capacity) : capacity_(std::max<std::size_t>(capacity, 1)) {
  values_.reserve(capacity_);
}

void LatencyWindow::add(double seconds) {
  if (values_.size() < capacity_) {
    values_.push_back(seconds);
  } else {
    values_[next_] = seconds;
  }
  next_ = (next_ + 1) % capacity_;
}

double LatencyWindow::percentile(double p) const {
  if (values_.empty()) return 0;
  std::vector<double> sorted = values_;
  const auto rank = static_cast<std::size_t>(std::ceil(std::clamp(p, 0.0, 100.0) / 100.0 * sorted.size()));
  const std::size_t index = rank == 0 ? 0 : rank - 1;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(index), sorted.end());
  return sorted[index];
}

}  // namespace canyon
