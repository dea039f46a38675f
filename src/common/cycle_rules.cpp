#include "common/cycle_rules.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace burrow {

double ShaftAnchorTarget(const CycleSpec& cycle, double F_S_r_peak) { return cycle.target_fraction * F_S_r_peak; }

double TipAnchorTarget(double Q_S_max, double Q_T_end, double soil_friction) {
  BURROW_ASSERT(soil_friction > 0.0, "soil friction must be > 0");
  return (Q_S_max + Q_T_end) / soil_friction;
}

bool IncrementSettling::Sample(double v, double settle_velocity) {
  ++steps;
  v_peak = std::max(v_peak, v);
  if (steps < kMinSteps) return false;
  return v < settle_velocity && v < v_peak && (v_peak >= settle_velocity || v < 0.5 * v_peak);
}

double AdvanceLimit(const CycleSpec& cycle, double cone_diameter) { return cycle.advance_max * cone_diameter; }

double OscillationPeriod(const CycleSpec& cycle) {
  if (!(cycle.oscillation_velocity > 0.0)) return 0.0;
  return cycle.oscillation_left + cycle.oscillation_right + cycle.oscillation_back;
}

bool PeriodMean::Add(double x, double dt) {
  BURROW_ASSERT(period > 0.0, "PeriodMean needs a period > 0");
  sum += x * dt;
  time += dt;
  if (time < period - 0.5 * dt) return false;
  last = sum / time;
  complete = true;
  sum = time = 0.0;
  return true;
}

bool NoAdvance(double tip_advance, double cone_diameter) { return tip_advance < 1e-3 * cone_diameter; }

bool AtExpansionLimit(double ER, double ER_max) { return ER >= ER_max * (1.0 - 1e-9); }

StageRecord MakeStageRecord(Stage stage, int cycle, StageEnd end, const StageSnapshot& start, const StageSnapshot& now,
                            const StageLoads& loads, double tip_advance, double shaft_advance, double R_S, double R_c) {
  StageRecord r;
  r.stage = stage;
  r.cycle = cycle;
  r.end = end;
  r.t_start = start.t;
  r.t_end = now.t;
  r.ER_S_end = now.u_S / R_S;
  r.ER_T_end = now.u_T / R_c;
  r.tip_advance = tip_advance;
  r.shaft_advance = shaft_advance;
  r.F_S_r_end = loads.F_S_r;
  r.F_Tcyl_r_end = loads.F_Tcyl_r;
  r.Q_T_end = stage == Stage::TPO ? loads.Q_T : 0.0;
  const double dt = now.t - start.t;
  r.v_S_r_mean = dt > 0 ? std::abs(now.u_S - start.u_S) / dt : 0.0;
  r.v_T_r_mean = dt > 0 ? std::abs(now.u_T - start.u_T) / dt : 0.0;
  r.work = now.work_total - start.work_total;
  return r;
}

void AddWorks(Works& w, const Works& rate, double dt) {
  w.W_SE += rate.W_SE * dt;
  w.W_TP += rate.W_TP * dt;
  w.W_TO += rate.W_TO * dt;
  w.W_TAE += rate.W_TAE * dt;
  w.W_SC += rate.W_SC * dt;
  w.W_SR += rate.W_SR * dt;
  w.W_TAC += rate.W_TAC * dt;
}

}  // namespace burrow
