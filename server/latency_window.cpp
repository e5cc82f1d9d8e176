#include "server/latency_window.h"

#include <algorithm>

#include "solver/percentile.h"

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

double LatencyWindow::percentile(double p) const { return nearestRankPercentile(values_, p); }

double LatencyWindow::max() const { return values_.empty() ? 0.0 : *std::max_element(values_.begin(), values_.end()); }

}  // namespace canyon
