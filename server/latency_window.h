#pragma once
// LatencyWindow: the most recent update latencies of one estimator (a fixed-size ring, so memory
// does not grow with uptime) and their percentiles for the Status topic.
#include <cstddef>
#include <vector>

namespace canyon {

class LatencyWindow {
 public:
  explicit LatencyWindow(std::size_t capacity = 1000);

  void add(double seconds);
  std::size_t size() const { return values_.size(); }
  // Nearest-rank percentile (0 < p <= 100) of the values held, in seconds; 0 when empty.
  double percentile(double p) const;
  // The largest value held, in seconds; 0 when empty.
  double max() const;

 private:
  std::size_t capacity_;
  std::size_t next_ = 0;
  std::vector<double> values_;
};

}  // namespace canyon
