#include "calibration/uncertainty.h"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>

#include "calibration/objective.h"
#include "calibration/parameter_space.h"
#include "common/error.h"
#include "common/gravity.h"
#include "common/params.h"
#include "common/text.h"
#include "rom/cycle.h"

namespace burrow::calibration {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string Num(double v, int digits = 4) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

// d value / d u of a free parameter at the scene-file value x
double DxDu(const FreeParameter& p, double x) {
  return p.transform == Transform::Log ? x * std::log(p.upper / p.lower) : (p.upper - p.lower);
}

// the quantities of a run the intervals are for: (name, unit, the limit's value, the smooth form
// whose differences give the sensitivity)
struct QuantityDef {
  const char* name;
  const char* unit;
  double (*value)(const RunMeasures&);
  double (*smooth)(const RunMeasures&);
};
const QuantityDef kQuantities[] = {
    {"F_shaft_max", "N", [](const RunMeasures& m) { return m.F_shaft_max; }, [](const RunMeasures& m) { return m.F_shaft_max; }},
    {"F_tip_max", "N", [](const RunMeasures& m) { return m.F_tip_max; }, [](const RunMeasures& m) { return m.F_tip_max; }},
    {"Q_T_max", "N", [](const RunMeasures& m) { return m.Q_T_max; }, [](const RunMeasures& m) { return m.Q_T_max; }},
    {"energy", "J", [](const RunMeasures& m) { return m.energy; }, [](const RunMeasures& m) { return m.energy_to_depth; }},
    {"cycles", "-", [](const RunMeasures& m) { return static_cast<double>(m.cycles); },
     [](const RunMeasures& m) { return m.cycles_to_depth; }},
};

// "1.6, 4.4, 34, 703"
std::string NullSdText(const CalibrationCovariance& c) {
  std::vector<std::string> parts;
  for (double v : c.null_sd) parts.push_back(std::isfinite(v) ? Num(v, 2) : "inf");
  return Join(parts, ", ");
}

// the parameters that make up most of the undetermined directions (largest components first)
std::string NullKeysText(const CalibrationCovariance& c) {
  std::vector<std::pair<double, size_t>> weight(c.keys.size());
  for (size_t j = 0; j < c.keys.size(); ++j) {
    weight[j] = {0.0, j};
    for (const auto& v : c.null_directions) weight[j].first += v[j] * v[j];
  }
  std::sort(weight.rbegin(), weight.rend());
  std::vector<std::string> keys;
  for (size_t k = 0; k < weight.size() && k < c.null_directions.size() + 1 && weight[k].first > 0.1; ++k)
    keys.push_back(c.keys[weight[k].second]);
  return Join(keys, ", ");
}

}  // namespace

double NormalQuantile(double P, const std::string& what) {
  if (!(P > 0.0 && P < 1.0))
    throw InputError(what + " = " + FormatValue(P) + ": must be in (0, 1) (a probability, e.g. 0.95)");
  return gsl_cdf_ugaussian_Pinv(P);
}

LeastSquaresCovariance CovarianceFromJacobian(const std::vector<std::vector<double>>& J, const std::vector<double>& r,
                                              const std::string& what, double max_sd) {
  long m = static_cast<long>(r.size()), p = J.empty() ? 0 : static_cast<long>(J.front().size());
  BURROW_ASSERT(J.size() == r.size(), "one Jacobian row per residual");
  if (m <= p)
    throw InputError(what + ": " + std::to_string(m) + " residuals for " + std::to_string(p) +
                     " parameters: no degrees of freedom left for the residual variance");
  LeastSquaresCovariance out;
  for (double x : r) out.ssr += x * x;
  out.s2 = out.ssr / static_cast<double>(m - p);
  // the relative cutoff that keeps exactly the determined directions: s_k >= s / max_sd
  NormalInverse all = PseudoInverseOfNormalMatrix(J);
  double smax = all.singular_values.empty() ? 0.0 : all.singular_values.front();
  double s = std::sqrt(out.s2);
  double relative = smax > 0 ? std::max(1e-8, (s / max_sd) / smax * (1 - 1e-12)) : 1e-8;
  NormalInverse ni = relative > 1e-8 ? PseudoInverseOfNormalMatrix(J, relative) : all;
  out.rank = ni.rank;
  out.singular_values = ni.singular_values;
  size_t n = static_cast<size_t>(p);
  out.cov.assign(n, std::vector<double>(n, 0.0));
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) out.cov[i][j] = out.s2 * 0.5 * (ni.inverse[i][j] + ni.inverse[j][i]);
  for (size_t k = 0; k < ni.singular_values.size(); ++k)
    if (!(ni.singular_values[k] > ni.cutoff)) {
      std::vector<double> v(n);
      for (size_t i = 0; i < n; ++i) v[i] = ni.V[i][k];
      out.null_directions.push_back(v);
      out.null_sd.push_back(ni.singular_values[k] > 0 ? s / ni.singular_values[k]
                                                      : std::numeric_limits<double>::infinity());
    }
  return out;
}

CalibrationCovariance CovarianceAt(const CalibrationSpec& spec, const std::string& params_file, const Dataset& dataset) {
  auto t0 = Clock::now();
  ParameterSpace space(spec.parameters);
  // the file must hold the calibration's result: every calibrated key, inside its search range
  std::set<std::string> given;
  for (const auto& assignment : ReadParameterFile(params_file))
    given.insert(Trim(assignment.substr(0, assignment.find('='))));
  std::vector<std::string> files = spec.params_files;
  files.push_back(params_file);
  Scene fitted = LoadSceneWithParams(spec.scene, files).scene;
  CalibrationCovariance c;
  c.calibration_file = spec.path;
  c.params_file = params_file;
  c.parameter_specs = spec.parameters;
  c.gravities = spec.gravities;
  for (const auto& t : spec.targets) c.targets.push_back(t.quantity);
  for (const auto& p : space.params()) {
    if (!given.count(p.def->key))
      throw InputError("parameters " + params_file + ": does not set " + p.def->key + ", a parameter of calibration " +
                       spec.path + " (not this calibration's result)");
    double x = *p.def->real(fitted) / p.def->to_si;
    double tol = 1e-9 * std::max(std::abs(p.lower), std::abs(p.upper));
    if (x < p.lower - tol || x > p.upper + tol)
      throw InputError("parameters " + params_file + ": " + p.def->key + " = " + FormatValue(x) + " " + p.def->unit +
                       " lies outside calibration " + spec.path + "'s search range " + FormatValue(p.lower) + " .. " +
                       FormatValue(p.upper));
    c.keys.push_back(p.def->key);
    c.units.push_back(p.def->unit);
    c.values.push_back(x);
    c.dx_du.push_back(DxDu(p, x));
  }
  c.u = space.ToUnit(c.values);
  Objective objective(fitted, space, dataset, spec.targets, spec.gravities, true, spec.gravity_settings);
  std::vector<double> r0;
  std::vector<std::vector<double>> J = ResidualJacobian(objective, c.u, c.step, &r0);
  c.evaluations = objective.evaluations();
  c.observations = static_cast<long>(r0.size());
  c.parameters = static_cast<long>(space.size());
  LeastSquaresCovariance ls = CovarianceFromJacobian(J, r0, "calibration " + spec.path);
  c.ssr = ls.ssr;
  c.s2 = ls.s2;
  c.rank = ls.rank;
  c.singular_values = ls.singular_values;
  c.null_directions = ls.null_directions;
  c.null_sd = ls.null_sd;
  c.cov_unit = ls.cov;
  size_t n = space.size();
  c.cov.assign(n, std::vector<double>(n, 0.0));
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) c.cov[i][j] = c.cov_unit[i][j] * c.dx_du[i] * c.dx_du[j];
  for (size_t i = 0; i < n; ++i) c.std_error.push_back(std::sqrt(std::max(0.0, c.cov[i][i])));
  c.wall_time_s = Seconds(t0);
  return c;
}

CalibrationCovariance CalibratedCovariance(const std::string& calibration_file, const std::string& params_file) {
  CalibrationSpec spec = LoadCalibrationSpec(calibration_file);
  Dataset dataset = LoadDataset(spec.dataset.empty() ? DefaultDatasetPath() : spec.dataset);
  return CovarianceAt(spec, params_file, dataset);
}

DesignUncertainty PropagateToDesign(const CalibrationCovariance& cov, const Scene& design, double target_depth,
                                    double confidence, const PropagationOptions& options) {
  auto t0 = Clock::now();
  DesignUncertainty out;
  out.confidence = confidence;
  out.z = NormalQuantile(confidence);
  if (!(options.step > 0.0 && options.step <= 0.25))
    throw InputError("propagation step = " + FormatValue(options.step) + ": must be in (0, 0.25] of the search range");
  ParameterSpace space(cov.parameter_specs);
  size_t n = space.size();
  BURROW_ASSERT(n == cov.values.size() && cov.cov_unit.size() == n, "the covariance matches its parameters");
  // the design must carry the calibrated values the covariance was taken at
  Scene base = design;
  for (size_t j = 0; j < n; ++j) {
    const FreeParameter& p = space.params()[j];
    double x = *p.def->real(base) / p.def->to_si;
    if (std::abs(x - cov.values[j]) > 1e-9 * std::max(std::abs(cov.values[j]), 1e-300))
      throw InputError("the design's " + p.def->key + " = " + FormatValue(x) + " " + p.def->unit +
                       " is not the calibrated value " + FormatValue(cov.values[j]) + " of " + cov.params_file +
                       " at which the covariance was taken");
  }
  out.calibration = cov.calibration_file;
  out.keys = cov.keys;
  out.observations = cov.observations;
  out.parameters = cov.parameters;
  out.rank = cov.rank;
  out.s2 = cov.s2;
  out.step = options.step;

  // the nominal run and 2 p perturbed runs: u_j +/- step (clamped to the cube), side by side
  std::vector<Scene> scenes(2 * n + 1, base);
  std::vector<double> du(2 * n, 0.0);
  for (size_t j = 0; j < n; ++j)
    for (int side = 0; side < 2; ++side) {
      double uj = std::clamp(cov.u[j] + (side ? -options.step : options.step), 0.0, 1.0);
      du[2 * j + side] = uj - cov.u[j];
      std::vector<double> u = cov.u;
      u[j] = uj;
      double x = space.ToPhysical(u)[j];
      *space.params()[j].def->real(scenes[1 + 2 * j + side]) = x * space.params()[j].def->to_si;
    }
  std::vector<RunMeasures> m(scenes.size());
  std::vector<char> ok(scenes.size(), 0);
#pragma omp parallel for schedule(dynamic)
  for (long i = 0; i < static_cast<long>(scenes.size()); ++i) {
    bool valid = true;
    try {
      ValidateScene(scenes[i]);
    } catch (const InputError&) {
      valid = false;
    }
    if (valid && (i == 0 || du[i - 1] != 0.0)) {
      m[i] = MeasureRun(scenes[i], rom::RunCycles(scenes[i]), target_depth);
      ok[i] = m[i].reached;
    }
  }
  out.runs = static_cast<long>(scenes.size());
  if (!ok[0])
    throw InputError("the design does not reach " + FormatValue(target_depth) + " m with the calibrated parameters (" +
                     m[0].status + "): no interval for a run that fails");

  for (const QuantityDef& q : kQuantities) {
    PredictionInterval pi;
    pi.name = q.name;
    pi.unit = q.unit;
    pi.value = q.value(m[0]);
    double f0 = q.smooth(m[0]);
    std::vector<double> g(n, 0.0);  // d smooth / d u
    bool infinite = false;
    for (size_t j = 0; j < n; ++j) {
      size_t up = 1 + 2 * j, dn = 2 + 2 * j;
      double dup = du[2 * j], ddn = du[2 * j + 1];
      if (ok[up] && ok[dn] && dup != ddn)
        g[j] = (q.smooth(m[up]) - q.smooth(m[dn])) / (dup - ddn);
      else if (ok[up] && dup != 0.0)
        g[j] = (q.smooth(m[up]) - f0) / dup;
      else if (ok[dn] && ddn != 0.0)
        g[j] = (q.smooth(m[dn]) - f0) / ddn;
      else {
        pi.failed.push_back(cov.keys[j]);
        if (cov.cov_unit[j][j] > 0) infinite = true;
      }
      pi.sensitivity.push_back(g[j] / cov.dx_du[j]);
    }
    // a regime change within the step: the one-sided differences disagree and one side moves the
    // value by more than 5 % (the linearisation does not hold there; the sd is dominated by it)
    for (size_t j = 0; j < n; ++j) {
      size_t up = 1 + 2 * j, dn = 2 + 2 * j;
      if (!ok[up] || !ok[dn] || du[2 * j] == 0.0 || du[2 * j + 1] == 0.0) continue;
      double vu = q.smooth(m[up]), vd = q.smooth(m[dn]);
      double gu = (vu - f0) / du[2 * j], gd = (vd - f0) / du[2 * j + 1];
      double jump = std::max(std::abs(vu - f0), std::abs(vd - f0)) / std::max(std::abs(f0), 1e-300);
      if (jump > 0.05 && std::abs(gu - gd) > 0.5 * std::max(std::abs(gu), std::abs(gd))) {
        size_t far = std::abs(vu - f0) > std::abs(vd - f0) ? up : dn;
        double x = *space.params()[j].def->real(scenes[far]) / space.params()[j].def->to_si;
        pi.regime_changes.push_back(cov.keys[j] + " " + Num(cov.values[j]) + " -> " + Num(x) + " gives " +
                                    Num(q.smooth(m[far])) + " (from " + Num(f0) + ")");
      }
    }
    double var = 0.0;
    for (size_t i = 0; i < n; ++i)
      for (size_t j = 0; j < n; ++j) var += g[i] * cov.cov_unit[i][j] * g[j];
    pi.sd = infinite ? std::numeric_limits<double>::infinity() : std::sqrt(std::max(0.0, var));
    pi.half_width = out.z * pi.sd;
    pi.upper = pi.value + pi.half_width;
    // the directions the targets do not determine: how much the quantity depends on them
    double per_quarter = 0.0;
    for (const auto& v : cov.null_directions) {
      double d = 0.0;
      for (size_t j = 0; j < n; ++j) d += g[j] * v[j];
      per_quarter = std::max(per_quarter, std::abs(d) * kMaxDeterminedSd / std::max(std::abs(pi.value), 1e-300));
    }
    pi.undetermined = per_quarter;
    if (per_quarter > 0.01)
      out.assumptions.push_back(std::string(q.name) + " changes by up to " + Num(100 * per_quarter, 2) + " % over " +
                                Num(kMaxDeterminedSd) + " of the search ranges along a direction the targets do not "
                                "determine: that uncertainty is not in its interval");
    out.quantities.push_back(pi);
  }

  std::vector<std::string> gravities;
  for (double N : cov.gravities) gravities.push_back(Num(N));
  double N = design.gravity.N;
  double lo = *std::min_element(cov.gravities.begin(), cov.gravities.end());
  double hi = *std::max_element(cov.gravities.begin(), cov.gravities.end());
  std::vector<std::string> a = {
      "linearised: each quantity is taken as linear in the calibrated parameters over their uncertainty (central "
      "differences of whole runs, step " + Num(options.step) + " of each search range); the largest forces are only "
      "piecewise smooth (they jump by about one cycle's growth where the cycle count changes)",
      "the calibration's residual spread stands for the model error: Cov = s^2 (J^T J)^+ with s^2 = SSR / (m - p) = " +
          Num(cov.s2) + " (m = " + std::to_string(cov.observations) + " residuals, p = " + std::to_string(cov.parameters) +
          "), residuals independent and normal; the interval holds the parameters' uncertainty, not a new model error",
      "pseudo-inverse: rank " + std::to_string(cov.rank) + " of " + std::to_string(cov.parameters) +
          (cov.rank < cov.parameters
               ? ": " + std::to_string(cov.parameters - cov.rank) +
                     " directions of the parameters are not determined by the targets (standard deviations " +
                     NullSdText(cov) + " of the search ranges, above " + Num(kMaxDeterminedSd) +
                     "; mostly " + NullKeysText(cov) + ") and get no variance: the intervals hold for them at their "
                     "calibrated values"
               : ""),
      "the calibration's conditions: fitted at N = " + Join(gravities, ", ") + " on " +
          std::to_string(cov.targets.size()) + " target quantities of the study's probe; this design at N = " + Num(N) +
          (N < 0.95 * lo || N > 1.05 * hi ? " (outside them)" : "") +
          ", its own size and depth, is an extrapolation the interval does not cover",
      "one-sided normal bound: upper = value + z sd, z = Phi^-1(" + Num(confidence) + ") = " + Num(out.z) +
          "; value +/- z sd is a two-sided interval of coverage " + Num(2 * confidence - 1) +
          "; the energy's and the cycles' sensitivities are those of their forms prorated to the depth"};
  out.assumptions.insert(out.assumptions.begin(), a.begin(), a.end());
  for (const auto& q : out.quantities)
    if (!q.regime_changes.empty())
      out.assumptions.push_back(q.name + " is not linear within the step: " + Join(q.regime_changes, "; ") +
                                " (a regime change next to the design; its sd is dominated by it)");
  for (const auto& q : out.quantities)
    if (!q.failed.empty())
      out.assumptions.push_back(q.name + ": the perturbed runs of " + Join(q.failed, ", ") +
                                " fail on both sides (the design stops burrowing within the step)");
  out.wall_time_s = Seconds(t0);
  return out;
}

void AttachIntervals(SizingResult& r, const DesignUncertainty& u) {
  r.has_uncertainty = true;
  r.uncertainty = u;
  auto get = [&](const char* name) { return u.Find(name); };
  for (auto& c : r.constraints) {
    double upper = std::numeric_limits<double>::quiet_NaN();
    if (c.name == "max_force") {
      const PredictionInterval *s = get("F_shaft_max"), *t = get("F_tip_max");
      if (s && t) upper = std::max(s->upper, t->upper);
    } else if (c.name == "max_cone_force") {
      if (const auto* q = get("Q_T_max")) upper = q->upper;
    } else if (c.name == "energy_budget") {
      if (const auto* q = get("energy")) upper = q->upper;
    } else if (c.name == "max_cycles") {
      if (const auto* q = get("cycles")) upper = c.value + q->half_width;
    } else if (c.name == "max_diameter" || c.name == "max_mass") {
      upper = c.value;  // geometry: the calibrated parameters do not change it
    }
    if (std::isnan(upper)) continue;
    c.upper = upper;
    c.half_width = upper - c.value;
    c.margin_upper = (c.limit - upper) / c.limit;
    if (u.used_for_limits) {
      c.margin = c.margin_upper;
      c.binding = c.margin >= 0 && c.margin < 0.02;
    }
  }
}

namespace {

// the upper bounds of `u` against the limits: "" when all hold, else which do not
std::string UpperBoundsOver(const DesignUncertainty& u, const RunMeasures& m, const SizingSpec& spec) {
  const SizingLimits& L = spec.limits;
  std::vector<std::string> over;
  auto check = [&](const char* name, double upper, double limit, const char* unit) {
    if (limit > 0 && !(upper <= limit))
      over.push_back(std::string(name) + " (upper bound " + Num(upper) + " " + unit + " over the limit " + Num(limit) + ")");
  };
  const PredictionInterval *shaft = u.Find("F_shaft_max"), *tip = u.Find("F_tip_max"), *cone = u.Find("Q_T_max"),
                           *energy = u.Find("energy"), *cycles = u.Find("cycles");
  check("max_force", std::max(shaft->upper, tip->upper), L.max_force, "N");
  check("max_cone_force", cone->upper, L.max_cone_force, "N");
  check("energy_budget", energy->upper, L.energy_budget, "J");
  check("max_cycles", m.cycles + cycles->half_width, spec.max_cycles, "cycles");
  return Join(over, ", ");
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

SizingResult SizeProbeWithConfidence(const Scene& base, SizingSpec spec, const CalibrationCovariance* cov,
                                     const ConfidenceSpec& cs) {
  auto t0 = Clock::now();
  if (cs.confidence == 0.0) {
    SizingResult r = SizeProbe(base, spec);
    if (cov && r.feasible) {
      DesignUncertainty u = PropagateToDesign(*cov, r.scene, spec.target_depth, cs.report, cs.propagation);
      u.rounds = 1;
      AttachIntervals(r, u);
      r.wall_time_s = Seconds(t0);
    }
    return r;
  }
  NormalQuantile(cs.confidence, "size --confidence");
  if (!cov) throw InputError("size --confidence: needs the calibration's covariance (--calibration FILE)");
  if (cs.max_rounds < 1) throw InputError("size: max_rounds = " + std::to_string(cs.max_rounds) + ": must be >= 1");
  if (cs.candidates < 1) throw InputError("size: candidates = " + std::to_string(cs.candidates) + ": must be >= 1");
  spec.box = spec.box.ranges.empty() ? DefaultSizingBox(base, spec.limits) : spec.box;

  // each round: a search with the allowances, then its feasible candidates, best first, each
  // judged by its own intervals; the first whose upper bounds meet the limits is the design
  LimitAllowances a;
  std::vector<std::string> notes;
  long runs = 0, evaluations = 0, full_runs = 0;
  SizingResult search;
  std::string last_over;
  for (int round = 1; round <= cs.max_rounds; ++round) {
    spec.allowances = a;
    std::string allowances = "allowances: shaft " + Num(100 * a.shaft_force, 3) + " %, tip " + Num(100 * a.tip_force, 3) +
                             " %, cone " + Num(100 * a.cone_force, 3) + " %, energy " + Num(100 * a.energy, 3) +
                             " %, cycles " + Num(100 * a.cycles, 3) + " %";
    search = SizeProbe(base, spec);
    evaluations += search.evaluations;
    full_runs += search.full_runs;
    if (!search.feasible) {
      notes.push_back("round " + std::to_string(round) + " (" + allowances + "): NO DESIGN");
      search.message = "at confidence " + Num(cs.confidence) + " (" + allowances + "): " + search.message;
      break;
    }
    std::vector<double> rel_shaft, rel_tip, rel_cone, rel_energy, rel_cycles;
    auto rel = [](const DesignUncertainty& u, const char* name) {
      const PredictionInterval* q = u.Find(name);
      return q->value > 0 && std::isfinite(q->half_width) ? q->half_width / q->value : 0.0;
    };
    size_t checked = 0;
    for (const auto& x : search.candidates) {
      if (checked == static_cast<size_t>(cs.candidates)) break;
      Scene s = SizedScene(base, spec, x);
      DesignUncertainty u;
      try {
        u = PropagateToDesign(*cov, s, spec.target_depth, cs.confidence, cs.propagation);
      } catch (const InputError&) {
        continue;  // the candidate does not run with the calibrated values (never happens for a full-run point)
      }
      ++checked;
      runs += u.runs;
      RunMeasures m = MeasureRun(s, rom::RunCycles(s), spec.target_depth);
      std::string over = UpperBoundsOver(u, m, spec);
      rel_shaft.push_back(rel(u, "F_shaft_max"));
      rel_tip.push_back(rel(u, "F_tip_max"));
      rel_cone.push_back(rel(u, "Q_T_max"));
      rel_energy.push_back(rel(u, "energy"));
      rel_cycles.push_back(rel(u, "cycles"));
      if (!over.empty()) {
        last_over = over;
        continue;
      }
      // the design: SizeProbe's verification and report for this point (the box fixed at it)
      SizingSpec fixed = spec;
      fixed.allowances = LimitAllowances{};
      fixed.seeds = {1};
      for (size_t i = 0; i < fixed.box.ranges.size(); ++i) fixed.box.ranges[i].lower = fixed.box.ranges[i].upper = x[i];
      SizingResult r = SizeProbe(base, fixed);
      r.box = search.box;
      r.starts = search.starts;
      r.converged = search.converged;
      r.convergence = search.convergence;
      r.candidates = search.candidates;
      r.evaluations = evaluations;
      r.full_runs = full_runs + r.full_runs;
      u.used_for_limits = true;
      AttachIntervals(r, u);
      notes.push_back("round " + std::to_string(round) + " (" + allowances + "): candidate " + std::to_string(checked) +
                      " of the search's " + std::to_string(search.candidates.size()) +
                      " feasible designs (best objective first) is the first whose upper bounds meet the limits");
      r.uncertainty.rounds = round;
      r.uncertainty.round_notes = notes;
      r.uncertainty.runs = runs;
      double nominal_best = HUGE_VAL;
      for (const auto& st : search.starts)
        if (st.feasible) nominal_best = std::min(nominal_best, st.objective);
      // what limits it, at the upper bounds (the fixed box's own sentence would speak of the box)
      std::vector<std::string> binds;
      for (const auto& c : r.constraints)
        if (c.binding)
          binds.push_back(c.name + " (" + Num(c.value) + " + " + Num(c.half_width) + " = " + Num(c.upper) + " " + c.unit +
                          " of " + Num(c.limit) + " " + c.unit + ", margin " + Num(100 * c.margin_upper, 2) + " %)");
      r.limited_by = (binds.empty() ? std::string("No limit binds at the upper bounds")
                                    : "Limited at the upper bounds of the " + Num(cs.confidence) + " intervals by " +
                                          Join(binds, "; ")) +
                     ": the search's best design whose upper bounds meet the limits (candidate " +
                     std::to_string(checked) + " of round " + std::to_string(round) + ", objective " +
                     Num(spec.objective == "cycles" ? r.measures.cycles_to_depth : r.measures.energy_to_depth) +
                     (spec.objective == "cycles" ? " cycles" : " J") + "; the search's best nominally " + Num(nominal_best) +
                     ").";
      r.wall_time_s = Seconds(t0);
      return r;
    }
    notes.push_back("round " + std::to_string(round) + " (" + allowances + "): none of " + std::to_string(checked) +
                    " candidates keeps its upper bounds within the limits (last: " + last_over + ")");
    // the next allowances: the median relative half-widths of the candidates checked (a design next
    // to a regime change has a huge sd that says nothing about the others)
    a.shaft_force = std::max(a.shaft_force, 1.02 * Median(rel_shaft));
    a.tip_force = std::max(a.tip_force, 1.02 * Median(rel_tip));
    a.cone_force = std::max(a.cone_force, 1.02 * Median(rel_cone));
    a.energy = std::max(a.energy, 1.02 * Median(rel_energy));
    a.cycles = std::max(a.cycles, 1.02 * Median(rel_cycles));
    if (round == cs.max_rounds) {
      search.feasible = false;
      search.message = "at confidence " + Num(cs.confidence) + " no design of " + std::to_string(round) +
                       " search rounds keeps its upper bounds within the limits: " + last_over;
    }
  }
  search.feasible = false;
  search.evaluations = evaluations;
  search.full_runs = full_runs;
  search.wall_time_s = Seconds(t0);
  return search;
}

}  // namespace burrow::calibration
