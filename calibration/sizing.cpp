#include "calibration/sizing.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <nlopt.hpp>
#include <thread>

#include "common/error.h"
#include "common/params.h"
#include "common/text.h"
#include "rom/cycle.h"
#include "rom/probe_geometry.h"

namespace burrow::calibration {
namespace {

bool RunOk(const RunSummary& r) { return r.status == RunStatus::Ok; }
std::string StatusWord(const RunSummary& r) { return RunStatusName(r.status); }

constexpr double kBindingMargin = 0.02;   // a limit binds when its margin is below 2 %
constexpr double kInvalid = 1e6;         // constraint value of a design the scene validation rejects
constexpr double kAgreement = 0.01;       // two starts agree when their objectives differ by < 1 %

std::string Num(double v, int digits = 4) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::string Unit(const std::string& u) { return u == "-" ? "" : " " + u; }

std::string Fixed(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

// ---- the design vector: free box variables in [0, 1] -> values in scene units
double ToValue(const BoxRange& r, double u) {
  if (r.upper <= r.lower) return r.lower;
  return r.log ? r.lower * std::pow(r.upper / r.lower, u) : r.lower + u * (r.upper - r.lower);
}
double ToUnit(const BoxRange& r, double v) {
  if (r.upper <= r.lower) return 0.0;
  double u = r.log ? std::log(v / r.lower) / std::log(r.upper / r.lower) : (v - r.lower) / (r.upper - r.lower);
  return std::clamp(u, 0.0, 1.0);
}

// the scene for design values (box order: shaft_diameter, shaft_length, target_fraction, ER_S_max)
Scene DesignScene(const Scene& field, const std::vector<double>& x) {
  Scene s = field;
  double ratio = field.probe.cone_diameter / field.probe.shaft_diameter;
  s.probe.shaft_diameter = x[0];
  s.probe.cone_diameter = ratio * x[0];
  s.probe.neck_length = field.probe.neck_length / field.probe.cone_diameter * s.probe.cone_diameter;
  s.probe.tip_length = field.probe.tip_length / field.probe.cone_diameter * s.probe.cone_diameter;
  s.probe.shaft_length = x[1];
  s.cycle.target_fraction = x[2];
  s.cycle.ER_S_max = x[3];
  return s;
}

// constraint order; c_i = value / limit - 1 <= 0 (unused ones at -1)
enum ConstraintIndex { kForce, kCone, kDiameter, kMass, kEnergy, kCycles, kDepth, kConstraintCount };
const char* kConstraintNames[kConstraintCount] = {"max_force", "max_cone_force", "max_diameter", "max_mass",
                                                   "energy_budget", "max_cycles", "depth"};
const char* kConstraintUnits[kConstraintCount] = {"N", "N", "m", "kg", "J", "-", "m"};

struct Candidate {
  RunMeasures m;
  double objective = 0.0;
  std::array<double, kConstraintCount> c{};
  double violation = 0.0;  // largest c_i (> 0: infeasible)
};

void Judge(Candidate& k, const SizingSpec& spec, double depth_to_go) {
  const SizingLimits& L = spec.limits;
  const RunMeasures& m = k.m;
  const LimitAllowances& A = spec.allowances;
  auto rel = [](double v, double limit) { return limit > 0 ? v / limit - 1.0 : -1.0; };
  k.c[kForce] = rel(std::max(m.F_shaft_max * (1 + A.shaft_force), m.F_tip_max * (1 + A.tip_force)), L.max_force);
  k.c[kCone] = rel(m.Q_T_max * (1 + A.cone_force), L.max_cone_force);
  k.c[kDiameter] = rel(m.D_expanded, L.max_diameter);
  k.c[kMass] = rel(m.mass, L.max_mass);
  k.c[kEnergy] = rel(m.energy * (1 + A.energy), L.energy_budget);
  k.c[kCycles] = rel((m.reached ? m.cycles : m.cycles_to_depth) * (1 + A.cycles), spec.max_cycles);
  k.c[kDepth] = m.screened ? 0.0 : (m.reached ? -1.0 : std::max(1e-3, (spec.target_depth - m.depth_reached) / depth_to_go));
  k.violation = *std::max_element(k.c.begin(), k.c.end());
  k.objective = spec.objective == "cycles" ? m.cycles_to_depth : m.energy_to_depth;
}

struct Problem {
  const Scene* field;
  const SizingSpec* spec;
  const SizingBox* box;
  std::vector<int> free;  // indices of the free box variables
  double depth_to_go;
  long evals = 0, full_runs = 0;
  // one-entry cache: NLopt asks for the objective and then the constraints at the same point
  std::vector<double> last_u;
  Candidate last;
  // the best full-run feasible point and the full-run point closest to feasibility
  bool have_feasible = false, have_closest = false;
  Candidate best, closest, closest_screened;
  std::vector<double> best_x, closest_x, closest_screened_x;
  bool have_closest_screened = false;
  std::vector<std::pair<double, std::vector<double>>> feasible_pool;  // (objective, u) of feasible full runs

  std::vector<double> Values(const double* u) const {
    std::vector<double> x;
    for (const auto& r : box->ranges) x.push_back(r.lower);
    for (size_t i = 0; i < free.size(); ++i) x[free[i]] = ToValue(box->ranges[free[i]], u[i]);
    return x;
  }
};

// The whole-run measures of the design x. Screening, never a result: a design is judged without
// its full run only when it certainly or almost certainly breaks a limit -- its geometry, its first
// cycle (whose maxima are lower bounds of the run's), or one cycle with the probe installed one
// advance above the target depth (the last cycle's forces within a few %; screened beyond 10 %).
Candidate Evaluate(const Problem& p, const std::vector<double>& x, bool* full_run) {
  const SizingSpec& spec = *p.spec;
  const SizingLimits& L = spec.limits;
  Candidate k;
  Scene s = DesignScene(*p.field, x);
  *full_run = false;
  try {
    ValidateScene(s);
  } catch (const InputError& e) {
    k.m.status = "invalid_input";
    k.m.message = e.what();
    k.m.cycles_to_depth = 10.0 * spec.max_cycles;
    k.m.energy_to_depth = 1e12;
    for (double& c : k.c) c = kInvalid;  // worse than any design that runs
    k.violation = kInvalid;
    k.objective = spec.objective == "cycles" ? k.m.cycles_to_depth : k.m.energy_to_depth;
    return k;
  }
  auto one_cycle = [&](double depth) {
    Scene one = s;
    one.ip.depth = depth;
    one.cycle.cycles = 1;
    one.cycle.target_depth = 0.0;
    return MeasureRun(s, rom::RunCycles(one), spec.target_depth);
  };
  auto over = [](double v, double limit, double factor) { return limit > 0 && v > factor * limit; };
  // the first cycle: a failure here is the full run's failure; its maxima are lower bounds
  RunMeasures m1 = one_cycle(s.ip.depth);
  if (m1.cycles < 1) {
    *full_run = true;
    k.m = m1;
    Judge(k, spec, p.depth_to_go);
    return k;
  }
  const LimitAllowances& A = spec.allowances;
  auto force = [&](const RunMeasures& r) {
    return std::max(r.F_shaft_max * (1 + A.shaft_force), r.F_tip_max * (1 + A.tip_force));
  };
  bool certain = over(force(m1), L.max_force, 1.0) || over(m1.Q_T_max * (1 + A.cone_force), L.max_cone_force, 1.0) ||
                 over(m1.D_expanded, L.max_diameter, 1.0) || over(m1.mass, L.max_mass, 1.0);
  RunMeasures screened = m1;
  if (!certain) {
    // one cycle near the bottom: the deepest cycle's forces, and with the first the run's estimates
    double deep = std::max(s.ip.depth, spec.target_depth - m1.advance_first);
    RunMeasures md = one_cycle(deep);
    if (md.cycles == 1) {
      if (md.F_shaft_max > screened.F_shaft_max) screened.F_shaft_max = md.F_shaft_max, screened.F_shaft_cycle = 0;
      if (md.F_tip_max > screened.F_tip_max) screened.F_tip_max = md.F_tip_max, screened.F_tip_cycle = 0;
      screened.Q_T_max = std::max(screened.Q_T_max, md.Q_T_max);
      double adv = 0.5 * (m1.advance_first + md.advance_first);
      double n = adv > 0 ? p.depth_to_go / adv : 1e9;
      screened.cycles_to_depth = n;
      screened.energy_to_depth = 0.5 * (m1.energy + md.energy) * n;
      certain = over(force(screened), L.max_force, 1.1) ||
                over(screened.Q_T_max * (1 + A.cone_force), L.max_cone_force, 1.1) ||
                n * (1 + A.cycles) > 1.5 * spec.max_cycles ||
                over(screened.energy_to_depth * (1 + A.energy), L.energy_budget, 1.5);
    }
  } else {
    screened.cycles_to_depth = m1.advance_first > 0 ? p.depth_to_go / m1.advance_first : 1e9;
    screened.energy_to_depth = m1.energy * screened.cycles_to_depth;
  }
  if (certain) {
    screened.screened = true;
    screened.reached = false;
    screened.energy = screened.energy_to_depth;  // the estimate, for the energy limit's ranking
    k.m = screened;
    Judge(k, spec, p.depth_to_go);
    return k;
  }
  // the whole run to the target depth
  *full_run = true;
  k.m = MeasureRun(s, rom::RunCycles(s), spec.target_depth);
  Judge(k, spec, p.depth_to_go);
  return k;
}

const Candidate& EvaluateCached(Problem& p, const double* u) {
  std::vector<double> uu(u, u + p.free.size());
  if (uu == p.last_u && !p.last_u.empty()) return p.last;
  ++p.evals;
  std::vector<double> x = p.Values(u);
  bool full = false;
  p.last = Evaluate(p, x, &full);
  p.last_u = uu;
  const Candidate& k = p.last;
  if (full) {
    ++p.full_runs;
    if (k.violation <= 0.0 && (!p.have_feasible || k.objective < p.best.objective)) {
      p.best = k;
      p.best_x = x;
      p.have_feasible = true;
    }
    if (k.violation <= 0.0) p.feasible_pool.emplace_back(k.objective, uu);
    if (!p.have_closest || k.violation < p.closest.violation) {
      p.closest = k;
      p.closest_x = x;
      p.have_closest = true;
    }
  } else if (!p.have_closest_screened || k.violation < p.closest_screened.violation) {
    p.closest_screened = k;
    p.closest_screened_x = x;
    p.have_closest_screened = true;
  }
  return p.last;
}

double ObjectiveFn(unsigned, const double* u, double*, void* data) {
  return EvaluateCached(*static_cast<Problem*>(data), u).objective;
}

void ConstraintsFn(unsigned m, double* result, unsigned, const double* u, double*, void* data) {
  const Candidate& k = EvaluateCached(*static_cast<Problem*>(data), u);
  for (unsigned i = 0; i < m; ++i) result[i] = k.c[i];
}

// one start: ISRES over the box, then COBYLA from its best point
SizingStart RunStart(const Scene& field, const SizingSpec& spec, const SizingBox& box, const std::vector<int>& free,
                     double depth_to_go, unsigned seed, Problem* out) {
  Problem& p = *out;
  p.field = &field;
  p.spec = &spec;
  p.box = &box;
  p.free = free;
  p.depth_to_go = depth_to_go;
  SizingStart st;
  st.seed = seed;
  unsigned n = static_cast<unsigned>(free.size());
  // the starting point: the base scene's probe, clamped into the box
  std::vector<double> base_x = {field.probe.shaft_diameter, field.probe.shaft_length, field.cycle.target_fraction,
                                field.cycle.ER_S_max};
  std::vector<double> u(n);
  for (unsigned i = 0; i < n; ++i) u[i] = ToUnit(box.ranges[free[i]], base_x[free[i]]);
  if (n == 0) {
    EvaluateCached(p, u.data());
    st.termination = "no free variable";
  } else {
    nlopt::srand(seed);  // thread-local in NLopt: each start has its own stream
    std::vector<double> tol(kConstraintCount, 1e-6);
    {
      nlopt::opt g(nlopt::GN_ISRES, n);
      g.set_lower_bounds(std::vector<double>(n, 0.0));
      g.set_upper_bounds(std::vector<double>(n, 1.0));
      g.set_min_objective(ObjectiveFn, &p);
      g.add_inequality_mconstraint(ConstraintsFn, &p, tol);
      g.set_maxeval(static_cast<int>(std::max(1L, spec.global_evaluations)));
      // a smaller population than NLopt's 20 (n + 1): more generations within the budget
      g.set_population(static_cast<unsigned>(6 * (n + 1)));
      double f = 0;
      std::vector<double> ug = u;
      try {
        g.optimize(ug, f);
      } catch (const std::exception&) {
        // the tracked best points stay valid
      }
    }
    // polish: COBYLA from the global stage's best feasible points that lie apart (at most three,
    // 0.15 of the box apart), or from the point closest to feasibility; the budget is shared
    std::vector<std::vector<double>> seeds_u;
    std::vector<std::pair<double, std::vector<double>>> pool = p.feasible_pool;
    std::sort(pool.begin(), pool.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [f, uu] : pool) {
      bool apart = true;
      for (const auto& q : seeds_u) {
        double d = 0;
        for (unsigned i = 0; i < n; ++i) d = std::max(d, std::abs(q[i] - uu[i]));
        apart = apart && d > 0.15;
      }
      if (apart) seeds_u.push_back(uu);
      if (seeds_u.size() == 3) break;
    }
    if (seeds_u.empty() && p.have_closest) {
      for (unsigned i = 0; i < n; ++i) u[i] = ToUnit(box.ranges[free[i]], p.closest_x[free[i]]);
      seeds_u.push_back(u);
    }
    st.termination = seeds_u.empty() || spec.local_evaluations <= 0 ? "no local stage" : "";
    for (size_t k = 0; k < seeds_u.size() && spec.local_evaluations > 0; ++k) {
      u = seeds_u[k];
      nlopt::opt l(nlopt::LN_COBYLA, n);
      l.set_lower_bounds(std::vector<double>(n, 0.0));
      l.set_upper_bounds(std::vector<double>(n, 1.0));
      l.set_min_objective(ObjectiveFn, &p);
      l.add_inequality_mconstraint(ConstraintsFn, &p, tol);
      l.set_maxeval(static_cast<int>(std::max(1L, spec.local_evaluations / static_cast<long>(seeds_u.size()))));
      l.set_xtol_abs(1e-4);
      l.set_ftol_rel(1e-6);
      std::vector<double> step(n);
      for (unsigned i = 0; i < n; ++i) step[i] = std::max(0.01, std::min(0.05, std::max(u[i], 1.0 - u[i]) * 0.5));
      l.set_initial_step(step);
      double f = 0;
      std::string t;
      try {
        nlopt::result res = l.optimize(u, f);
        t = res == nlopt::MAXEVAL_REACHED ? "budget used up"
            : res == nlopt::XTOL_REACHED  ? "step below 1e-4 of the box"
            : res == nlopt::FTOL_REACHED  ? "objective change below 1e-6"
                                          : "NLopt code " + std::to_string(int(res));
      } catch (const std::exception& e) {
        t = std::string("stopped: ") + e.what();
      }
      st.termination += (k ? "; " : "") + std::string("local ") + std::to_string(k + 1) + ": " + t;
    }
  }
  st.feasible = p.have_feasible;
  if (p.have_feasible) {
    st.objective = p.best.objective;
    st.design = p.best_x;
  }
  else if (p.have_closest) {
    st.objective = p.closest.objective;
    st.design = p.closest_x;
  }
  st.evaluations = p.evals;
  st.full_runs = p.full_runs;
  return st;
}

// in the field there is no chamber: the scene's chamber deep and wide enough for the depth
Scene FieldScene(const Scene& base, const SizingSpec& spec) {
  Scene field = base;
  field.chamber.height = std::max(base.chamber.height, 1.5 * spec.target_depth + 0.2);
  field.chamber.diameter = std::max(base.chamber.diameter, 1.0);
  field.cycle.target_depth = spec.target_depth;
  field.cycle.cycles = spec.max_cycles;
  return field;
}

std::string ObjectiveText(const std::string& objective, double v) {
  return objective == "cycles" ? Num(v) + " cycles" : Num(v) + " J";
}

}  // namespace

const PredictionInterval* DesignUncertainty::Find(const std::string& name) const {
  for (const auto& q : quantities)
    if (q.name == name) return &q;
  return nullptr;
}

const BoxRange* SizingBox::Find(const std::string& key) const {
  for (const auto& r : ranges)
    if (r.key == key) return &r;
  return nullptr;
}

SizingBox DefaultSizingBox(const Scene& base, const SizingLimits& limits) {
  double er_hi = limits.max_expansion > 0 ? std::min(limits.max_expansion, 5.0) : base.cycle.ER_S_max;
  SizingBox b;
  b.ranges = {{"shaft_diameter", "probe.shaft_diameter", "m", 0.01, 0.2, true},
              {"shaft_length", "probe.shaft_length", "m", 0.05, 0.5, false},
              {"target_fraction", "cycle.target_fraction", "-", 0.5, 0.95, false},
              {"ER_S_max", "cycle.ER_S_max", "-", std::min(0.1, er_hi), er_hi, false}};
  return b;
}

void ApplyBoxOverride(SizingBox& box, const std::string& text, const SizingLimits& limits) {
  std::vector<std::string> keys;
  for (const auto& r : box.ranges) keys.push_back(r.key);
  auto eq = text.find('=');
  std::string key = Trim(text.substr(0, eq));
  BoxRange* r = nullptr;
  for (auto& x : box.ranges)
    if (x.key == key) r = &x;
  if (eq == std::string::npos || !r)
    throw InputError("size --box \"" + text + "\": unknown design variable \"" + key + "\"" + DidYouMean(key, keys) +
                     "; allowed: " + Join(keys, ", ") + " (as KEY=LO:HI)");
  std::string range = Trim(text.substr(eq + 1));
  auto colon = range.find(':');
  auto number = [&](const std::string& t, double* v) {
    std::string s = Trim(t);
    char* end = nullptr;
    *v = std::strtod(s.c_str(), &end);
    return !s.empty() && end == s.c_str() + s.size() && std::isfinite(*v);
  };
  double lo = 0, hi = 0;
  if (colon == std::string::npos || !number(range.substr(0, colon), &lo) || !number(range.substr(colon + 1), &hi))
    throw InputError("size --box " + key + " = \"" + range + "\": must be LO:HI, two finite numbers [" + r->unit + "]");
  if (lo > hi)
    throw InputError("size --box " + key + " = " + FormatValue(lo) + ":" + FormatValue(hi) + " " + r->unit +
                     ": LO must not exceed HI");
  const ParamDef* def = FindParam(r->scene_key);
  BURROW_ASSERT(def, "box key without a scene key");
  for (double v : {lo, hi}) {
    try {
      def->Check(v / def->to_si);
    } catch (const InputError&) {
      throw InputError("size --box " + key + " = " + FormatValue(lo) + ":" + FormatValue(hi) + " " + r->unit +
                       ": both ends must be in the range of " + r->scene_key + ", " + def->RangeText() +
                       (r->unit == "-" ? "" : " " + r->unit));
    }
  }
  if (r->key == "ER_S_max" && limits.max_expansion > 0 && hi > limits.max_expansion)
    throw InputError("size --box ER_S_max = " + FormatValue(lo) + ":" + FormatValue(hi) + ": HI must not exceed --max-expansion = " +
                     FormatValue(limits.max_expansion));
  r->lower = lo;
  r->upper = hi;
}

RunMeasures MeasureRun(const Scene& scene, const RunSummary& run, double target_depth) {
  RunMeasures m;
  m.ran = true;
  m.status = StatusWord(run);
  m.message = run.message;
  m.cycles = run.cycles_completed;
  m.depth_reached = run.depth_reached;
  m.reached = RunOk(run) && run.depth_reached >= target_depth;
  m.energy = run.work.total();
  rom::ProbeGeometry g = rom::MakeProbeGeometry(scene.probe);
  m.mass = g.mass_shaft + g.mass_tip;
  m.D_expanded = scene.probe.shaft_diameter * (1.0 + scene.cycle.ER_S_max);
  // the largest forces over every stage of every cycle (the first cycle's targets included)
  m.F_shaft_max = run.F_S_r_target;
  m.F_shaft_cycle = 1;
  m.F_tip_max = run.F_Tcyl_r_target;
  m.F_tip_cycle = 1;
  m.Q_T_max = run.ip.Q_T_end;
  std::vector<double> shaft_adv(m.cycles + 1, 0.0), tip_adv(m.cycles + 1, 0.0), work(m.cycles + 2, 0.0);
  for (const auto& st : run.stages) {
    if (st.F_S_r_end > m.F_shaft_max) m.F_shaft_max = st.F_S_r_end, m.F_shaft_cycle = st.cycle;
    if (st.F_Tcyl_r_end > m.F_tip_max) m.F_tip_max = st.F_Tcyl_r_end, m.F_tip_cycle = st.cycle;
    m.Q_T_max = std::max(m.Q_T_max, st.Q_T_end);
    m.ER_S_max_reached = std::max(m.ER_S_max_reached, st.ER_S_end);
    if (st.cycle >= 1 && st.cycle <= m.cycles && st.stage == Stage::TAC) {
      shaft_adv[st.cycle] = st.shaft_advance;
      tip_adv[st.cycle] = st.tip_advance;
    }
    if (st.cycle >= 1 && st.cycle <= m.cycles + 1) work[st.cycle] += st.work;
  }
  if (m.cycles > 0) {
    m.advance_first = shaft_adv[1];
    m.advance_last = shaft_adv[m.cycles];
    double total = 0;
    for (int i = 1; i <= m.cycles; ++i) total += shaft_adv[i];
    m.advance_mean = total / m.cycles;
  }
  // smooth objectives: the last cycle counted by the fraction of it needed to reach the depth
  if (m.reached && m.cycles > 0) {
    double a = tip_adv[m.cycles];
    double frac = a > 0 ? std::clamp((target_depth - (run.depth_reached - a)) / a, 0.0, 1.0) : 1.0;
    m.cycles_to_depth = m.cycles - 1 + frac;
    m.energy_to_depth = m.energy - (1.0 - frac) * work[m.cycles];
  } else if (m.cycles > 0 && m.advance_mean > 0) {
    double rest = std::max(0.0, target_depth - run.depth_reached) / m.advance_mean;
    m.cycles_to_depth = m.cycles + rest;
    double W_cycle = 0;
    for (int i = 1; i <= m.cycles; ++i) W_cycle += work[i];
    m.energy_to_depth = m.energy + rest * W_cycle / m.cycles;
  } else {
    m.cycles_to_depth = 1e9;  // no cycle completed: far from any optimum
    m.energy_to_depth = 1e12;
  }
  return m;
}

SizingResult SizeProbe(const Scene& base, const SizingSpec& spec) {
  auto wall_start = std::chrono::steady_clock::now();
  if (!(spec.target_depth > base.ip.depth) || !std::isfinite(spec.target_depth))
    throw InputError("size --depth = " + FormatValue(spec.target_depth) + " m: must exceed the initial penetration depth " +
                     FormatValue(base.ip.depth) + " m (ip.depth)");
  if (spec.objective != "energy" && spec.objective != "cycles")
    throw InputError("size --objective = \"" + spec.objective + "\": must be energy or cycles");
  const SizingLimits& L = spec.limits;
  for (auto [name, v] : {std::pair{"--max-force", L.max_force}, {"--max-cone-force", L.max_cone_force},
                         {"--max-expansion", L.max_expansion}, {"--max-diameter", L.max_diameter},
                         {"--max-mass", L.max_mass}, {"--energy", L.energy_budget}})
    if (!(v >= 0) || !std::isfinite(v))
      throw InputError(std::string("size ") + name + " = " + FormatValue(v) + ": must be >= 0 (0: no limit)");
  if (spec.max_cycles < 1) throw InputError("size --max-cycles = " + std::to_string(spec.max_cycles) + ": must be >= 1");
  if (spec.global_evaluations < 1 || spec.local_evaluations < 0)
    throw InputError("size --evaluations = " + std::to_string(spec.global_evaluations) + ": must be >= 1");
  if (spec.seeds.empty()) throw InputError("size: at least one start (seed) is needed");
  SizingBox box = spec.box.ranges.empty() ? DefaultSizingBox(base, L) : spec.box;
  BURROW_ASSERT(box.ranges.size() == 4, "the sizing box has four variables");

  Scene field = FieldScene(base, spec);
  double depth_to_go = spec.target_depth - base.ip.depth;
  std::vector<int> free;
  for (int i = 0; i < 4; ++i)
    if (box.ranges[i].upper > box.ranges[i].lower) free.push_back(i);

  // the starts side by side (RunCycles and NLopt's random stream are per thread)
  size_t n_starts = spec.seeds.size();
  std::vector<Problem> problems(n_starts);
  std::vector<SizingStart> starts(n_starts);
  std::vector<std::exception_ptr> errors(n_starts);
  auto run = [&](size_t i) {
    try {
      starts[i] = RunStart(field, spec, box, free, depth_to_go, spec.seeds[i], &problems[i]);
    } catch (...) {
      errors[i] = std::current_exception();
    }
  };
  std::vector<std::thread> threads;
  for (size_t i = 1; i < n_starts; ++i) threads.emplace_back(run, i);
  run(0);
  for (auto& t : threads) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);

  SizingResult res;
  res.box = box;
  res.starts = starts;
  {
    std::vector<std::pair<double, std::vector<double>>> pool;
    for (auto& p : problems)
      for (const auto& [f, uu] : p.feasible_pool) pool.emplace_back(f, p.Values(uu.data()));
    std::stable_sort(pool.begin(), pool.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [f, x] : pool) {
      bool repeat = false;
      for (const auto& y : res.candidates) {
        double d = 0;
        for (size_t i = 0; i < x.size(); ++i) d = std::max(d, std::abs(x[i] - y[i]) / std::max(std::abs(y[i]), 1e-300));
        repeat = repeat || d < 1e-3;
      }
      if (!repeat) res.candidates.push_back(x);
    }
  }
  for (const auto& s : starts) res.evaluations += s.evaluations, res.full_runs += s.full_runs;

  // the result: the best feasible point of any start, else the candidate closest to the limits
  int best = -1;
  for (size_t i = 0; i < n_starts; ++i)
    if (problems[i].have_feasible && (best < 0 || problems[i].best.objective < problems[best].best.objective))
      best = static_cast<int>(i);
  std::vector<double> x;
  if (best >= 0) {
    x = problems[best].best_x;
  } else {
    const Candidate* c = nullptr;
    for (auto& p : problems) {
      if (p.have_closest && (!c || p.closest.violation < c->violation)) {
        c = &p.closest;
        x = p.closest_x;
      }
    }
    if (!c)
      for (auto& p : problems)
        if (p.have_closest_screened && (!c || p.closest_screened.violation < c->violation)) {
          c = &p.closest_screened;
          x = p.closest_screened_x;
        }
    if (!c) x = {box.ranges[0].lower, box.ranges[1].lower, box.ranges[2].lower, box.ranges[3].lower};
  }

  // the verification: the full run of the chosen design (the same run the search judged)
  res.scene = DesignScene(field, x);
  res.shaft_diameter = res.scene.probe.shaft_diameter;
  res.cone_diameter = res.scene.probe.cone_diameter;
  res.shaft_length = res.scene.probe.shaft_length;
  res.target_fraction = res.scene.cycle.target_fraction;
  res.ER_S_max = res.scene.cycle.ER_S_max;
  bool valid = true;
  try {
    ValidateScene(res.scene);
  } catch (const InputError&) {
    valid = false;
  }
  if (valid) res.verification = rom::RunCycles(res.scene);
  res.measures = MeasureRun(res.scene, res.verification, spec.target_depth);
  Candidate k;
  k.m = res.measures;
  Judge(k, spec, depth_to_go);
  const RunMeasures& m = res.measures;
  double values[kConstraintCount] = {m.F_max(), m.Q_T_max, m.D_expanded, m.mass, m.energy,
                                     static_cast<double>(m.cycles), m.depth_reached};
  double limits[kConstraintCount] = {L.max_force, L.max_cone_force, L.max_diameter, L.max_mass, L.energy_budget,
                                     static_cast<double>(spec.max_cycles), spec.target_depth};
  int worst = -1;
  for (int i = 0; i < kConstraintCount; ++i) {
    if (limits[i] <= 0) continue;
    double margin = i == kDepth ? (m.reached ? 0.0 : -k.c[kDepth]) : -k.c[i];
    if (i == kCycles && !m.reached) margin = -k.c[kCycles];
    res.constraints.push_back({kConstraintNames[i], kConstraintUnits[i], i == kCycles && !m.reached ? m.cycles_to_depth : values[i],
                               limits[i], margin, i != kDepth && margin >= 0 && margin < kBindingMargin});
    if (k.c[i] > 0 && (worst < 0 || k.c[i] > k.c[worst])) worst = i;
  }
  res.feasible = valid && k.violation <= 0.0;

  // what limits the design: a binding constraint, a box edge, or neither
  for (size_t j = 0; j < free.size(); ++j) {
    const BoxRange& r = box.ranges[free[j]];
    double u = ToUnit(r, x[free[j]]);
    if (u < 1e-3) res.at_bounds.push_back(r.key + " (lower edge " + Num(r.lower) + (r.unit == "-" ? "" : " " + r.unit) + ")");
    if (u > 1 - 1e-3) res.at_bounds.push_back(r.key + " (upper edge " + Num(r.upper) + (r.unit == "-" ? "" : " " + r.unit) + ")");
  }
  auto describe = [&](int i) -> std::string {
    switch (i) {
      case kForce:
        return m.F_tip_max >= m.F_shaft_max
                   ? "the tip anchor reaches " + Num(m.F_tip_max) + " N in cycle " + std::to_string(m.F_tip_cycle)
                   : "the shaft anchor reaches " + Num(m.F_shaft_max) + " N in cycle " + std::to_string(m.F_shaft_cycle);
      case kCone: return "the cone resistance reaches " + Num(m.Q_T_max) + " N";
      case kDiameter: return "the expanded shaft is " + Num(m.D_expanded) + " m across";
      case kMass: return "the probe weighs " + Num(m.mass) + " kg";
      case kEnergy: return "the run to the depth takes " + Num(m.energy) + " J";
      case kCycles: return "the run takes " + Num(m.reached ? m.cycles : m.cycles_to_depth) + " cycles";
      default: return "";
    }
  };
  if (res.feasible) {
    std::vector<std::string> binds;
    for (int i = 0; i < kConstraintCount; ++i)
      if (limits[i] > 0 && i != kDepth && -k.c[i] < kBindingMargin)
        binds.push_back(std::string(kConstraintNames[i]) + " (" + describe(i) + ", limit " + Num(limits[i]) + " " +
                        kConstraintUnits[i] + ", margin " + Fixed(-100 * k.c[i]) + " %)");
    std::string box_text = res.at_bounds.empty() ? "" : "the search box's edge holds " + Join(res.at_bounds, ", ") +
                                                            " (move it with --box KEY=LO:HI)";
    if (!binds.empty())
      res.limited_by = "Limited by " + Join(binds, "; ") + (box_text.empty() ? "" : "; and " + box_text) + ".";
    else if (!box_text.empty())
      res.limited_by = "No limit binds: " + box_text + ".";
    else {
      // neither: look for a failure edge next to the design (a 1 % step of the box that stops the run)
      std::vector<std::string> cliffs;
      for (size_t j = 0; j < free.size(); ++j) {
        const BoxRange& r = box.ranges[free[j]];
        for (double dir : {-1.0, 1.0}) {
          double u = ToUnit(r, x[free[j]]) + dir * 0.01;
          if (u < 0 || u > 1) continue;
          std::vector<double> xn = x;
          xn[free[j]] = ToValue(r, u);
          Scene sn = DesignScene(field, xn);
          try {
            ValidateScene(sn);
          } catch (const InputError&) {
            continue;
          }
          RunMeasures mn = MeasureRun(sn, rom::RunCycles(sn), spec.target_depth);
          ++res.full_runs;
          if (!mn.reached)
            cliffs.push_back(r.key + (dir > 0 ? " up to " : " down to ") + Num(xn[free[j]]) + Unit(r.unit) + " stops the run (" +
                             mn.status + " at " + Num(mn.depth_reached) + " m)");
        }
      }
      res.limited_by = cliffs.empty()
                           ? "Neither a limit nor the box binds: the objective's own optimum inside the box."
                           : "No limit binds: the design sits at the edge of the region where the probe burrows: " +
                                 Join(cliffs, "; ") + ".";
    }
  } else {
    std::string reason;
    if (!valid) {
      reason = "no valid design in the box";
    } else if (worst == kDepth || worst < 0) {
      reason = "the target depth " + Num(spec.target_depth) + " m cannot be reached: the closest candidate stops at " +
               Num(m.depth_reached) + " m (" + m.status + (m.message.empty() ? "" : ": " + m.message) + ")";
    } else {
      reason = std::string(kConstraintNames[worst]) + " cannot be met: in the candidate closest to the limits " +
               describe(worst) + ", over the limit of " + Num(limits[worst]) + " " + kConstraintUnits[worst] + " by " +
               Fixed(100 * k.c[worst]) + " %";
    }
    res.message = reason;
  }

  // convergence: the starts' best objectives side by side
  std::vector<std::string> vals;
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  bool all_feasible = true;
  for (const auto& s : starts) {
    vals.push_back("seed " + std::to_string(s.seed) + ": " + (s.feasible ? ObjectiveText(spec.objective, s.objective) : "no feasible point"));
    all_feasible = all_feasible && s.feasible;
    if (s.feasible) {
      lo = std::min(lo, s.objective);
      hi = std::max(hi, s.objective);
    }
  }
  if (starts.size() < 2) {
    res.converged = false;
    res.convergence = "one start only (" + vals[0] + "): convergence not checked";
  } else if (!res.feasible) {
    res.converged = false;
    res.convergence = "no start found a feasible point (" + Join(vals, ", ") + ")";
  } else {
    double spread = (hi - lo) / std::max(std::abs(lo), 1e-300);
    res.converged = all_feasible && spread < kAgreement;
    res.convergence = std::string(res.converged ? "converged: the starts agree within " : "NOT converged: the starts differ by ") +
                      (all_feasible ? Num(100 * spread, 2) + " %" : "feasibility") + " (" + Join(vals, ", ") + ")" +
                      (res.converged ? "" : "; the best is reported, raise --evaluations");
  }
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return res;
}

Scene SizedScene(const Scene& base, const SizingSpec& spec, const std::vector<double>& design) {
  BURROW_ASSERT(design.size() == 4, "a design has four values");
  return DesignScene(FieldScene(base, spec), design);
}

std::vector<double> BaseDesign(const Scene& base, const SizingBox& box) {
  std::vector<double> x = {base.probe.shaft_diameter, base.probe.shaft_length, base.cycle.target_fraction,
                           base.cycle.ER_S_max};
  for (size_t i = 0; i < x.size() && i < box.ranges.size(); ++i)
    x[i] = std::clamp(x[i], box.ranges[i].lower, box.ranges[i].upper);
  return x;
}

std::vector<std::string> DesignOverrides(const SizingResult& r) {
  const Scene& s = r.scene;
  std::vector<std::pair<std::string, double>> kv = {
      {"chamber.height", s.chamber.height},           {"chamber.diameter", s.chamber.diameter},
      {"probe.shaft_diameter", s.probe.shaft_diameter}, {"probe.cone_diameter", s.probe.cone_diameter},
      {"probe.neck_length", s.probe.neck_length},     {"probe.tip_length", s.probe.tip_length},
      {"probe.shaft_length", s.probe.shaft_length},   {"cycle.target_fraction", s.cycle.target_fraction},
      {"cycle.ER_S_max", s.cycle.ER_S_max},           {"cycle.target_depth", s.cycle.target_depth}};
  std::vector<std::string> out;
  for (const auto& [key, v] : kv) {
    const ParamDef* p = FindParam(key);
    BURROW_ASSERT(p, "design key missing from the parameter table");
    out.push_back(key + "=" + FormatValue(v / p->to_si));
  }
  out.push_back("cycle.cycles=" + std::to_string(s.cycle.cycles));
  return out;
}

}  // namespace burrow::calibration
