#pragma once
// Robust error models applied to a factor's whitened residual norm s (in sigma units), solved by
// iteratively reweighted least squares: the factor's weight w(s) scales its information.
#include <cmath>
#include <optional>
#include <string>
#include <string_view>

namespace canyon {

enum class LossKind { None, Huber, Cauchy };

struct RobustLoss {
  LossKind kind = LossKind::None;
  double scale = 1.345;  // in sigma units; 1.345 is Huber's 95%-efficiency constant

  // IRLS weight at whitened residual norm s.
  double weight(double s) const {
    switch (kind) {
      case LossKind::Huber: return s <= scale ? 1.0 : scale / s;
      case LossKind::Cauchy: return 1.0 / (1.0 + (s / scale) * (s / scale));
      case LossKind::None: break;
    }
    return 1.0;
  }
  // rho(s^2)/2, the cost this loss assigns to a whitened residual of norm s.
  double cost(double s) const {
    switch (kind) {
      case LossKind::Huber: return s <= scale ? 0.5 * s * s : scale * (s - 0.5 * scale);
      case LossKind::Cauchy: return 0.5 * scale * scale * std::log1p((s / scale) * (s / scale));
      case LossKind::None: break;
    }
    return 0.5 * s * s;
  }
};

std::string_view lossName(LossKind k);
std::optional<LossKind> parseLossKind(std::string_view name);

}  // namespace canyon
