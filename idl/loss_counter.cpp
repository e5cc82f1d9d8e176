#include "idl/loss_counter.h"

namespace canyon {

std::uint64_t LossCounter::observe(dds_instance_handle_t writer, std::string_view vehicle_id,
                                   std::uint64_t seq) {
  ++received_;
  auto key = std::make_pair(writer, std::string(vehicle_id));
  auto it = last_seq_.find(key);
  if (it == last_seq_.end()) {
    last_seq_.emplace(std::move(key), seq);
    return 0;
  }
  if (seq <= it->second) {
    ++out_of_order_;
    return 0;
  }
  const std::uint64_t gap = seq - it->second - 1;
  lost_ += gap;
  it->second = seq;
  return gap;
}

}  // namespace canyon
