#include "server/vehicle_session.h"

#include <fmt/format.h>

#include "solver/estimation/fgo_estimator.h"
#include "solver/stopwatch.h"

namespace canyon {
bool EpochOutcome::usedByAny() const {
  for (const EstimatorOutcome& e : estimators)
    if (e.result.accepted()) return true;
  return false;
}

VehicleSession::VehicleSession(std::string vehicle_id, SessionOptions options)
    : id_(std::move(vehicle_id)), options_(std::move(options)), aligner_(options_.alignment) {
  for (EstimatorKind kind : kAllEstimators) {
    Slot& s = slot(kind);
    s.latency = LatencyWindow(options_.latency_samples);
    s.cpu = LatencyWindow(options_.latency_samples);
    if (!isFactorGraph(kind)) continue;
    s.window.emplace(options_.estimator.smoother.window);
    if (options_.window.adaptive) s.window->setAdaptive(options_.window.adaptive_window);
  }
  for (EstimatorKind kind : options_.estimators) start(kind);
}

void VehicleSession::start(EstimatorKind kind) {
  Slot& s = slot(kind);
  EstimatorOptions options = options_.estimator;
  options.imu_noise = options_.estimator.imuNoiseFor(id_);  // imu.vehicle_noise: this vehicle's IMU
  s.estimator = Estimator::create(kind, options);
  s.aligned_since.reset();
  if (s.window) {
    s.window->restart();
    s.window->applyTo(*s.estimator);
  }
}

void VehicleSession::retire(EstimatorKind kind) {
  const Slot& s = slot(kind);
  if (!s.estimator || !isFactorGraph(kind)) return;
  const std::uint8_t mask = couplingOf(kind) == Coupling::Tight ? systems_seen_ : std::uint8_t{0};
  RetiredWindow r{kind, s.window->window(), mask, s.estimator->heldStates()};  // a factor graph always has one
  if (!r.states.empty()) retired_.push_back(std::move(r));
}

std::vector<RetiredWindow> VehicleSession::takeRetired() {
  std::vector<RetiredWindow> out;
  out.swap(retired_);
  return out;
}

std::vector<RetiredWindow> VehicleSession::finish() {
  for (EstimatorKind kind : kAllEstimators) {
    retire(kind);
    slot(kind).estimator.reset();
  }
  return takeRetired();
}

std::optional<Refusal> VehicleSession::addImu(const SequencedImu& imu, WallClock::time_point now) {
  return aligner_.addImu(imu, now);
}

std::optional<Refusal> VehicleSession::addOdometry(const SequencedOdometry& odometry, WallClock::time_point now) {
  return aligner_.addOdometry(odometry, now);
}

std::optional<Refusal> VehicleSession::addEpoch(GnssEpoch epoch, WallClock::time_point now) {
  return aligner_.addEpoch(std::move(epoch), now);
}

SessionStep VehicleSession::step(WallClock::time_point now, bool holds_may_expire, bool flush) {
  std::vector<AlignedSample> released;
  aligner_.release(now, holds_may_expire, flush, released);
  SessionStep step;
  for (const AlignedSample& item : released) {
    if (journal_) journal_->append(id_, item);
    if (const auto* imu = std::get_if<SequencedImu>(&item)) {
      feedImu(*imu, step);
    } else if (const auto* odometry = std::get_if<SequencedOdometry>(&item)) {
      feedOdometry(*odometry, step);
    } else {
      feedEpoch(std::get<GnssEpoch>(item), step);
    }
  }
  return step;
}

SessionStep VehicleSession::replay(const JournalEntry& entry) {
  SessionStep step;
  if (const auto* imu = std::get_if<SequencedImu>(&entry)) {
    aligner_.noteReplayed(*imu);
    feedImu(*imu, step);
  } else if (const auto* odometry = std::get_if<SequencedOdometry>(&entry)) {
    aligner_.noteReplayed(*odometry);
    feedOdometry(*odometry, step);
  } else if (const auto* epoch = std::get_if<GnssEpoch>(&entry)) {
    aligner_.noteReplayed(*epoch);
    feedEpoch(*epoch, step);
  } else if (const auto* order = std::get_if<ControlOrder>(&entry)) {
    control(*order);
  }
  return step;
}

template <class Add>
std::optional<std::string> VehicleSession::feedAll(Add add) {
  std::optional<std::string> refused;
  for (EstimatorKind kind : kAllEstimators) {
    Slot& s = slot(kind);
    if (!s.estimator) continue;
    const std::optional<Refusal> refusal = add(*s.estimator);
    if (refusal && !refused) refused = fmt::format("{}: {}", estimatorName(kind), refusal->reason);
  }
  return refused;
}

void VehicleSession::feedImu(const SequencedImu& imu, SessionStep& step) {
  const auto refused = feedAll([&](Estimator& e) { return e.addImu(imu.sample); });
  if (refused) {
    step.imu_rejections.push_back({imu.seq, imu.sample.time, {RefusalCode::RejectedByModel, *refused}});
  }
}

void VehicleSession::feedOdometry(const SequencedOdometry& odometry, SessionStep& step) {
  const auto refused = feedAll([&](Estimator& e) { return e.addOdometry(odometry.sample); });
  if (refused) {
    step.odometry_rejections.push_back({odometry.seq, odometry.sample.time, {RefusalCode::RejectedByModel, *refused}});
  }
}

void VehicleSession::feedEpoch(const GnssEpoch& epoch, SessionStep& step) {
  EpochOutcome outcome;
  outcome.source = epoch.source();
  outcome.seq = epoch.seq;
  outcome.time = epoch.time();
  const Coupling wanted = outcome.source == GnssSource::Pseudoranges ? Coupling::Tight : Coupling::Loose;
  if (const auto* pr = std::get_if<PseudorangeEpoch>(&epoch.data)) {
    for (const SatelliteObservation& o : pr->observations) systems_seen_ |= static_cast<std::uint8_t>(1u << index(o.system));
  }
  for (EstimatorKind kind : kAllEstimators) {
    Slot& s = slot(kind);
    if (!s.estimator || couplingOf(kind) != wanted) continue;
    EstimatorOutcome e;
    e.kind = kind;
    if (s.window) {
      e.window = s.window->window();
      e.adaptive_window = s.window->adaptiveBounds().has_value();
    }
    // Wall and CPU time over the same span, the whole call (the IMU since the previous epoch
    // included), so that wall minus CPU is the time the thread waited for a core.
    const UpdateStopwatch watch;
    if (const auto* pr = std::get_if<PseudorangeEpoch>(&epoch.data)) {
      e.result = s.estimator->addPseudoranges(*pr);
    } else {
      e.result = s.estimator->addFix(std::get<PositionFix>(epoch.data));
    }
    const double wall_s = watch.wallSeconds(), cpu_s = watch.cpuSeconds();
    if (e.result.accepted()) {
      ++s.updates;
      s.latency.add(wall_s);
      s.cpu.add(cpu_s);
      if (e.result.aligned && !s.aligned_since) s.aligned_since = e.result.time;
    }
    if (s.window) s.window->afterEpoch(e.result, *s.estimator);  // the window of its next update
    outcome.estimators.push_back(std::move(e));
  }
  if (outcome.time > newest_epoch_time_) newest_epoch_time_ = outcome.time;
  step.epochs.push_back(std::move(outcome));
}

std::optional<Window> VehicleSession::window(EstimatorKind kind) const {
  const Slot& s = slot(kind);
  if (!s.window) return std::nullopt;
  return s.window->window();
}

const Estimator* VehicleSession::estimator(EstimatorKind kind) const { return slot(kind).estimator.get(); }

ControlOutcome VehicleSession::describe(std::optional<EstimatorKind> kind) const {
  ControlOutcome out;
  out.ok = true;
  const auto windowOf = [&](EstimatorKind k) {
    if (const auto& policy = slot(k).window) {
      out.window = policy->window();
      out.adaptive = policy->adaptiveBounds();
    }
  };
  if (kind) {
    windowOf(*kind);
    out.enabled = slot(*kind).estimator != nullptr;
    return out;
  }
  // All four: the window of the factor graphs (fgo-tc's when they differ), enabled if any is.
  windowOf(EstimatorKind::FgoTc);
  for (EstimatorKind k : kAllEstimators) out.enabled = out.enabled || slot(k).estimator != nullptr;
  return out;
}

ControlOutcome VehicleSession::control(const ControlOrder& order) {
  auto refuse = [&](std::string reason) {
    ControlOutcome out = describe(order.estimator);
    out.ok = false;
    out.reason = std::move(reason);
    return out;
  };
  std::vector<EstimatorKind> targets;
  if (order.estimator) {
    targets.push_back(*order.estimator);
  } else {
    targets.assign(std::begin(kAllEstimators), std::end(kAllEstimators));
  }
  const bool changes_state = order.command != ControlCommand::GetWindow && order.command != ControlCommand::GetProgress;
  if (journal_ && changes_state) journal_->append(id_, order);
  switch (order.command) {
    case ControlCommand::GetWindow:
    case ControlCommand::GetProgress:
      break;
    case ControlCommand::SetWindow: {
      if (!order.window && !order.adaptive) return refuse("set_window without a window (seconds, batch or adaptive)");
      if (order.estimator && !isFactorGraph(*order.estimator))
        return refuse(fmt::format("{} is a filter: it has no window", estimatorName(*order.estimator)));
      if (order.adaptive)
        if (const auto problem = order.adaptive->problem()) return refuse("adaptive window: " + *problem);
      for (EstimatorKind k : targets) {
        Slot& s = slot(k);
        if (!s.window) continue;
        if (order.adaptive) s.window->setAdaptive(*order.adaptive);
        else s.window->setFixed(*order.window);
        // Takes effect at the estimator's next update, i.e. before the next epoch.
        if (s.estimator) s.window->applyTo(*s.estimator);
      }
      break;
    }
    case ControlCommand::Enable:
      for (EstimatorKind k : targets)
        if (!slot(k).estimator) start(k);
      break;
    case ControlCommand::Disable:
      for (EstimatorKind k : targets) {
        retire(k);
        slot(k).estimator.reset();
      }
      break;
    case ControlCommand::Reset:
      for (EstimatorKind k : targets)
        if (slot(k).estimator) {
          retire(k);
          start(k);
        }
      if (!order.estimator) {
        // The whole vehicle starts over: the stream may begin again at any time.
        aligner_.reset();
        newest_epoch_time_ = 0;
        systems_seen_ = 0;
      }
      break;
  }
  return describe(order.estimator);
}

std::vector<EstimatorState> VehicleSession::estimatorStates() const {
  std::vector<EstimatorState> out;
  for (EstimatorKind kind : kAllEstimators) {
    const Slot& s = slot(kind);
    EstimatorState st;
    st.kind = kind;
    st.enabled = s.estimator != nullptr;
    if (s.window) {
      st.window = s.window->window();
      st.adaptive = s.window->adaptiveBounds();
    }
    st.updates = s.updates;
    st.latency_p50_s = s.latency.percentile(50);
    st.latency_p99_s = s.latency.percentile(99);
    st.latency_max_s = s.latency.max();
    st.cpu_p50_s = s.cpu.percentile(50);
    st.cpu_p99_s = s.cpu.percentile(99);
    st.cpu_max_s = s.cpu.max();
    st.strapdown = s.estimator && s.estimator->strapdown();
    st.aligned_since = s.aligned_since;
    if (const auto* fgo = dynamic_cast<const FgoEstimator*>(s.estimator.get())) {
      st.states = fgo->smoother().activeKeys().size();
      st.factors = fgo->smoother().activeFactorCount();
    } else if (s.estimator) {
      st.states = s.estimator->heldStates().size();
    }
    out.push_back(st);
  }
  return out;
}

}  // namespace canyon
