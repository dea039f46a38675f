// The calibrated parameters' uncertainty and its propagation to a sized probe.
//
//   Cov_u = s^2 (J^T J)^+,   s^2 = SSR / (m - p)
//   sd(q) = sqrt(g^T Cov_u g),   g_j = dq / du_j   (central differences of whole runs)
//   upper(q) = q + z_P sd(q),    z_P = Phi^-1(P)   (one-sided, normal)
//
// J is the Jacobian of the calibration's weighted residuals in the unit cube of its parameters,
// taken at the fitted values (ResidualJacobian, the one calibrate.cpp uses for its sensitivity
// report); m residuals, p parameters, SSR their sum of squares at the fitted values. The
// pseudo-inverse (Eigen's SVD) keeps the singular directions the targets determine, those whose
// standard deviation s / s_k is at most a quarter of the search range; the others (the shipped
// calibration has four, with standard deviations of 1.6 to 700 search ranges) get no variance,
// since a linearisation across more than the whole box means nothing. The propagation reports
// how much the design's outputs depend on those directions instead of inventing a variance.
//
// Assumptions the intervals rest on (DesignUncertainty::assumptions says them in words):
// linearisation of the outputs in the parameters; the calibration's residual spread standing for
// the model error (s^2 rescales the targets' sigmas); the calibration's gravities and targets,
// from which a sizing at another gravity, probe size or depth extrapolates.
#pragma once

#include <string>
#include <vector>

#include "calibration/calibrate.h"
#include "calibration/sizing.h"
#include "common/dataset.h"
#include "common/scene.h"

namespace burrow::calibration {

/// The covariance of a calibration's parameters at a parameter file's fitted values.
struct CalibrationCovariance {
  std::string calibration_file;               ///< the calibration (docs/calibration.md)
  std::string params_file;                    ///< the file holding the fitted values
  std::vector<FreeParameterSpec> parameter_specs;  ///< the calibration's [[parameter]] entries
  std::vector<std::string> keys, units;       ///< scene keys and their scene-file units
  std::vector<double> values;                 ///< [scene-file unit] the fitted values
  std::vector<double> u;                      ///< [-] their unit-cube coordinates
  std::vector<double> dx_du;                  ///< [scene-file unit] d value / d u at the values
  std::vector<double> gravities;              ///< [-] N the calibration fits
  std::vector<std::string> targets;           ///< its target quantities
  long observations = 0;                      ///< m, residuals
  long parameters = 0;                        ///< p
  long rank = 0;                              ///< singular values of J kept by the pseudo-inverse
  double ssr = 0.0;                           ///< [-] sum of squared residuals at the values
  double s2 = 0.0;                            ///< [-] SSR / (m - p)
  std::vector<double> singular_values;        ///< of J, largest first
  std::vector<std::vector<double>> cov_unit;  ///< [-] s^2 (J^T J)^+ in the unit cube, p x p
  std::vector<std::vector<double>> cov;       ///< [unit_j unit_k] the same in scene-file units
  std::vector<double> std_error;              ///< [scene-file unit] sqrt of cov's diagonal
  std::vector<std::vector<double>> null_directions;  ///< unit-cube directions the targets do not determine (unit norm)
  std::vector<double> null_sd;                ///< [-] their standard deviations s / s_k in the unit cube
  double step = 1e-3;                         ///< [-] the Jacobian's step in the unit cube
  long evaluations = 0;                       ///< objective evaluations (each runs every gravity)
  double wall_time_s = 0.0;                   ///< [s]
};

/// A direction is determined when its standard deviation s / s_k is at most this fraction of the
/// search range (the calibration report's rule for one parameter): beyond it, a linearisation
/// over the direction's uncertainty would span the whole search box.
inline constexpr double kMaxDeterminedSd = 0.25;

/// The least-squares covariance of a residual vector r with Jacobian J (m x p):
/// s^2 (J^T J)^+ with s^2 = SSR / (m - p), the pseudo-inverse over the singular directions that
/// are determined: s_k > 1e-8 s_max and s / s_k <= max_sd (in J's column coordinates). The other
/// directions get no variance and are returned as null_directions. Throws InputError when m <= p.
struct LeastSquaresCovariance {
  double ssr = 0.0, s2 = 0.0;                  ///< [-]
  long rank = 0;                               ///< singular directions kept by the pseudo-inverse
  std::vector<double> singular_values;         ///< of J, largest first
  std::vector<std::vector<double>> cov;        ///< p x p, in J's column coordinates
  std::vector<std::vector<double>> null_directions;  ///< right singular vectors dropped (unit norm)
  std::vector<double> null_sd;                 ///< s / s_k along each dropped direction (inf for s_k = 0)
};
LeastSquaresCovariance CovarianceFromJacobian(const std::vector<std::vector<double>>& J, const std::vector<double>& r,
                                              const std::string& what = "least squares",
                                              double max_sd = kMaxDeterminedSd);

/// Covariance of `spec`'s parameters at the values `params_file` gives them: the scene is the
/// calibration's scene with its own parameter files, then `params_file`. Throws InputError when
/// `params_file` does not set every calibrated key, when a value lies outside the calibration's
/// search range, or when there are no more residuals than parameters (m <= p).
CalibrationCovariance CovarianceAt(const CalibrationSpec& spec, const std::string& params_file, const Dataset& dataset);

/// CovarianceAt for the files: loads the calibration and its dataset (the file's, or the shipped one).
CalibrationCovariance CalibratedCovariance(const std::string& calibration_file, const std::string& params_file);

/// Phi^-1(P), the standard normal quantile (GSL). Throws InputError unless 0 < P < 1.
double NormalQuantile(double P, const std::string& what = "confidence");

struct PropagationOptions {
  double step = 0.01;  ///< [-] central-difference step, fraction of each parameter's search range
};

/// The prediction intervals of `design`'s whole run to `target_depth` (the sized scene of
/// SizeProbe, whose calibrated keys must hold `cov`'s values): F_shaft_max, F_tip_max, Q_T_max,
/// energy (W_tot) and cycles, each from 2 p perturbed whole runs (in parallel). The energy's and
/// the cycles' sensitivities are those of their smooth forms (the last cycle prorated to the depth).
/// A parameter whose perturbed runs fail on both sides makes every quantity's sd infinite (when
/// it has variance); failing on one side gives a one-sided difference.
DesignUncertainty PropagateToDesign(const CalibrationCovariance& cov, const Scene& design, double target_depth,
                                    double confidence, const PropagationOptions& options = {});

/// Fills each constraint's half-width, upper bound and margin at the upper bound from `u`; when
/// `u.used_for_limits`, the margin and the binding flag are those at the upper bound.
void AttachIntervals(SizingResult& result, const DesignUncertainty& u);

struct ConfidenceSpec {
  double confidence = 0.0;  ///< [-] P for the limits (0: the nominal run decides, intervals only reported)
  double report = 0.95;     ///< [-] P of the reported intervals when `confidence` is 0
  int max_rounds = 3;       ///< searches at most
  int candidates = 30;      ///< feasible designs of a round judged by their own intervals, best first
  PropagationOptions propagation;
};

/// SizeProbe with the calibration's uncertainty. With a confidence P, the limits are checked at
/// the upper bounds of the P intervals. Each round is a search (the first nominal, the next ones
/// with each quantity's median relative half-width over the candidates checked as its allowance),
/// then the search's feasible full-run designs, best objective first, are judged by their own
/// intervals (at most `candidates`). The first whose upper bounds all meet the limits is the
/// design, reported by SizeProbe with the box fixed at it. After max_rounds NO DESIGN names the
/// bounds that do not hold. A per-design check is needed because allowances read off one design do
/// not carry over: next to a regime change (a parameter step that turns 18 cycles into 900) a
/// design's sd is dominated by it. Without a confidence, SizeProbe decides and the intervals at
/// `report` are attached when `cov` is given. Throws InputError for a bad P or a confidence
/// without a covariance.
SizingResult SizeProbeWithConfidence(const Scene& base, SizingSpec spec, const CalibrationCovariance* cov,
                                     const ConfidenceSpec& confidence);

}  // namespace burrow::calibration
