#include "solver/core/robust_loss.h"

namespace canyon {

std::string_view lossName(LossKind k) {
  switch (k) {
    case LossKind::Huber: return "huber";
    case LossKind::Cauchy: return "cauchy";
    case LossKind::None: break;
  }
  return "none";
}

std::optional<LossKind> parseLossKind(std::string_view name) {
  if (name == "none") return LossKind::None;
  if (name == "huber") return LossKind::Huber;
  if (name == "cauchy") return LossKind::Cauchy;
  return std::nullopt;
}

}  // namespace canyon
