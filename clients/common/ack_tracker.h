#pragma once
// AckTracker: the GNSS samples a client has sent and the server has not yet acknowledged
// (EpochAck, one per pseudorange epoch or fix the server is done with). Flow control bounds their
// number; the end of a stream waits until there are none. Acks for samples this client did not
// send (another writer for the same vehicle, or an earlier run of this program whose samples
// were still in flight when it stopped: a sample is known by source, seq and time) are ignored.
#include <cstdint>
#include <set>
#include <string>
#include <tuple>
#include <utility>

#include "idl/canyon.h"

namespace canyon {

class AckTracker {
 public:
  explicit AckTracker(std::string vehicle_id) : vehicle_id_(std::move(vehicle_id)) {}

  // source: SOURCE_PSEUDORANGE_EPOCH or SOURCE_POSITION_FIX; seq and time_ns: the sample's.
  void sent(std::uint8_t source, std::uint64_t seq, std::int64_t time_ns) {
    outstanding_.emplace(source, seq, time_ns);
  }
  // Returns true when the ack was for one of ours (and counts it).
  bool acknowledged(const canyon_v1_EpochAck& ack);

  std::size_t outstanding() const { return outstanding_.size(); }
  std::uint64_t acknowledgedCount() const { return acknowledged_; }
  std::uint64_t unusedCount() const { return unused_; }  // acknowledged with used = false

 private:
  std::string vehicle_id_;
  std::set<std::tuple<std::uint8_t, std::uint64_t, std::int64_t>> outstanding_;
  std::uint64_t acknowledged_ = 0;
  std::uint64_t unused_ = 0;
};

}  // namespace canyon
