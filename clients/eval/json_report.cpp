#include "clients/eval/json_report.h"

#include <fmt/format.h>

#include <cmath>

namespace canyon {
namespace {

std::string str(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20) {
      out += fmt::format("\\u{:04x}", u);
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string num(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "null"; }

std::string window(const Window& w) { return w.isBatch() ? str("batch") : num(w.seconds()); }

std::string column(const ComparisonColumn& c) {
  return fmt::format(
      "{{\"label\": {}, \"epochs\": {}, \"mean_m\": {}, \"std_m\": {}, \"rms_m\": {}, \"p95_m\": {}, \"max_m\": {}, "
      "\"used_time_s\": {}}}",
      str(c.label), c.stats.count, num(c.stats.mean), num(c.stats.std), num(c.stats.rms), num(c.stats.p95),
      num(c.stats.max), num(c.seconds));
}

template <typename T, typename F>
std::string list(const std::vector<T>& items, F each, const std::string& indent) {
  if (items.empty()) return "[]";
  std::string out = "[\n";
  for (std::size_t i = 0; i < items.size(); ++i)
    out += indent + "  " + each(items[i]) + (i + 1 < items.size() ? ",\n" : "\n");
  return out + indent + "]";
}

std::string mixture(const ResidualMixture& m, GpsNanos origin) {
  std::string components = "[";
  for (std::size_t j = 0; j < m.fit.components.size(); ++j) {
    const GaussianComponent& c = m.fit.components[j];
    components += fmt::format("{}{{\"weight\": {}, \"mean_m\": {}, \"sigma_m\": {}}}", j ? ", " : "", num(c.weight),
                              num(c.mean), num(c.sigma));
  }
  components += "]";
  return fmt::format(
      "{{\"source\": {}, \"system\": {}, \"window_s\": {}, \"start_s\": {}, \"end_s\": {}, \"samples\": {}, "
      "\"converged\": {}, \"iterations\": {}, \"note\": {}, \"components\": {}}}",
      str(m.source), str(systemName(m.system)), num(m.window_s), num(secondsBetween(origin, m.start)),
      num(secondsBetween(origin, m.end)), m.fit.samples, m.fit.converged ? "true" : "false", m.fit.iterations,
      str(m.fit.note), components);
}

}  // namespace

std::string jsonReport(const EvalReport& r) {
  std::string out = "{\n";
  out += fmt::format("  \"truth\": {},\n", str(r.truth_path));
  out += fmt::format("  \"time_origin_ns\": {},\n", r.time_origin);
  if (r.table2) {
    out += fmt::format("  \"recording\": {},\n  \"vehicle_id\": {},\n", str(r.recording.value_or("")), str(r.vehicle_id));
    out += "  \"realtime\": " + list(r.table2->realtime, column, "  ") + ",\n";
    out += "  \"smoothed_fgo\": " + list(r.table2->smoothed, column, "  ") + ",\n";
  }
  if (r.sweep_estimator) {
    out += fmt::format("  \"sweep\": {{\n    \"estimator\": {},\n", str(estimatorName(*r.sweep_estimator)));
    out += "    \"columns\": " +
           list(r.sweep,
                [](const SweepColumn& c) {
                  return fmt::format("{{\"recording\": {}, \"window_s\": {}, \"realtime\": {}, \"smoothed\": {}}}",
                                     str(c.directory), window(c.window), column(c.realtime), column(c.smoothed));
                },
                "    ") +
           "\n  },\n";
  }
  std::vector<std::pair<std::string, const ResidualMixture*>> panels;
  for (const MixtureFigure& f : r.mixtures)
    for (const ResidualMixture& m : f.panels) panels.push_back({f.id, &m});
  out += "  \"mixtures\": " +
         list(panels,
              [&](const auto& p) {
                return fmt::format("{{\"figure\": {}, \"fit\": {}}}", str(p.first), mixture(*p.second, r.time_origin));
              },
              "  ") +
         ",\n";
  out += "  \"plots\": " + list(r.plots, [](const std::string& p) { return str(p); }, "  ") + "\n";
  return out + "}\n";
}

}  // namespace canyon
