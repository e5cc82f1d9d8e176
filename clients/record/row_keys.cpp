#include "clients/record/row_keys.h"

namespace canyon {

void RowKeys::remember(const Recording& recording) {
  for (const RecordedEstimate& e : recording.estimates) firstTime(e);
  for (const RecordedResidual& r : recording.residuals) firstTime(r);
  for (const RecordedStatus& s : recording.status) firstTime(s);
}

bool RowKeys::firstTime(const RecordedEstimate& e) {
  return estimates_.emplace(e.vehicle_id, static_cast<int>(e.estimator), static_cast<int>(e.kind), e.time).second;
}

bool RowKeys::firstTime(const RecordedResidual& r) {
  const int system = r.system ? static_cast<int>(*r.system) : -1;
  return residuals_.emplace(r.vehicle_id, static_cast<int>(r.estimator), r.time, system, r.prn).second;
}

bool RowKeys::firstTime(const RecordedStatus& s) {
  // Counts are part of a snapshot's identity: a server publishes status once a second even when no
  // new data arrived, and those snapshots differ only in their counts.
  return status_
      .emplace(s.vehicle_id, static_cast<int>(s.estimator), s.time, s.received_imu.value_or(0),
               s.received_gnss.value_or(0), s.received_fix.value_or(0), s.rejected.value_or(0))
      .second;
}

}  // namespace canyon
