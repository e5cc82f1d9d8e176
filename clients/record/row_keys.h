#pragma once
// RowKeys: which rows a recording already holds, so that a recorder restarted with --append (or a
// sample delivered twice, such as the TRANSIENT_LOCAL status a new subscriber receives again)
// never writes a row twice. Identity of a row:
//   estimate: (vehicle, estimator, kind, time)
//   residual: (vehicle, estimator, time, system, prn)
//   status:   (vehicle, estimator, time, received counts, rejected) - the same snapshot
// Memory grows with the recording (a few dozen bytes per row).
#include <cstdint>
#include <set>
#include <string>
#include <tuple>

#include "solver/evaluation/recording.h"

namespace canyon {

class RowKeys {
 public:
  void remember(const Recording& recording);  // every row of an existing recording

  // True (and remembered) the first time a row with this identity is offered.
  bool firstTime(const RecordedEstimate& e);
  bool firstTime(const RecordedResidual& r);
  bool firstTime(const RecordedStatus& s);

 private:
  std::set<std::tuple<std::string, int, int, GpsNanos>> estimates_;
  std::set<std::tuple<std::string, int, GpsNanos, int, int>> residuals_;
  std::set<std::tuple<std::string, int, GpsNanos, std::uint64_t, std::uint64_t, std::uint64_t, std::uint64_t>> status_;
};

}  // namespace canyon
