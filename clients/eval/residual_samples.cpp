#include "clients/eval/residual_samples.h"

#include <fmt/format.h>

#include <fstream>

#include "solver/evaluation/csv_table_reader.h"
#include "solver/log/log_fields.h"

namespace canyon {

std::vector<PseudorangeValue> residualValues(const Recording& recording, const std::string& vehicle_id,
                                             EstimatorKind estimator) {
  std::vector<PseudorangeValue> out;
  for (const RecordedResidual& r : recording.residuals)
    if (r.vehicle_id == vehicle_id && r.estimator == estimator && r.system)
      out.push_back({r.time, *r.system, r.prn, r.residual});
  return out;
}

std::vector<PseudorangeValue> readTrueErrors(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RecordingError(path, 0, "cannot be opened for reading");
  CsvTableReader table(in, path, {"time_ns", "system", "prn", "error_m"}, {}, 65536);
  std::vector<PseudorangeValue> out;
  while (table.next()) {
    PseudorangeValue v;
    v.time = table.integer("time_ns", 0);
    const std::string_view s = table.cell("system");
    const auto system = s.size() == 1 ? systemFromLetter(s[0]) : std::nullopt;
    if (!system) table.failAt("system", fmt::format("{} is not G, R, E or C", quoteField(s)));
    v.system = *system;
    const std::int64_t prn = table.integer("prn", 1);
    if (prn > 255) table.failAt("prn", fmt::format("{} is above 255", prn));
    v.prn = static_cast<int>(prn);
    v.value = table.real("error_m");
    out.push_back(v);
  }
  return out;
}

void writeTrueErrors(const std::vector<PseudorangeValue>& errors, std::ostream& out) {
  out << "time_ns,system,prn,error_m\n";
  for (const PseudorangeValue& e : errors)
    out << fmt::format("{},{},{},{}\n", e.time, systemLetter(e.system), e.prn, e.value);
}

}  // namespace canyon
