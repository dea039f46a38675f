// The rules of the study's six-stage cycle (Wang et al. 2024, sec. 3) that both engines apply: the
// anchors' targets, the force increments, the settling of an increment, the hold of an anchor at
// its expansion limit, the no-advance check, the stage record and the booking of the works of
// eqs. (1)-(6) by stage. Each engine keeps only its control flow (root functions in the ROM,
// polling of the grains' loads in the DEM) and calls these for every decision.
//
//   paper                  code               unit
//   F_S,r,peak             F_S_r_peak         N    steady force of the constant-velocity expansion
//   F_S,r,target           ShaftAnchorTarget  N    C1: target_fraction x F_S,r,peak
//   F_Tcyl,r,target        TipAnchorTarget    N    C5: (Q_S,max + Q_T at the end of TPO) / mu
//   mu, mu_p               soil_friction      -    soil-probe friction of the anchors (TAE, C9)
#pragma once

#include "common/cycle.h"
#include "common/scene.h"

namespace burrow {

/// [N] the shaft anchor's target F_S,r,target = cycle.target_fraction x F_S,r,peak (C1).
double ShaftAnchorTarget(const CycleSpec& cycle, double F_S_r_peak);

/// [N] the tip anchor's target F_Tcyl,r,target = (Q_S,max + Q_T,end) / mu (C5): the tip anchor must
/// carry the shaft's resistance and the tip's when the shaft is pulled. Q_S_max [N] is the largest
/// shaft resistance of the installation (0 for a probe wished in place), Q_T_end [N] the tip
/// resistance at the end of TPO, soil_friction [-] > 0.
double TipAnchorTarget(double Q_S_max, double Q_T_end, double soil_friction);

/// A force-controlled anchor stage (SE, TAE): the actuator force rises in `count` equal increments
/// from the soil's force at the stage's start to the target.
struct ForceIncrements {
  double F_start = 0.0;   ///< [N] the soil's force on the wall at the stage's start
  double F_target = 0.0;  ///< [N]
  int count = 1;          ///< [-] cycle.increments, >= 1

  /// the stage ends at once (C1, C5) when the soil already presses with the target force
  bool AlreadyReached() const { return F_target <= F_start; }
  double Step() const { return (F_target - F_start) / count; }  ///< [N]
  /// [N] the actuator force of increment k (1-based): one step above the start for the first, the
  /// target less (count - k) steps for the others, so that the last applies the target exactly
  double Applied(int k) const { return k == 1 ? F_start + Step() : F_target - (count - k) * Step(); }
};

/// An increment has settled when the wall's radial velocity v [m/s], having peaked at v_peak, has
/// fallen below cycle.settle_velocity. The ROM locates the two events exactly with root functions
/// (v crossing settle_velocity downwards; the velocity's peak when it stays below). The DEM polls
/// velocities with grain-scale noise, so it adds a debounce: at least kMinSteps steps into the
/// increment, and, for a peak below settle_velocity, a fall to half the peak marks it.
struct IncrementSettling {
  static constexpr long kMinSteps = 3;  ///< [steps] DEM only: a single step's noise is no peak
  double v_peak = 0.0;                  ///< [m/s] largest velocity in the increment so far
  long steps = 0;                       ///< [-] samples seen in the increment

  void Reset() { v_peak = 0.0, steps = 0; }
  /// feeds one sample; true when the increment has settled (the DEM's polled form of the rule)
  bool Sample(double v, double settle_velocity);
};

/// [m] C4's limit on the tip advance in TPO: cycle.advance_max cone diameters.
double AdvanceLimit(const CycleSpec& cycle, double cone_diameter);

/// [s] the period of the cone's oscillation in TPO (cycle.oscillation_left + right + back); 0 when
/// the tip does not oscillate (cycle.oscillation_velocity 0).
double OscillationPeriod(const CycleSpec& cycle);

/// The tip resistance Q_T that C3 and the tip anchor's target use while the cone oscillates: its
/// mean over the last completed oscillation period. The shaft anchor has to carry the tip's
/// resistance as it is sustained, not a spike of one phase of the oscillation: in the DEM, with
/// about five grains across the cone, Q_T peaks at 5-10 x its period mean as the tilting cone
/// crosses the axis (docs/dem_reference.md, "The tip's resistance over an oscillation period").
/// The ROM's Q_T is this mean by construction (its oscillation models give the resistance of the
/// steady oscillation, a function of the advance), so it tests C3 continuously; the DEM and the
/// LIGGGHTS deck measure the mean and test C3 when a period completes.
struct PeriodMean {
  double period = 0.0;  ///< [s] OscillationPeriod, > 0
  double sum = 0.0;     ///< [N s] int Q_T dt over the period under way
  double time = 0.0;    ///< [s] of the period under way
  double last = 0.0;    ///< [N] mean of the last completed period
  bool complete = false;  ///< a period has completed

  /// adds the sample x [N] held over dt [s]; true when it completes a period (within half a step)
  bool Add(double x, double dt);
  /// [N] the last completed period's mean; before the first completes, the mean so far
  double Mean() const { return complete ? last : time > 0.0 ? sum / time : 0.0; }
};

/// [N] C3's margin: the shaft anchor's capacity to push the tip, mu_p F_S,r - Q_T (C3 when < 0).
inline double ShaftPushMargin(double probe_friction, double F_S_r, double Q_T) { return probe_friction * F_S_r - Q_T; }

/// [N] C9's margin: the tip anchor's capacity to hold while the shaft is pulled, mu F_Tcyl,r - Q_S
/// (the anchor slips when < 0).
inline double TipHoldMargin(double soil_friction, double F_Tcyl_r, double Q_S) { return soil_friction * F_Tcyl_r - Q_S; }

/// True when a TPO advanced the tip [m] less than 1e-3 cone diameters [m]: no advance.
bool NoAdvance(double tip_advance, double cone_diameter);

/// True when an anchor at expansion ratio ER [-] is at its device limit ER_max [-] (within 1e-9
/// relative): it is then held there rather than servoed to its target.
bool AtExpansionLimit(double ER, double ER_max);

/// The probe's state that a stage record is built from, at a stage's start and at its end.
struct StageSnapshot {
  double t = 0.0;              ///< [s]
  double u_S = 0.0, u_T = 0.0; ///< [m] radial wall displacements of the shaft and tip anchors
  double work_total = 0.0;     ///< [J] W_tot of the run so far
};

/// The loads at a stage's end as the engine measures them.
struct StageLoads {
  double F_S_r = 0.0, F_Tcyl_r = 0.0, Q_T = 0.0;  ///< [N]
};

/// The stage record of the summary: radii R_S, R_c [m] turn displacements into expansion ratios,
/// advances [m] are since the cycle started; Q_T_end is reported for TPO only; the mean radial
/// velocities are |displacement change| / duration; the work is this stage's alone.
StageRecord MakeStageRecord(Stage stage, int cycle, StageEnd end, const StageSnapshot& start, const StageSnapshot& now,
                            const StageLoads& loads, double tip_advance, double shaft_advance, double R_S, double R_c);

/// The magnitudes of each motion's power [W] at one instant.
struct MotionPowers {
  double shaft_radial = 0.0;  ///< |F_S,r v_S|
  double tip_radial = 0.0;    ///< |F_Tcyl,r v_T|
  double push = 0.0;          ///< |Q_T v_p| (TPO)
  double lateral = 0.0;       ///< |F_x v_x| (TPO's oscillation)
  double retraction = 0.0;    ///< |Q_S v_r| (SR)
};

/// The rates of the works of eqs. (1)-(6) [W] in stage s: the shaft's radial work is W_SE in SE and
/// TPO (eq. 2 books all shaft expansion, also while it holds its force) and W_SC in SC; the tip
/// anchor's is W_TAE in TAE, SC and SR (expanding to hold its target) and W_TAC in TAC; W_TP and
/// W_TO in TPO; W_SR in SR. (Inline: the ROM calls it in every right-hand side.)
inline Works WorkRates(Stage s, const MotionPowers& p) {
  Works w;
  switch (s) {
    case Stage::SE: w.W_SE = p.shaft_radial; break;
    case Stage::TPO:
      w.W_SE = p.shaft_radial;
      w.W_TP = p.push;
      w.W_TO = p.lateral;
      break;
    case Stage::TAE: w.W_TAE = p.tip_radial; break;
    case Stage::SC:
      w.W_SC = p.shaft_radial;
      w.W_TAE = p.tip_radial;
      break;
    case Stage::SR:
      w.W_SR = p.retraction;
      w.W_TAE = p.tip_radial;
      break;
    case Stage::TAC: w.W_TAC = p.tip_radial; break;
  }
  return w;
}

/// w += rate dt, term by term.
void AddWorks(Works& w, const Works& rate, double dt);

}  // namespace burrow
