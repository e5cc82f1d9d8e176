#pragma once
// The paper's Figs. 10-12 as numbers: per constellation, the values (residuals or true errors)
// of the W seconds up to and including a chosen epoch, their histogram and a three-component
// Gaussian mixture fitted by EM, components sorted by mean.
#include <string>
#include <vector>

#include "clients/eval/residual_samples.h"
#include "solver/core/gaussian_mixture.h"
#include "solver/evaluation/histogram.h"

namespace canyon {

struct MixtureRequest {
  GpsNanos epoch = 0;          // the window ends here (inclusive)
  double window_s = 30;        // and starts just after epoch - window_s
  int bins = 40;               // histogram bins
  GaussianMixtureOptions fit;  // three components by default
};

struct ResidualMixture {
  std::string source;          // "fgo-tc residuals", "true errors"
  GnssSystem system = GnssSystem::GPS;
  double window_s = 0;
  GpsNanos start = 0, end = 0;  // (start, end]
  GaussianMixtureFit fit;
  Histogram histogram;
  std::vector<CurvePoint> curve;  // the fitted mixture in counts per bin
};

// One mixture per constellation with values in the window, in GPS, GLONASS, Galileo, BeiDou order
// (none when the window holds no values). Throws std::invalid_argument for window_s <= 0 or bins < 1.
std::vector<ResidualMixture> fitMixtures(const std::vector<PseudorangeValue>& values, const std::string& source,
                                         const MixtureRequest& request);

// The table inside the paper's figures: samples, then weight, mean and sigma of each component.
// Times are printed in seconds after `time_origin`.
std::string formatMixtures(const std::vector<ResidualMixture>& mixtures, GpsNanos time_origin);

}  // namespace canyon
