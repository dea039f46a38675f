// NLopt calibration of the ROM's physical parameters: a global stage followed by a local
// derivative-free stage in the unit cube of the parameter space, a budget in evaluations and
// seconds, the objective's history, and a local sensitivity / identifiability analysis from the
// Jacobian of the residuals (Eigen SVD).
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "calibration/objective.h"
#include "calibration/parameter_space.h"

namespace burrow::calibration {

struct OptimizerSpec {
  std::string global = "crs2";   ///< "crs2", "isres", "direct", "esch", or "none"
  std::string local = "bobyqa";  ///< "bobyqa", "sbplx", "neldermead", "cobyla", or "none"
  long global_evaluations = 600; ///< [-] budget of the global stage
  long local_evaluations = 300;  ///< [-] budget of the local stage
  double max_seconds = 600.0;    ///< [s] wall-time budget of the whole calibration
  unsigned seed = 1;             ///< NLopt's random seed (reproducible runs)
  double x_tolerance = 1e-4;     ///< [-] local stage stops when unit-cube steps fall below this
};

/// A calibration file (docs/calibration.md).
struct CalibrationSpec {
  std::string path;                        ///< the file
  std::string scene;                       ///< scene path (relative paths are relative to the file)
  std::vector<std::string> params_files;   ///< parameter files applied to the scene first
  std::string dataset;                     ///< dataset path ("" = the shipped study dataset)
  std::vector<double> gravities;           ///< [-] N the calibration fits
  std::vector<double> validate;            ///< [-] held-out N: predicted, not fitted
  GravitySettings gravity_settings;        ///< scene values that differ by gravity ([[gravity_setting]])
  std::vector<FreeParameterSpec> parameters;
  std::vector<Target> targets;
  OptimizerSpec optimizer;
};

/// Reads and validates a calibration file; unknown keys are errors with a suggestion.
CalibrationSpec LoadCalibrationSpec(const std::string& path);

struct HistoryPoint {
  long evaluation;     ///< [-]
  std::string stage;   ///< "start", "global", "local"
  double objective;    ///< [-]
  double best;         ///< [-] best so far
};

struct ParameterEstimate {
  std::string key, unit;
  double start, value, lower, upper;  ///< [scene-file unit]
  double std_error;                   ///< [scene-file unit] from (J^T J)^-1, NaN if not identifiable
  bool identifiable;                  ///< std error below a quarter of the search range
};

struct Sensitivity {
  std::vector<double> singular_values;         ///< of the residual Jacobian in the unit cube
  double condition = 0.0;                      ///< largest / smallest singular value
  std::vector<std::vector<double>> correlation;  ///< parameter correlation matrix
  std::vector<std::string> notes;              ///< plain-language findings (correlated pairs, ...)
};

struct CalibrationResult {
  std::vector<ParameterEstimate> parameters;
  std::vector<Residual> before, after;  ///< residuals at the start and at the optimum (fitted gravities)
  std::vector<Residual> validation_before, validation_after;  ///< held-out gravities
  double objective_before = 0.0, objective_after = 0.0;
  std::vector<HistoryPoint> history;
  Sensitivity sensitivity;
  long evaluations = 0, failed_runs = 0;
  double wall_time_s = 0.0;
  std::string termination;  ///< why the optimiser stopped
  bool interrupted = false; ///< stopped by the stop callback: the best point so far
};

/// The Jacobian of the residual vector with respect to the unit-cube coordinates u: central
/// differences of step `h` (one-sided at the cube's faces), rows = observations, columns =
/// parameters. `r0`, when given, receives the residuals at u. Costs 2 n + 1 evaluations.
std::vector<std::vector<double>> ResidualJacobian(Objective& objective, const std::vector<double>& u,
                                                  double h = 1e-3, std::vector<double>* r0 = nullptr);

/// (J^T J)^+ from Eigen's SVD of J (thin, Jacobi): sum over the singular values above
/// `relative_cutoff` x the largest of v_k v_k^T / s_k^2. Directions at or below the cutoff (the
/// targets do not see them) get no variance: the pseudo-inverse, not an inverse.
struct NormalInverse {
  std::vector<double> singular_values;            ///< of J, largest first
  std::vector<std::vector<double>> V;             ///< right singular vectors, column k = V[.][k]
  std::vector<std::vector<double>> inverse;       ///< (J^T J)^+, n x n
  int rank = 0;                                   ///< singular values above the cutoff
  double cutoff = 0.0;                            ///< the absolute cutoff used
};
NormalInverse PseudoInverseOfNormalMatrix(const std::vector<std::vector<double>>& J, double relative_cutoff = 1e-8);

using Progress = std::function<void(const HistoryPoint&)>;
/// Polled before every evaluation; true stops the optimiser, which returns its best point so far.
using StopRequest = std::function<bool()>;

/// Calibrates `spec` against `dataset`. The start is the base scene's values of the parameters.
CalibrationResult Calibrate(const CalibrationSpec& spec, const Scene& base, const Dataset& dataset,
                            const Progress& progress = {}, const StopRequest& stop = {});

/// The calibrated parameters as a TOML scene fragment (loadable with --params).
std::string ParametersToml(const CalibrationSpec& spec, const CalibrationResult& result);

/// history.csv of a calibration: its header, and one line per evaluation the progress callback reports.
inline constexpr const char* kHistoryCsvHeader = "evaluation,stage,objective,best\n";
std::string HistoryCsvRow(const HistoryPoint& h);

/// Residuals as calibration.json lists them: id, quantity, N, published, model, r, within,
/// rel_error (null for a failed run).
nlohmann::json ResidualsJson(const std::vector<Residual>& residuals);

/// calibration.json (docs/calibration.md) of `result` for the calibration file `calibration_file`.
nlohmann::json CalibrationJson(const std::string& calibration_file, const CalibrationResult& result);

}  // namespace burrow::calibration
