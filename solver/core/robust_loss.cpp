#include "solver/core/robust_loss.h"

#include <limits>

namespace canyon {
namespace {

// The max-mixture's component at e: the one of least 0.5 z^2 - log(weight / sigma).
struct Selected {
  const GaussianComponent* component = nullptr;
  double cost = 0;      // 0.5 z^2 - log(weight / sigma) of it
  double best_log = 0;  // max over components of log(weight / sigma): the cost's floor
};

Selected select(const std::vector<GaussianComponent>& components, double e) {
  Selected out;
  out.cost = std::numeric_limits<double>::infinity();
  out.best_log = -std::numeric_limits<double>::infinity();
  for (const GaussianComponent& c : components) {
    const double z = (e - c.mean) / c.sigma;
    const double log_height = std::log(c.weight / c.sigma);
    const double cost = 0.5 * z * z - log_height;
    out.best_log = std::max(out.best_log, log_height);
    if (cost < out.cost) {
      out.cost = cost;
      out.component = &c;
    }
  }
  return out;
}

}  // namespace

RobustWeighting RobustLoss::weighting(double s) const {
  switch (kind) {
    case LossKind::Huber: return {s <= scale ? 1.0 : scale / s, 0.0};
    case LossKind::Cauchy: return {1.0 / (1.0 + (s / scale) * (s / scale)), 0.0};
    case LossKind::Mixture: {
      if (!mixture || mixture->empty()) break;
      const GaussianComponent& c = *select(*mixture, s).component;
      return {1.0 / (c.sigma * c.sigma), c.mean};
    }
    case LossKind::None: break;
  }
  return {};
}

double RobustLoss::cost(double s) const {
  switch (kind) {
    case LossKind::Huber: return s <= scale ? 0.5 * s * s : scale * (s - 0.5 * scale);
    case LossKind::Cauchy: return 0.5 * scale * scale * std::log1p((s / scale) * (s / scale));
    case LossKind::Mixture: {
      if (!mixture || mixture->empty()) break;
      const Selected best = select(*mixture, s);
      return best.cost + best.best_log;
    }
    case LossKind::None: break;
  }
  return 0.5 * s * s;
}

RobustLoss RobustLoss::widened(double factor) const {
  RobustLoss out = *this;
  out.scale *= factor;
  if (kind == LossKind::Mixture && mixture) {
    auto wide = std::make_shared<std::vector<GaussianComponent>>(*mixture);
    for (GaussianComponent& c : *wide) c.sigma *= factor;
    out.mixture = std::move(wide);
  }
  return out;
}

std::string_view lossName(LossKind k) {
  switch (k) {
    case LossKind::Huber: return "huber";
    case LossKind::Cauchy: return "cauchy";
    case LossKind::Mixture: return "mixture";
    case LossKind::None: break;
  }
  return "none";
}

std::optional<LossKind> parseLossKind(std::string_view name) {
  if (name == "none") return LossKind::None;
  if (name == "huber") return LossKind::Huber;
  if (name == "cauchy") return LossKind::Cauchy;
  if (name == "mixture") return LossKind::Mixture;
  return std::nullopt;
}

}  // namespace canyon
