#pragma once
// LossCounter: counts samples lost in transport from the seq numbers of received samples.
// Every writer numbers its samples per vehicle 0, 1, 2, ...; a gap is a loss. Streams are told
// apart by (writer, vehicle): the writer is the sample's dds_sample_info_t::publication_handle.
// The first sample of a stream is its baseline (a reader that joins late does not count what it
// was not there for). A seq at or below the last one seen is counted as out of order, not as loss.
// Meaningful on KEEP_ALL topics; KEEP_LAST topics drop old samples by design.
#include <dds/dds.h>

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <utility>

namespace canyon {

class LossCounter {
 public:
  // Records one received sample; returns how many were lost just before it.
  std::uint64_t observe(dds_instance_handle_t writer, std::string_view vehicle_id, std::uint64_t seq);

  std::uint64_t received() const { return received_; }
  std::uint64_t lost() const { return lost_; }
  std::uint64_t outOfOrder() const { return out_of_order_; }
  std::size_t streams() const { return last_seq_.size(); }

 private:
  std::map<std::pair<dds_instance_handle_t, std::string>, std::uint64_t, std::less<>> last_seq_;
  std::uint64_t received_ = 0;
  std::uint64_t lost_ = 0;
  std::uint64_t out_of_order_ = 0;
};

}  // namespace canyon
