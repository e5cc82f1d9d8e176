#include "solver/gnss/spp.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <cmath>
#include <set>
#include <tuple>
#include <utility>

#include "solver/geodesy.h"
#include "solver/gnss/pseudorange_model.h"

namespace canyon {
namespace {

// Elevations computed from an iterate farther than this from the ellipsoid are meaningless (the
// first iterations start at the Earth's centre): such observations get unit weight.
constexpr double kNearSurfaceHeight = 1000e3;  // m
// Relative eigenvalue floor of the normal matrix below which the geometry counts as singular.
constexpr double kMinRelativeEigenvalue = 1e-12;

// The unknowns: position, then one clock column per constellation present, in system order.
struct Unknowns {
  std::array<int, kNumSystems> clock_column{};
  int size = 3;
};

Unknowns layoutFor(const PseudorangeEpoch& epoch, const std::vector<int>& used) {
  Unknowns u;
  u.clock_column.fill(-1);
  std::array<bool, kNumSystems> present{};
  for (int i : used) present[index(epoch.observations[i].system)] = true;
  for (int s = 0; s < kNumSystems; ++s) {
    if (present[s]) u.clock_column[s] = u.size++;
  }
  return u;
}

// The linearised, weighted system at one iterate.
struct Linearisation {
  Eigen::MatrixXd h;        // n x unknowns
  Eigen::VectorXd residual; // measured - predicted
  Eigen::VectorXd weight;   // 1 / sigma^2
};

Linearisation linearise(const PseudorangeEpoch& epoch, const std::vector<int>& used, const Unknowns& u,
                        const Eigen::VectorXd& x, const ElevationCn0Weighting& weighting) {
  const int n = static_cast<int>(used.size());
  Linearisation lin{Eigen::MatrixXd::Zero(n, u.size), Eigen::VectorXd::Zero(n), Eigen::VectorXd::Ones(n)};
  const Vec3 rx = x.head<3>();
  const bool near_surface = std::abs(ecefToGeodetic(rx).height) < kNearSurfaceHeight;
  for (int k = 0; k < n; ++k) {
    const SatelliteObservation& obs = epoch.observations[used[k]];
    const int column = u.clock_column[index(obs.system)];
    const RangePrediction p = predictRange(obs.sat_position, rx);
    lin.h.block<1, 3>(k, 0) = p.gradient.transpose();
    lin.h(k, column) = 1.0;
    lin.residual(k) = correctedPseudorange(obs) - p.range - x(column);
    const bool has_elevation = obs.elevation != 0;
    if (has_elevation || near_surface) {
      const double el = has_elevation ? obs.elevation : lookAngles(rx, obs.sat_position).elevation;
      lin.weight(k) = 1.0 / pseudorangeVariance(el, obs.cn0, weighting);
    } else {
      lin.weight(k) = 1.0 / (weighting.sigma0 * weighting.sigma0);
    }
  }
  return lin;
}

// (H^T W H)^-1 when the geometry is not singular.
std::optional<Eigen::MatrixXd> invertNormal(const Linearisation& lin) {
  const Eigen::MatrixXd normal = lin.h.transpose() * lin.weight.asDiagonal() * lin.h;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(normal);
  if (eig.info() != Eigen::Success) return std::nullopt;
  const Eigen::VectorXd values = eig.eigenvalues();
  if (!(values(0) > kMinRelativeEigenvalue * values(values.size() - 1))) return std::nullopt;
  return eig.eigenvectors() * values.cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
}

struct Fit {
  Eigen::VectorXd x;
  Unknowns unknowns;
  int iterations = 0;
};

// Gauss-Newton from `start` over the observations in `used`; a reason string on failure.
std::pair<std::optional<Fit>, std::string> gaussNewton(const PseudorangeEpoch& epoch, const std::vector<int>& used,
                                                       const Vec3& start, const SppOptions& options) {
  Fit fit;
  fit.unknowns = layoutFor(epoch, used);
  const int n = static_cast<int>(used.size());
  if (n < fit.unknowns.size) {
    return {std::nullopt, fmt::format("{} usable observations for {} unknowns (position and {} clock(s)); "
                                      "need at least {}", n, fit.unknowns.size, fit.unknowns.size - 3,
                                      fit.unknowns.size)};
  }
  fit.x = Eigen::VectorXd::Zero(fit.unknowns.size);
  fit.x.head<3>() = start;
  double last_step = 0;
  for (int it = 1; it <= options.max_iterations; ++it) {
    const Linearisation lin = linearise(epoch, used, fit.unknowns, fit.x, options.weighting);
    const auto inverse = invertNormal(lin);
    if (!inverse) return {std::nullopt, fmt::format("singular geometry at iteration {}", it)};
    const Eigen::VectorXd step = *inverse * (lin.h.transpose() * lin.weight.asDiagonal() * lin.residual);
    if (!step.allFinite()) return {std::nullopt, fmt::format("non-finite update at iteration {}", it)};
    fit.x += step;
    fit.iterations = it;
    last_step = step.norm();
    if (last_step < options.convergence_m) return {fit, {}};
  }
  return {std::nullopt, fmt::format("no convergence after {} iterations (last update {:.3g} m)",
                                    options.max_iterations, last_step)};
}

std::optional<std::string> optionsProblem(const SppOptions& o) {
  if (o.max_iterations < 1) return fmt::format("max_iterations {} must be at least 1", o.max_iterations);
  if (!(o.convergence_m > 0)) return fmt::format("convergence_m {} must be positive", o.convergence_m);
  if (!(o.elevation_mask >= 0 && o.elevation_mask < M_PI / 2)) {
    return fmt::format("elevation_mask {} rad must be in [0, pi/2)", o.elevation_mask);
  }
  if (o.initial_position && !o.initial_position->allFinite()) return std::string("initial_position is not finite");
  return weightingProblem(o.weighting);
}

}  // namespace

OrRefusal<SppSolution> solveSpp(const PseudorangeEpoch& epoch, const SppOptions& options) {
  const auto refuse = [&](RefusalCode code, const std::string& reason) -> OrRefusal<SppSolution> {
    return Refusal{code, fmt::format("SPP at {:.3f} s: {}", toSeconds(epoch.time), reason)};
  };
  // Well-formed input the least-squares fit cannot solve.
  const auto fail = [&](const std::string& reason) { return refuse(RefusalCode::RejectedByModel, reason); };
  if (auto problem = optionsProblem(options)) return refuse(RefusalCode::InvalidValue, "invalid options: " + *problem);

  std::set<std::pair<int, int>> seen;
  for (size_t i = 0; i < epoch.observations.size(); ++i) {
    const SatelliteObservation& obs = epoch.observations[i];
    if (auto problem = observationProblem(obs))
      return refuse(RefusalCode::InvalidValue, fmt::format("observation {}: {}", i, *problem));
    if (!seen.insert({index(obs.system), obs.prn}).second) {
      return refuse(RefusalCode::Duplicate, fmt::format("observation {}: duplicate satellite {}", i, satelliteLabel(obs)));
    }
  }

  // Observations that carry an elevation are masked at once; the others after the first fix.
  const bool masking = options.elevation_mask > 0;
  std::vector<int> used;
  for (int i = 0; i < static_cast<int>(epoch.observations.size()); ++i) {
    const double el = epoch.observations[i].elevation;
    if (!(masking && el != 0 && el < options.elevation_mask)) used.push_back(i);
  }
  auto [fit, reason] = gaussNewton(epoch, used, options.initial_position.value_or(Vec3::Zero()), options);
  if (!fit) return fail(reason);
  int iterations = fit->iterations;

  if (masking) {
    std::vector<int> above;
    for (int i : used) {
      const SatelliteObservation& obs = epoch.observations[i];
      const double el = obs.elevation != 0 ? obs.elevation : lookAngles(fit->x.head<3>(), obs.sat_position).elevation;
      if (el >= options.elevation_mask) above.push_back(i);
    }
    if (above.size() != used.size()) {
      used = std::move(above);
      std::tie(fit, reason) = gaussNewton(epoch, used, fit->x.head<3>(), options);
      if (!fit) return fail("after the elevation mask: " + reason);
      iterations += fit->iterations;
    }
  }

  // Covariance, residuals and DOP at the converged state.
  const Linearisation lin = linearise(epoch, used, fit->unknowns, fit->x, options.weighting);
  const auto inverse = invertNormal(lin);
  if (!inverse) return fail("singular geometry at the solution");

  SppSolution s;
  s.time = epoch.time;
  s.position = fit->x.head<3>();
  for (int sys = 0; sys < kNumSystems; ++sys) {
    const int column = fit->unknowns.clock_column[sys];
    s.system_present[sys] = column >= 0;
    if (column >= 0) s.clock_bias[sys] = fit->x(column);
  }
  s.position_covariance = inverse->topLeftCorner<3, 3>();
  std::vector<SatelliteObservation> used_obs;
  for (int i : used) used_obs.push_back(epoch.observations[i]);
  s.dop = computeDop(s.position, used_obs);
  s.num_used = static_cast<int>(used.size());
  s.iterations = iterations;
  s.residual_rms = std::sqrt(lin.weight.dot(lin.residual.cwiseAbs2()) / lin.weight.sum());
  s.used = used;
  s.residuals.assign(lin.residual.data(), lin.residual.data() + lin.residual.size());
  if (!s.position.allFinite() || !s.position_covariance.allFinite()) return fail("non-finite solution");
  return s;
}

PositionFix toPositionFix(const SppSolution& s) {
  PositionFix fix;
  fix.time = s.time;
  fix.position = s.position;
  fix.covariance = s.position_covariance;
  fix.hdop = s.dop.valid ? s.dop.hdop : 0.0;
  fix.num_satellites = s.num_used;
  return fix;
}

}  // namespace canyon
