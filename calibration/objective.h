// The calibration objective: weighted least squares of the model against reference observations
// at a set of gravities.
//
//   J(x) = sum_i r_i(x)^2,   r_i = (m_i - y_i) / (sigma_i |y_i|)   (value observations)
//   ranges and bounds: r_i = distance of m_i outside [lo, hi] / (sigma_i |midpoint or bound|), 0 inside
//   categories (stage-ending criteria): r_i = CategoryMargin / sigma_i
// sigma_i is the target's relative uncertainty. A model run that fails (status not "ok", or a
// quantity it does not produce) gives r_i = kFailedResidual / sigma_i for its observations: a
// penalty that is counted and reported, never an exception into the optimiser.
#pragma once

#include <string>
#include <vector>

#include "calibration/parameter_space.h"
#include "common/cycle.h"
#include "common/dataset.h"
#include "common/params.h"
#include "common/scene.h"

namespace burrow::calibration {

inline constexpr double kFailedResidual = 10.0;

struct Target {
  std::string quantity;  ///< dataset quantity, e.g. "F_S_r_target"
  double sigma = 0.1;    ///< [-] relative uncertainty (> 0)
};

/// One residual of one evaluation, for reports.
struct Residual {
  std::string id, quantity;  ///< observation
  double N = 0.0;            ///< [-] gravity
  std::string published;     ///< the published statement
  double model = 0.0;        ///< model value (NaN for a category or a failed run)
  std::string model_text;    ///< model value as text (category label, or "failed: status")
  double rel_error = 0.0;    ///< [-] from burrow::Compare (0 inside ranges; 1 for a wrong category)
  double r = 0.0;            ///< [-] the weighted residual
  bool within = false;       ///< inside the published range / matching category
};

/// A scene value that holds at one gravity only (e.g. the initial stress of a DEM bed prepared once
/// and taken to each gravity): applied after the free parameters, in scene-file units.
struct GravitySetting {
  double N = 0.0;     ///< [-] the gravity it applies at
  std::string key;    ///< a real-valued scene key, not a free parameter
  double value = 0.0; ///< [scene-file unit]
};
using GravitySettings = std::vector<GravitySetting>;

class Objective {
 public:
  /// `base` is the scene every evaluation starts from; observations of `targets` at `gravities`
  /// are taken from `dataset` (an observation applies when its N list contains the gravity).
  /// With `require_each_target` (fitting) every target must have an observation at one of the
  /// gravities; without it (held-out validation) targets the dataset has no number for are skipped.
  /// `settings` at a gravity of `gravities` are applied there (the others are ignored).
  Objective(const Scene& base, const ParameterSpace& space, const Dataset& dataset,
            const std::vector<Target>& targets, const std::vector<double>& gravities,
            bool require_each_target = true, const GravitySettings& settings = {});

  /// J at unit-cube coordinates u (evaluates the six, or however many, gravities in parallel).
  double operator()(const std::vector<double>& u);
  /// All residuals at u.
  std::vector<Residual> Residuals(const std::vector<double>& u);
  /// Residual vector only (for the Jacobian).
  std::vector<double> ResidualVector(const std::vector<double>& u);
  /// The scene at u (parameters written through the table's accessors).
  Scene SceneAt(const std::vector<double>& u) const;
  /// Summaries of the last evaluation, one per gravity.
  const std::vector<RunSummary>& last_runs() const { return runs_; }

  long evaluations() const { return evaluations_; }
  long failed_runs() const { return failed_runs_; }
  size_t observation_count() const { return observations_.size(); }
  const std::vector<double>& gravities() const { return gravities_; }

 private:
  struct Obs {
    const Observation* obs;
    double sigma;
    size_t gravity;  // index into gravities_
  };
  void RunAll(const std::vector<double>& u);

  Scene base_;
  const ParameterSpace& space_;
  std::vector<double> gravities_;
  std::vector<Obs> observations_;
  std::vector<Scene> scenes_;
  std::vector<std::vector<std::pair<const ParamDef*, double>>> settings_;  // per gravity: key, SI value
  std::vector<RunSummary> runs_;
  long evaluations_ = 0, failed_runs_ = 0;
};

}  // namespace burrow::calibration
