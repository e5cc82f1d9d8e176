#pragma once
// Every numeric option of the estimators, with the paper's values as defaults (Table 1, (11),
// (24), (29)). Process noise is given per sqrt(second): at the paper's 1 Hz the per-epoch sigmas
// equal the paper's. The YAML keys are the field names (see config/canyon.yaml).
#include <limits>
#include <map>
#include <string>

#include "solver/core/imu_integration.h"
#include "solver/core/robust_loss.h"
#include "solver/gnss/weighting.h"
#include "solver/core/alignment_options.h"
#include "solver/ins/imu_noise.h"
#include "solver/window.h"

namespace canyon {

struct ProcessNoise {
  double position_sigma = 0.3;         // m/sqrt(s), motion model (24)
  double accel_bias_sigma = 0.01;      // m/s^2/sqrt(s), bias random walk (24)
  double ins_velocity_sigma = 0.15;    // m/s/sqrt(s), INS factor (29)
  double no_imu_velocity_sigma = 1.0;  // m/s/sqrt(s), constant-velocity model when no IMU is usable
  double clock_sigma = 1.0;            // m/sqrt(s), receiver clock bias random walk
  double clock_drift_sigma = 0.5;      // m/s/sqrt(s), clock drift random walk
};

struct InitialUncertainty {
  double position_sigma = 30.0;     // m, around the first GNSS solution
  double velocity_sigma = 10.0;     // m/s, around zero
  double accel_bias_sigma = 0.1;    // m/s^2
  double clock_sigma = 100.0;       // m, around the first SPP clocks
  double absent_clock_sigma = 1000.0;  // m, for a constellation not seen at start
  double clock_drift_sigma = 100.0;    // m/s
};

// The self-tuning pseudorange error model (pseudorange_loss kind mixture; docs/models.md).
struct MixtureModelOptions {
  int max_components = 3;       // BIC chooses 1..max_components per constellation
  double fit_window_s = 60;     // s of residuals the mixture is fitted to
  int min_samples = 40;         // residuals of a constellation before the first fit (Gaussian until then)
  double min_sigma = 0.3;       // sigma units: floor on every component's sigma
  double core_min_share = 0.2;  // the core (zero-mean LOS) component holds at least this share
  int em_iterations = 200;      // EM iterations per fit and number of components
};

struct GnssNoise {
  double s_uere = 10.0;                  // m, user-equivalent range error of (11)
  bool use_fix_covariance = false;       // true: a fix's own covariance replaces (11) when present
  ElevationCn0Weighting pseudorange;     // (17) as a variance factor
  double min_elevation = 0.0;            // rad, pseudoranges below are not used
  RobustLoss pseudorange_loss;           // none by default, as in the paper
  MixtureModelOptions pseudorange_mixture;  // used when pseudorange_loss.kind is mixture
  RobustLoss fix_loss;
};

// The EKFs' front line against NLOS (docs/models.md, "Consistency checks"): the whitened
// innovations of an update are tested against chi-square at false_alarm; while the test fails and
// more than min_remaining measurements remain, the one with the largest normalised residual
// is excluded and the test repeated (RAIM-style, at most max_exclusions per epoch).
struct ConsistencyCheck {
  bool enabled = false;
  double false_alarm = 1e-3;  // probability that a consistent epoch fails the test
  int max_exclusions = 6;
  int min_remaining = 5;      // a position, a clock and one redundant measurement
};

// Vehicle odometry (docs/models.md, "Odometry"): each GNSS epoch takes the newest speed and the
// yaw rate integrated since the previous epoch.
struct OdometryOptions {
  bool enabled = true;               // false: odometry samples are accepted and ignored
  double max_age_s = 0.2;            // s, a speed older than this at an epoch is not used
  double max_gap_s = 0.5;            // s, a longer stretch without samples drops that interval's turn
  double min_speed = 1.0;            // m/s, below it the velocity has no usable direction (no yaw-rate factor)
  bool non_holonomic = false;        // constrain the vehicle's lateral and vertical velocity
  double non_holonomic_sigma = 0.1;  // m/s
};

enum class LinearSolverKind { Cholesky, QR };

// Reference: re-solve the window from scratch each epoch (WindowSmoother). Incremental: keep the
// factorisation across epochs and update it (IncrementalSmoother, solver/incremental/).
enum class SmootherBackend { Reference, Incremental };

// How a smoother iterates and factorises: every smoother option but the window. A smoother keeps
// these; its window lives in the Smoother base alone (Smoother::window(), setWindow()), because a
// client changes it at runtime and a second stored copy would go stale.
struct SmootherTuning {
  SmootherBackend backend = SmootherBackend::Incremental;
  int max_iterations = 10;           // Gauss-Newton / LM iterations per epoch
  bool levenberg_marquardt = true;   // false: plain Gauss-Newton
  double initial_lambda = 1e-5;      // LM damping, relative to diag(H)
  double step_tolerance = 1e-4;      // stop when max |dx| (m, m/s, ...) falls below
  LinearSolverKind linear_solver = LinearSolverKind::Cholesky;
  // Reference backend: true relinearises every factor at every iteration (Gauss-Newton as in the
  // paper); false keeps a factor's linearisation until one of its states moves more than
  // relinearize_threshold from where it was linearised, as the incremental backend does. With an
  // infinite threshold and one iteration, FGO over a 1 s window is exactly the EKF.
  bool relinearize_every_iteration = true;

  // Incremental backend only.
  // (docs/performance.md explains the defaults.)
  double relinearize_threshold = 1.0;  // a state is relinearised when max |x - x_lin| exceeds this (as iSAM2)
  int refactor_every = 500;            // updates between full refactorisations while states leave (memory reclaimed)
  double wildfire_threshold = 1e-5;    // back-substitution stops where the solution moves by less (0: full)
  double reweight_tolerance = 1e-4;    // relative change of a robust weight that re-enters its factor

  // Graduated non-convexity (both backends): a robust factor new in an update starts with its loss
  // widened by gnc_initial_widening (scale, or a mixture's sigmas), narrowed by gnc_step per
  // iteration down to the loss itself; the update cannot end converged before that.
  bool graduated_non_convexity = false;
  double gnc_initial_widening = 8.0;
  double gnc_step = 2.0;
};

struct SmootherOptions : SmootherTuning {
  Window window = Window::batch();   // states older than newest - window leave (the start value)
};

struct EstimatorOptions {
  ProcessNoise process;
  InitialUncertainty initial;
  GnssNoise gnss;
  ImuIntegrationOptions imu;
  bool use_imu = true;               // false: constant-velocity motion model only
  // Raw-IMU noise for the strapdown INS (imu.noise), and per vehicle id (imu.vehicle_noise).
  ins::ImuNoise imu_noise;
  std::map<std::string, ins::ImuNoise> vehicle_imu_noise;
  StrapdownAlignmentOptions alignment;  // imu.alignment: the strapdown INS's alignment
  const ins::ImuNoise& imuNoiseFor(const std::string& vehicle) const;
  ConsistencyCheck ekf_consistency;  // the EKFs' innovation test and exclusion
  OdometryOptions odometry;
  SmootherOptions smoother;
  double retention_s = 600.0;        // s of marginalised history kept so the window can grow back
};

// Reads a YAML config (all keys optional, unknown keys are an error naming the key); throws
// std::runtime_error with file, key and reason on bad input.
EstimatorOptions loadEstimatorOptions(const std::string& yaml_path);
EstimatorOptions parseEstimatorOptions(const std::string& yaml_text, const std::string& source_name);

}  // namespace canyon
