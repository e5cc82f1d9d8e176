#pragma once
// What canyon-ctl prints: a table for people, or one JSON document for scripts.
//
// JSON of a control request:
//   {"command":"set_window","vehicle":"car1","request_id":1,"result":"answered"|"no_server"|"no_reply",
//    "ok":true,"replies":[{"estimator":"fgo-tc","ok":true,"reason":"","window_s":30,"batch":false,
//    "enabled":true,"adaptive":null}]}
// JSON of status: {"statuses":[{"vehicle":...,"server":...,"time_ns":...,"seq":...,"uptime_s":...,
//   "memory_bytes":...,"estimators":[{"estimator","enabled","window_s","batch","states","factors",
//   "updates","latency_p50_us","latency_p99_us","ins","adaptive","latency_max_us","cpu_p50_us","cpu_p99_us","cpu_max_us"}],"imu":{"received","rejected","lost"},
//   "pseudorange_epoch":{...},"position_fix":{...}}]}
// "ins" is null without a strapdown INS, else {"aligned":bool,"aligned_since_ns":GPS ns or null}
// (the table's "INS aligned" column: "-", "no", or "since T s").
// "adaptive" is null for a fixed window, else {"min_s":5,"max_s":30}: the adaptive policy chose
// window_s within these bounds (the tables: "15 s (adaptive 5-30 s)").
// A batch window prints as window_s null and batch true; an EKF (no window) as both null, and as
// "-" in the tables.
#include <string>
#include <vector>

#include "clients/common/control_client.h"
#include "clients/ctl/status_query.h"

namespace canyon {

std::string controlTable(const std::string& command, const ControlTarget& target, const ControlExchange& outcome);
std::string controlJson(const std::string& command, const ControlTarget& target, const ControlExchange& outcome);

// `estimator`: only rows of that estimator ("all": every row).
std::string statusTable(const std::vector<StatusView>& statuses, const std::string& estimator);
std::string statusJson(const std::vector<StatusView>& statuses, const std::string& estimator);

}  // namespace canyon
