#include "idl/conversions/diagnostic.h"

#include "idl/bounded_string.h"

namespace canyon {

OwnedSample<canyon_v1_Diagnostic> makeDiagnostic(std::string_view topic, const WireHeader& sample,
                                                 std::int32_t code, std::string_view reason,
                                                 std::uint64_t seq) {
  OwnedSample<canyon_v1_Diagnostic> out;
  copyTruncated(out->vehicle_id, sample.vehicle_id);
  out->time_ns = sample.time;
  out->seq = seq;
  copyTruncated(out->topic, topic);
  out->sample_seq = sample.seq;
  out->code = code;
  copyTruncated(out->reason, reason);
  return out;
}

}  // namespace canyon
