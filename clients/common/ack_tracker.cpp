#include "clients/common/ack_tracker.h"

#include "idl/bounded_string.h"

namespace canyon {

bool AckTracker::acknowledged(const canyon_v1_EpochAck& ack) {
  if (boundedView(ack.vehicle_id) != vehicle_id_) return false;
  if (outstanding_.erase({ack.source, ack.epoch_seq, ack.time_ns}) == 0) return false;
  ++acknowledged_;
  if (!ack.used) ++unused_;
  return true;
}

}  // namespace canyon
