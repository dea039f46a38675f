// Sizing a probe for a mission: given the gravity, a target depth and the designer's limits, find
// probe dimensions and control settings that reach the depth with the fewest cycles or the least
// energy. Every candidate is judged by a full multi-cycle ROM run to the target depth: forces grow
// with depth, so each limit must hold on every stage of every cycle, not on a first-cycle estimate.
//
// Search: NLopt GN_ISRES (global, stochastic ranking of the constraints) over the search box,
// then LN_COBYLA (local, constrained) from its best point; two such starts with different seeds
// run side by side and the result says whether they agree (convergence check).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "common/cycle.h"
#include "common/scene.h"

namespace burrow::calibration {

struct SizingLimits {
  double max_force = 0.0;       ///< [N] largest anchor force (shaft and tip, every stage of every cycle), 0: none
  double max_cone_force = 0.0;  ///< [N] largest cone (tip) resistance Q_T the tip actuator pushes, 0: none
  double max_expansion = 0.0;   ///< [-] largest shaft expansion ratio the device allows (caps ER_S_max), 0: none
  double max_diameter = 0.0;    ///< [m] largest expanded shaft diameter D_S (1 + ER_S_max), 0: none
  double max_mass = 0.0;        ///< [kg] largest probe mass, 0: none
  double energy_budget = 0.0;   ///< [J] largest energy W_tot of the run to the depth, 0: none
};

/// One design variable of the search box, in the scene's units.
struct BoxRange {
  std::string key;    ///< "shaft_diameter", "shaft_length", "target_fraction" or "ER_S_max"
  std::string scene_key;  ///< the scene key it sets ("probe.shaft_diameter", ...)
  std::string unit;   ///< "m" or "-"
  double lower = 0.0, upper = 0.0;  ///< [unit] lower == upper fixes the variable
  bool log = false;   ///< searched on a logarithmic scale
};

/// The search box, in the fixed order shaft_diameter, shaft_length, target_fraction, ER_S_max.
struct SizingBox {
  std::vector<BoxRange> ranges;
  const BoxRange* Find(const std::string& key) const;
};

/// Default box: shaft diameter 0.01-0.2 m (log), shaft length 0.05-0.5 m, target fraction
/// 0.5-0.95, ER_S_max 0.1 .. max_expansion (or the scene's ER_S_max when there is no such limit).
SizingBox DefaultSizingBox(const Scene& base, const SizingLimits& limits);

/// Applies "KEY=LO:HI" (the --box flag) to `box`. Throws InputError naming the flag, the text, the
/// field and what is allowed (unknown key, not two numbers, LO > HI, outside the scene key's range,
/// ER_S_max above --max-expansion).
void ApplyBoxOverride(SizingBox& box, const std::string& text, const SizingLimits& limits);

/// Relative allowances the search adds to each quantity before its limit is checked: a limit L on
/// a quantity v holds when v (1 + allowance) <= L. Zero (the default): the nominal run decides.
/// SizeProbeWithConfidence (calibration/uncertainty.h) sets them to the quantities' relative
/// prediction half-widths, so that the design keeps its margins at the intervals' upper bounds.
struct LimitAllowances {
  double shaft_force = 0.0;  ///< [-] on the largest shaft anchor force
  double tip_force = 0.0;    ///< [-] on the largest tip anchor force
  double cone_force = 0.0;   ///< [-] on the largest cone resistance
  double energy = 0.0;       ///< [-] on W_tot of the run
  double cycles = 0.0;       ///< [-] on the completed cycles
  bool any() const { return shaft_force > 0 || tip_force > 0 || cone_force > 0 || energy > 0 || cycles > 0; }
};

struct SizingSpec {
  double target_depth = 0.0;         ///< [m] cone-point depth to reach (> ip.depth)
  std::string objective = "energy";  ///< "energy" (least W to the depth) or "cycles"
  SizingLimits limits;
  int max_cycles = 2000;             ///< [-] a limit: the run must reach the depth within this many cycles
  long global_evaluations = 600;     ///< [-] GN_ISRES budget per start
  long local_evaluations = 150;      ///< [-] LN_COBYLA budget per start
  std::vector<unsigned> seeds = {1, 2};  ///< one start per seed (two: the convergence check), run in parallel
  SizingBox box;                     ///< empty ranges: DefaultSizingBox
  LimitAllowances allowances;        ///< added to the quantities before their limits are checked
};

/// Everything the limits apply to, measured on one run (the maxima over every stage of every cycle).
struct RunMeasures {
  bool ran = false;             ///< false: the scene was invalid (no run)
  bool reached = false;         ///< the run reached the target depth
  bool screened = false;        ///< judged from the first cycle only (certainly infeasible; never a result)
  std::string status, message;  ///< the run's status ("ok", "anchor_slip", ...)
  int cycles = 0;               ///< [-] completed cycles
  double cycles_to_depth = 0.0; ///< [-] cycles to the depth, the last one prorated (smooth objective)
  double energy = 0.0;          ///< [J] W_tot of the run
  double energy_to_depth = 0.0; ///< [J] work to the depth, the last cycle prorated (smooth objective)
  double F_shaft_max = 0.0;     ///< [N] largest shaft anchor force (targets and stage ends)
  int F_shaft_cycle = 0;        ///< [-] the cycle where it occurs
  double F_tip_max = 0.0;       ///< [N] largest tip anchor force
  int F_tip_cycle = 0;
  double Q_T_max = 0.0;         ///< [N] largest cone resistance (IP end and TPO ends)
  double ER_S_max_reached = 0.0;  ///< [-] largest shaft expansion ratio at a stage end
  double advance_first = 0.0, advance_last = 0.0, advance_mean = 0.0;  ///< [m] shaft advance per cycle
  double depth_reached = 0.0;   ///< [m]
  double mass = 0.0;            ///< [kg]
  double D_expanded = 0.0;      ///< [m] D_S (1 + ER_S_max)
  double F_max() const { return F_shaft_max > F_tip_max ? F_shaft_max : F_tip_max; }
};

/// Measures a finished run of `scene` against `target_depth` (used on the verification run and,
/// by the tests, on a rerun of the written design).
RunMeasures MeasureRun(const Scene& scene, const RunSummary& run, double target_depth);

struct SizingConstraint {
  std::string name;   ///< "max_force", "max_cone_force", "max_diameter", "max_mass", "energy_budget", "max_cycles", "depth"
  std::string unit;
  double value;       ///< the design's value over the whole run [unit]
  double limit;       ///< the limit [unit]
  double margin;      ///< (limit - value) / limit: >= 0 met; with --confidence at the upper bound
  bool binding;       ///< 0 <= margin < 2 %
  /// the prediction interval of the value (NaN when no calibration covariance is known; 0 for the
  /// geometry, which the calibrated parameters do not change)
  double half_width = std::numeric_limits<double>::quiet_NaN();  ///< [unit] z_P sd
  double upper = std::numeric_limits<double>::quiet_NaN();       ///< [unit] value + half_width
  double margin_upper = std::numeric_limits<double>::quiet_NaN();  ///< [-] (limit - upper) / limit
};

/// The linearised prediction interval of one quantity of the sized design's verification run.
struct PredictionInterval {
  std::string name;    ///< "F_shaft_max", "F_tip_max", "Q_T_max", "energy", "cycles"
  std::string unit;    ///< "N", "J", "-"
  double value = 0.0;  ///< [unit] the verification run's value (the one its limit is checked on)
  double sd = 0.0;     ///< [unit] sqrt(g^T Cov g); infinite when a perturbed run failed both ways
  double half_width = 0.0;  ///< [unit] z_P sd
  double upper = 0.0;  ///< [unit] value + half_width: exceeded with probability ~1 - P
  std::vector<double> sensitivity;  ///< [unit per scene-file unit] d value / d parameter, calibration order
  std::vector<std::string> failed;  ///< parameters whose perturbed runs failed on both sides
  /// [-] largest relative change of the value over a quarter of the search ranges along a
  /// direction the calibration does not determine (not in sd)
  double undetermined = 0.0;
  /// parameters whose one-sided differences disagree with a change above 5 %: "key a -> b gives v (from v0)"
  std::vector<std::string> regime_changes;
};

/// The calibrated parameters' uncertainty carried to the sized design (calibration/uncertainty.h).
struct DesignUncertainty {
  double confidence = 0.0;           ///< [-] P of the one-sided intervals
  double z = 0.0;                    ///< [-] the normal quantile Phi^-1(P)
  bool used_for_limits = false;      ///< the limits were checked at the upper bounds (--confidence)
  std::string calibration;           ///< the calibration file
  std::vector<std::string> keys;     ///< the calibrated parameters, calibration order
  std::vector<PredictionInterval> quantities;  ///< F_shaft_max, F_tip_max, Q_T_max, energy, cycles
  std::vector<std::string> assumptions;  ///< plain-language statements the intervals rest on
  long observations = 0, parameters = 0, rank = 0;  ///< the calibration's m, p and rank of J
  double s2 = 0.0;                   ///< [-] SSR / (m - p), the residual variance scaling Cov
  double step = 0.0;                 ///< [-] finite-difference step, fraction of each search range
  long runs = 0;                     ///< perturbed whole runs
  double wall_time_s = 0.0;          ///< [s] covariance and propagation
  int rounds = 0;                    ///< searches run to meet the limits at the upper bounds
  std::vector<std::string> round_notes;  ///< one line per search round
  const PredictionInterval* Find(const std::string& name) const;
};

struct SizingStart {
  unsigned seed = 0;
  bool feasible = false;
  double objective = 0.0;          ///< cycles or J (prorated to the depth)
  std::vector<double> design;      ///< box order, scene units
  long evaluations = 0, full_runs = 0;
  std::string termination;         ///< how the local stage ended
};

struct SizingResult {
  bool feasible = false;
  std::string message;             ///< NO DESIGN: which limit cannot be met and by how much
  std::string limited_by;          ///< one sentence: the binding limit, or the box edge, or neither
  Scene scene;                     ///< the sized scene (field chamber, cycle.target_depth, cycle.cycles)
  /// the design [m], [-]; for NO DESIGN the candidate closest to meeting the limits
  double shaft_diameter = 0, cone_diameter = 0, shaft_length = 0, target_fraction = 0, ER_S_max = 0;
  RunMeasures measures;            ///< of the verification run
  RunSummary verification;         ///< the full run to the depth
  std::vector<SizingConstraint> constraints;
  SizingBox box;
  std::vector<std::string> at_bounds;  ///< "shaft_diameter (lower edge 0.01 m)", ...
  std::vector<SizingStart> starts;
  bool converged = false;          ///< the starts agree within 1 % in the objective
  std::string convergence;         ///< one sentence with both objective values
  long evaluations = 0, full_runs = 0;
  double wall_time_s = 0.0;
  /// the search's feasible full-run designs (box order, scene units), best objective first,
  /// without repeats: the candidates SizeProbeWithConfidence checks by their own intervals
  std::vector<std::vector<double>> candidates;
  bool has_uncertainty = false;    ///< `uncertainty` holds the design's prediction intervals
  DesignUncertainty uncertainty;
};

/// Sizes the probe of `base` (its gravity, soil, closures) for `spec`. The scene's chamber is
/// deepened to 1.5 depth + 0.2 m and widened to >= 1 m (field conditions). Design variables: the
/// shaft diameter (neck, tip and cone keep their ratio to it), the shaft length, the SE target
/// fraction and the shaft expansion limit. Throws InputError for bad input only.
SizingResult SizeProbe(const Scene& base, const SizingSpec& spec);

/// The scene SizeProbe judges for `design` (box order: shaft diameter [m], shaft length [m], target
/// fraction [-], ER_S_max [-]): the field chamber, the depth, the cycle limit and the probe scaled.
Scene SizedScene(const Scene& base, const SizingSpec& spec, const std::vector<double>& design);

/// The base scene's probe as a design (box order), clamped into `box`: the search's starting point.
std::vector<double> BaseDesign(const Scene& base, const SizingBox& box);

/// The --set assignments (scene-file units) that turn `base` into the sized scene: loading the
/// base scene with these appended gives `result.scene` exactly (burrow size --out writes it).
std::vector<std::string> DesignOverrides(const SizingResult& result);

}  // namespace burrow::calibration
