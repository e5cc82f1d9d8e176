#pragma once
// The human-readable account canyon-ubx2log prints on stderr: what each input gave, what was left
// out and why, and the first problems with their file:offset or file:line.
#include <string>

#include "clients/adapters/imu_csv.h"
#include "clients/adapters/rtklib_pos.h"
#include "clients/adapters/rtklib_tag.h"
#include "clients/adapters/ubx_record_decoder.h"

namespace canyon {

std::string reportUbx(const std::string& path, const UbxDecodeSummary& s, std::size_t max_problems);
std::string reportImu(const std::string& path, const ImuCsvSummary& s, const TimeTagReadSummary& tag,
                      std::size_t max_problems);
std::string reportPos(const std::string& path, const RtklibPosSummary& s, std::size_t max_problems);

}  // namespace canyon
