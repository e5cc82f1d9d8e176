#include "idl/dds_error.h"

namespace canyon {

namespace {
std::string describe(const std::string& call, dds_return_t code) {
  return call + ": " + dds_strretcode(code) + " (code " + std::to_string(code) + ")";
}
}  // namespace

DdsError::DdsError(std::string call, dds_return_t code)
    : std::runtime_error(describe(call, code)), call_(std::move(call)), code_(code) {}

DdsError::DdsError(std::string call, const std::string& reason)
    : std::runtime_error(call + ": " + reason), call_(std::move(call)), code_(DDS_RETCODE_ERROR) {}

dds_return_t checkDds(dds_return_t rc, const std::string& call) {
  if (rc < 0) throw DdsError(call, rc);
  return rc;
}

}  // namespace canyon
