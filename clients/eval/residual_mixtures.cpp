#include "clients/eval/residual_mixtures.h"

#include <fmt/format.h>

#include <stdexcept>

namespace canyon {

std::vector<ResidualMixture> fitMixtures(const std::vector<PseudorangeValue>& values, const std::string& source,
                                         const MixtureRequest& request) {
  if (!(request.window_s > 0)) throw std::invalid_argument(fmt::format("residual window {} s is not > 0", request.window_s));
  if (request.bins < 1) throw std::invalid_argument(fmt::format("{} histogram bins (at least 1)", request.bins));
  const GpsNanos start = request.epoch - fromSeconds(request.window_s);
  std::vector<ResidualMixture> out;
  for (GnssSystem system : kAllSystems) {
    std::vector<double> x;
    for (const PseudorangeValue& v : values)
      if (v.system == system && v.time > start && v.time <= request.epoch) x.push_back(v.value);
    if (x.empty()) continue;
    ResidualMixture m;
    m.source = source;
    m.system = system;
    m.window_s = request.window_s;
    m.start = start;
    m.end = request.epoch;
    m.fit = fitGaussianMixture(x, request.fit);
    m.histogram = makeHistogram(x, request.bins);
    m.curve = mixtureCurve(m.fit.components, m.histogram);
    out.push_back(std::move(m));
  }
  return out;
}

std::string formatMixtures(const std::vector<ResidualMixture>& mixtures, GpsNanos time_origin) {
  std::string out;
  for (const ResidualMixture& m : mixtures) {
    out += fmt::format("{} {}: {} samples in the {:g} s up to t = {:.1f} s; {} components sorted by mean{}\n", 
                       systemName(m.system), m.source, m.fit.samples, m.window_s,
                       secondsBetween(time_origin, m.end), m.fit.components.size(),
                       m.fit.note.empty() ? "" : " (" + m.fit.note + ")");
    out += fmt::format("  {:>9} {:>8} {:>10} {:>10}\n", "component", "weight", "mean", "sigma");
    for (std::size_t j = 0; j < m.fit.components.size(); ++j) {
      const GaussianComponent& c = m.fit.components[j];
      out += fmt::format("  {:>9} {:>8.3f} {:>8.2f} m {:>8.2f} m\n", j + 1, c.weight, c.mean, c.sigma);
    }
  }
  return out;
}

}  // namespace canyon
