#pragma once
// DdsError: a Cyclone DDS C API call that failed. what() names the call, the object it acted on
// and dds_strretcode's text, e.g. "dds_create_topic(canyon_v1_imu): Bad parameter (code -3)".
// checkDds() is how every return code of the C API is checked in canyon.
#include <dds/dds.h>

#include <stdexcept>
#include <string>

namespace canyon {

class DdsError : public std::runtime_error {
 public:
  DdsError(std::string call, dds_return_t code);
  // For failures that have no DDS return code (allocation, bad arguments caught before the call).
  DdsError(std::string call, const std::string& reason);

  const std::string& call() const { return call_; }
  // A DDS_RETCODE_* value (DDS_RETCODE_ERROR for failures without one).
  dds_return_t code() const { return code_; }

 private:
  std::string call_;
  dds_return_t code_;
};

// Returns rc when it is not an error (entities, counts and DDS_RETCODE_OK are >= 0); throws
// DdsError(call, rc) otherwise. dds_entity_t and dds_return_t are the same integer type.
dds_return_t checkDds(dds_return_t rc, const std::string& call);

}  // namespace canyon
