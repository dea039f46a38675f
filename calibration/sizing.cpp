#include "calibration/sizing.h"

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>

#include "common/error.h"
#include "rom/cycle.h"
#include "rom/probe_geometry.h"

namespace burrow::calibration {
namespace {

// design vector u in [0, 1]^4 -> scene
struct Box {
  double D_lo, D_hi, L_lo, L_hi, f_lo, f_hi, er_lo, er_hi;
};

Scene Design(const Scene& base, const Box& b, const double* u) {
  Scene s = base;
  double ratio = base.probe.cone_diameter / base.probe.shaft_diameter;
  double D = b.D_lo * std::pow(b.D_hi / b.D_lo, u[0]);
  s.probe.shaft_diameter = D;
  s.probe.cone_diameter = ratio * D;
  s.probe.neck_length = base.probe.neck_length / base.probe.cone_diameter * s.probe.cone_diameter;
  s.probe.tip_length = base.probe.tip_length / base.probe.cone_diameter * s.probe.cone_diameter;
  s.probe.shaft_length = b.L_lo + u[1] * (b.L_hi - b.L_lo);
  s.cycle.target_fraction = b.f_lo + u[2] * (b.f_hi - b.f_lo);
  s.cycle.ER_S_max = b.er_lo + u[3] * (b.er_hi - b.er_lo);
  return s;
}

struct Eval {
  bool ok = false;
  double advance = 0, W = 0, F = 0, mass = 0, D_exp = 0, cycles = 0, energy = 0;
};

Eval Evaluate(const Scene& s, double depth_to_go) {
  Eval e;
  try {
    ValidateScene(s);
  } catch (const InputError&) {
    return e;
  }
  RunSummary r = rom::RunCycles(s);
  if (r.status != RunStatus::Ok || r.advance_per_cycle <= 0) return e;
  e.ok = true;
  e.advance = r.advance_per_cycle;
  e.W = r.work.total();
  e.F = std::max(r.F_S_r_target, r.F_Tcyl_r_target);
  e.mass = rom::MakeProbeGeometry(s.probe).mass_shaft + rom::MakeProbeGeometry(s.probe).mass_tip;
  e.D_exp = s.probe.shaft_diameter * (1.0 + s.cycle.ER_S_max);
  e.cycles = depth_to_go / e.advance;  // continuous estimate from one cycle
  e.energy = e.cycles * e.W;
  return e;
}

struct Problem {
  const Scene* base;
  const SizingSpec* spec;
  Box box;
  double depth_to_go;
  long evals = 0;
};

// constraint values c(u) <= 0, scaled by their limits
std::vector<double> Constraints(const Problem& p, const Eval& e) {
  const SizingLimits& L = p.spec->limits;
  std::vector<double> c;
  if (!e.ok) return std::vector<double>(5, 1.0);
  c.push_back(L.max_force > 0 ? e.F / L.max_force - 1.0 : -1.0);
  c.push_back(L.max_diameter > 0 ? e.D_exp / L.max_diameter - 1.0 : -1.0);
  c.push_back(L.max_mass > 0 ? e.mass / L.max_mass - 1.0 : -1.0);
  c.push_back(L.energy_budget > 0 ? e.energy / L.energy_budget - 1.0 : -1.0);
  c.push_back(e.cycles / p.spec->max_cycles - 1.0);
  return c;
}

double Objective(unsigned n, const double* u, double*, void* data) {
  auto* p = static_cast<Problem*>(data);
  ++p->evals;
  (void)n;
  Eval e = Evaluate(Design(*p->base, p->box, u), p->depth_to_go);
  if (!e.ok) return 1e6;  // a design that cannot burrow: far from the optimum, never an exception
  return p->spec->objective == "cycles" ? e.cycles : e.energy;
}

void ConstraintsFn(unsigned m, double* result, unsigned, const double* u, double*, void* data) {
  auto* p = static_cast<Problem*>(data);
  Eval e = Evaluate(Design(*p->base, p->box, u), p->depth_to_go);
  std::vector<double> c = Constraints(*p, e);
  for (unsigned i = 0; i < m; ++i) result[i] = c[i];
}

}  // namespace

SizingResult SizeProbe(const Scene& base, const SizingSpec& spec) {
  if (!(spec.target_depth > base.ip.depth))
    throw InputError("size --depth = " + FormatValue(spec.target_depth) + " m: must exceed the initial penetration depth " +
                     FormatValue(base.ip.depth) + " m (ip.depth)");
  if (spec.objective != "energy" && spec.objective != "cycles")
    throw InputError("size --objective = \"" + spec.objective + "\": must be energy or cycles");
  const SizingLimits& L = spec.limits;
  for (auto [name, v] : {std::pair{"--max-force", L.max_force}, {"--max-expansion", L.max_expansion},
                         {"--max-diameter", L.max_diameter}, {"--max-mass", L.max_mass}, {"--energy", L.energy_budget}})
    if (!(v >= 0) || !std::isfinite(v))
      throw InputError(std::string("size ") + name + " = " + FormatValue(v) + ": must be >= 0 (0: no limit)");
  // in the field there is no chamber: make the scene's chamber deep and wide enough for the depth
  Scene field = base;
  field.chamber.height = std::max(base.chamber.height, 1.5 * spec.target_depth + 0.2);
  field.chamber.diameter = std::max(base.chamber.diameter, 1.0);
  double er_hi = L.max_expansion > 0 ? std::min(L.max_expansion, 5.0) : base.cycle.ER_S_max;
  Problem p{&field, &spec, Box{0.01, 0.2, 0.05, 0.5, 0.5, 0.95, std::min(0.1, er_hi), er_hi}, spec.target_depth - base.ip.depth};

  nlopt::opt opt(nlopt::LN_COBYLA, 4);
  opt.set_lower_bounds(std::vector<double>(4, 0.0));
  opt.set_upper_bounds(std::vector<double>(4, 1.0));
  opt.set_min_objective(Objective, &p);
  opt.add_inequality_mconstraint(ConstraintsFn, &p, std::vector<double>(5, 1e-4));
  opt.set_maxeval(static_cast<int>(spec.evaluations));
  opt.set_xtol_rel(1e-4);
  opt.set_initial_step(0.1);
  // start from the scene's own probe (clamped into the box)
  std::vector<double> u = {
      std::clamp(std::log(base.probe.shaft_diameter / 0.01) / std::log(0.2 / 0.01), 0.0, 1.0),
      std::clamp((base.probe.shaft_length - 0.05) / 0.45, 0.0, 1.0),
      std::clamp((base.cycle.target_fraction - 0.5) / 0.45, 0.0, 1.0),
      p.box.er_hi > p.box.er_lo ? std::clamp((base.cycle.ER_S_max - p.box.er_lo) / (p.box.er_hi - p.box.er_lo), 0.0, 1.0) : 0.0};
  double f = 0.0;
  try {
    opt.optimize(u, f);
  } catch (const std::exception&) {
    // COBYLA's roundoff-limited stop still leaves its best point in u
  }

  SizingResult res;
  res.evaluations = p.evals;
  const char* var[] = {"shaft diameter", "shaft length", "target fraction", "ER_S_max"};
  for (int i = 0; i < 4; ++i)
    if ((u[i] < 1e-3 || u[i] > 1 - 1e-3) && !(i == 3 && p.box.er_hi <= p.box.er_lo)) res.at_bounds.push_back(var[i]);
  Scene best = Design(field, p.box, u.data());
  Eval e = Evaluate(best, p.depth_to_go);
  res.shaft_diameter = best.probe.shaft_diameter, res.cone_diameter = best.probe.cone_diameter;
  res.shaft_length = best.probe.shaft_length, res.target_fraction = best.cycle.target_fraction;
  res.ER_S_max = best.cycle.ER_S_max;
  res.mass = e.mass;
  res.advance_per_cycle = e.advance;
  std::vector<double> c = Constraints(p, e);
  const char* names[] = {"max_force", "max_diameter", "max_mass", "energy_budget", "max_cycles"};
  double values[] = {e.F, e.D_exp, e.mass, e.energy, e.cycles};
  double limits[] = {L.max_force, L.max_diameter, L.max_mass, L.energy_budget, static_cast<double>(spec.max_cycles)};
  double worst = -1e300;
  std::string worst_name;
  for (int i = 0; i < 5; ++i) {
    if (limits[i] <= 0) continue;
    double margin = -c[i];
    res.constraints.push_back({names[i], values[i], limits[i], margin, margin < 0.02});
    if (c[i] > worst) worst = c[i], worst_name = names[i];
  }
  if (!e.ok) {
    res.message = "no design burrows: the best candidate cannot complete a cycle (anchor slip or no advance)";
    return res;
  }
  if (worst > 1e-3) {
    res.message = "no design meets the limits: " + worst_name + " binds (best candidate exceeds it by " +
                  FormatValue(std::round(worst * 1000) / 10) + " %)";
    return res;
  }
  // verify with the full multi-cycle run to the depth
  Scene v = best;
  v.cycle.target_depth = spec.target_depth;
  v.cycle.cycles = spec.max_cycles;
  res.verification = rom::RunCycles(v);
  res.cycles = res.verification.cycles_completed;
  res.energy = res.verification.work.total();
  res.feasible = res.verification.status == RunStatus::Ok;
  if (!res.feasible) res.message = std::string("the design stops before the depth: ") + RunStatusName(res.verification.status) + " " + res.verification.message;
  else if (L.energy_budget > 0 && res.energy > L.energy_budget * 1.001) {
    res.feasible = false;
    res.message = "no design meets the limits: energy_budget binds in the verification run (" +
                  FormatValue(res.energy) + " J > " + FormatValue(L.energy_budget) + " J)";
  }
  return res;
}

}  // namespace burrow::calibration
