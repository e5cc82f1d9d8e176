#pragma once
// A recording: what an estimation run published, as rows of three tables (docs/recording-format.md).
//   estimates: one row per real-time estimate (newest state at each epoch) and per final state
//              (a state leaving an FGO window, or held at the end);
//   residuals: one row per satellite (tight coupling) or per ECEF axis (loose coupling) and epoch;
//   status:    snapshots of each estimator's window, counts and latencies.
// canyon-record writes recordings from the server's topics, canyon-offline --record from an
// offline run; canyon-eval reads either. In memory a window is a Window (none for a filter); in the
// file's window_s column batch is -1 and a filter's none is 0.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "solver/estimation/estimator.h"
#include "solver/geodesy.h"
#include "solver/measurements.h"
#include "solver/window.h"

namespace canyon {

enum class EstimateRowKind { RealTime, Final };
std::string_view estimateRowKindName(EstimateRowKind kind);  // "realtime", "final"
std::optional<EstimateRowKind> parseEstimateRowKind(std::string_view name);

// The strapdown INS's attitude and gyro bias of an estimate (empty columns without one).
struct RecordedAttitude {
  Eigen::Quaterniond body_to_ecef = Eigen::Quaterniond::Identity();  // R_EB, unit
  std::optional<Vec3> roll_pitch_yaw;     // rad, of R_LB at the position; written from body_to_ecef when absent
  std::optional<Vec3> attitude_variance;  // rad^2 on the body-frame tangent
  Vec3 gyro_bias = Vec3::Zero();          // rad/s, body frame
  std::optional<Vec3> gyro_bias_variance; // (rad/s)^2
};

struct RecordedEstimate {
  std::string vehicle_id;
  EstimatorKind estimator = EstimatorKind::EkfLc;
  EstimateRowKind kind = EstimateRowKind::RealTime;
  GpsNanos time = 0;
  Vec3 position = Vec3::Zero();                         // ECEF, m
  std::optional<Vec3> velocity;                         // ECEF, m/s
  std::optional<Geodetic> geodetic;                     // of position; written from it when absent
  std::array<std::optional<double>, kNumSystems> clock{};  // receiver clock bias per system, m
  std::optional<double> clock_drift;                    // m/s
  std::optional<Mat3> position_covariance;              // ECEF, m^2 (symmetric)
  std::optional<Window> window;                         // in force; none for a filter
  std::optional<RecordedAttitude> attitude;             // strapdown INS only
  bool adaptive_window = false;                         // window was chosen by the adaptive policy
  std::optional<std::uint32_t> degraded_reasons;        // realtime rows: degraded.h bits (0: not degraded)
};

// A residual row. system is nullopt for a loosely coupled axis (letter L in the file); prn is
// then the ECEF axis 0, 1, 2 (x, y, z).
struct RecordedResidual {
  std::string vehicle_id;
  EstimatorKind estimator = EstimatorKind::EkfTc;
  GpsNanos time = 0;
  std::optional<GnssSystem> system;
  int prn = 0;
  double residual = 0;             // m, measured minus predicted
  std::optional<double> sigma;     // m, the factor's standard deviation
  std::optional<double> weight;    // robust weight
};

struct RecordedStatus {
  std::string vehicle_id;
  GpsNanos time = 0;
  EstimatorKind estimator = EstimatorKind::EkfLc;
  std::optional<Window> window;               // in force; none for a filter
  std::optional<std::uint64_t> states, factors;
  std::optional<std::uint64_t> received_imu, received_gnss, received_fix, rejected;
  std::optional<double> latency_p50_us, latency_p99_us;
  std::optional<std::uint64_t> memory_bytes;
  std::optional<double> processing_s;         // cumulative processing time of this estimator
};

struct Recording {
  std::vector<RecordedEstimate> estimates;
  std::vector<RecordedResidual> residuals;
  std::vector<RecordedStatus> status;
};

// File names and the columns of each table, in the order the writer writes them.
inline constexpr std::string_view kEstimatesFile = "estimates.csv";
inline constexpr std::string_view kResidualsFile = "residuals.csv";
inline constexpr std::string_view kStatusFile = "status.csv";
const std::vector<std::string_view>& estimateColumns();
const std::vector<std::string_view>& residualColumns();
const std::vector<std::string_view>& statusColumns();
// The attitude columns' cells of a row in estimateColumns() order (qw .. bg_var_z), all empty
// without an attitude; roll, pitch and yaw from the quaternion when the row has none. Both
// writers (CSV, SQLite) write these.
std::vector<std::optional<double>> attitudeCells(const RecordedEstimate& e);
// Columns a reader accepts when missing (they were added after the first version of the format).
bool isOptionalColumn(std::string_view table_file, std::string_view column);

// Roll, pitch and yaw (rad) of R_EB in the local ENU frame at `position` (ins::localAngles).
Vec3 rollPitchYawOf(const Eigen::Quaterniond& body_to_ecef, const Vec3& position);

// The file's window_s value: -1 for batch, 0 for a filter's none, otherwise seconds.
double windowToFile(const std::optional<Window>& window);

// Why a row could not be written or read back as it is (nullopt: it is valid). The reader and
// the writer share these checks, so whatever the writer writes reads back.
std::optional<std::string> problemWith(const RecordedEstimate& e);
std::optional<std::string> problemWith(const RecordedResidual& r);
std::optional<std::string> problemWith(const RecordedStatus& s);

}  // namespace canyon
