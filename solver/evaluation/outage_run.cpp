#include "solver/evaluation/outage_run.h"

#include <fmt/format.h>

#include <stdexcept>
#include <variant>

#include "solver/evaluation/error_statistics.h"

namespace canyon {
namespace {

bool isGnss(const LogRecord& r) {
  return std::holds_alternative<PseudorangeEpoch>(r) || std::holds_alternative<PositionFix>(r);
}

}  // namespace

OutageRun runWithOutages(EstimatorKind kind, const EstimatorOptions& options, const std::vector<LogRecord>& records,
                         const std::vector<Outage>& outages) {
  for (std::size_t k = 0; k < outages.size(); ++k) {
    if (outages[k].end <= outages[k].start)
      throw std::invalid_argument(fmt::format("outage {}: its end is not after its start", k));
    if (k > 0 && outages[k].start < outages[k - 1].end)
      throw std::invalid_argument(fmt::format("outage {}: starts before outage {} ends", k, k - 1));
  }
  const std::unique_ptr<Estimator> e = Estimator::create(kind, options);
  OutageRun run;
  std::vector<GroundTruth> truth;
  for (const Outage& o : outages) run.outages.push_back({o, std::nullopt, std::nullopt});
  std::size_t next = 0;  // the first outage not yet ended
  const auto keep = [&](EpochResult r) { (r.accepted() ? run.accepted : run.refused).push_back(std::move(r)); };
  for (const LogRecord& r : records) {
    if (const auto* t = std::get_if<GroundTruth>(&r)) truth.push_back(*t);
    if (const auto* s = std::get_if<ImuSample>(&r)) e->addImu(*s);
    if (!isGnss(r)) continue;
    const GpsNanos time = recordTime(r);
    while (next < outages.size() && time >= outages[next].end) {
      run.outages[next].predicted = e->predictedAt(outages[next].end);
      ++next;
    }
    if (next < outages.size() && time > outages[next].start) continue;  // withheld
    if (const auto* p = std::get_if<PseudorangeEpoch>(&r); p && couplingOf(kind) == Coupling::Tight)
      keep(e->addPseudoranges(*p));
    if (const auto* f = std::get_if<PositionFix>(&r); f && couplingOf(kind) == Coupling::Loose) keep(e->addFix(*f));
  }
  for (OutageResult& o : run.outages) {
    if (!o.predicted) continue;
    const auto errors = horizontalErrors({{o.outage.end, o.predicted->state.head<3>()}}, truth);
    if (!errors.empty()) o.horizontal_error = errors.front().horizontal;
  }
  return run;
}

std::vector<Outage> outageSchedule(const std::vector<LogRecord>& records, double length_s, double first_s,
                                   double spacing_s) {
  if (!(length_s > 0) || !(spacing_s > length_s))
    throw std::invalid_argument(fmt::format("outages of {} s every {} s: the length must be positive and the "
                                            "spacing longer than it", length_s, spacing_s));
  std::optional<GpsNanos> first, last;
  for (const LogRecord& r : records) {
    if (!isGnss(r)) continue;
    if (!first) first = recordTime(r);
    last = recordTime(r);
  }
  std::vector<Outage> out;
  if (!first) return out;
  for (double t = first_s; *first + fromSeconds(t + length_s) < *last; t += spacing_s)
    out.push_back({*first + fromSeconds(t), *first + fromSeconds(t + length_s)});
  return out;
}

}  // namespace canyon
