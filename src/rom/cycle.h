// The six-stage self-burrowing cycle as an ODE system integrated with SUNDIALS CVODES
// (Wang et al. 2024, sec. 3; docs/model.md, sec. 4).
//
// States (per cycle): u_S [m] shaft wall radial displacement (ER_S = u_S / R_S), v_S [m/s],
// u_T [m] tip anchor radial displacement (ER_T = u_T / R_c), v_T [m/s], d_tip [m] tip advance,
// d_shaft [m] shaft advance. Quadratures: the works W_SE .. W_TAC of eqs. (1)-(6) [J].
// Force-controlled anchor walls follow Newton's second law with the soil reaction F(ER) of
// rom/anchor.h (elastic unloading below the largest expansion reached) and radiation damping:
//   m_eff dv/dt = F_app - F_soil - c v.
// Each stage (and each force increment) is a mode; the criteria C1-C10, the increment settling
// (v < settle_velocity after the velocity peak) and the loading/unloading switches are root
// functions; the integrator restarts at every mode change: BDF (CVODES) for the long, stiff stages
// TPO and SR, explicit Runge-Kutta (ARKODE ERKStep, Cash-Karp 5(4)) for the short ones where the
// force-controlled walls are not stiff (cycle.cpp, ChooseMethod; docs/model.md, sec. 4). The stage
// rules (targets, increments, limits, records, works) are those of common/cycle_rules.h, shared
// with the DEM.
#pragma once

#include <functional>

#include "common/cycle.h"
#include "common/scene.h"

namespace burrow::rom {

struct CycleOptions {
  double rtol = 1e-5;            ///< [-] relative tolerance (burrow bench: W_tot within ~3e-6)
  double atol_length = 1e-10;    ///< [m] absolute tolerance on displacements
  /// [m/s] absolute tolerance on velocities: 0.1 % of the 1e-3 m/s settling velocity (1e-8 costs
  /// 25 % more steps for a 1e-5 relative change of W_tot; bench/results/rom_bench.txt)
  double atol_velocity = 1e-6;
  /// explicit Runge-Kutta for the non-stiff stages (false: BDF throughout)
  bool allow_explicit = true;
  long max_steps = 200000;       ///< [-] integrator steps per stage before giving up
  double max_stage_time = 60.0;  ///< [s] simulated time per stage before giving up ("timeout")
  double record_interval = 0.0;  ///< [s] time-series sample spacing (0: no time series)
};


using CycleRecorder = std::function<void(const CycleSample&)>;

/// Throws InputError naming the field, its value and the allowed range when an option is out of
/// range (RunCycles checks before any work).
void ValidateCycleOptions(const CycleOptions& options);

/// Runs the initial penetration and scene.cycle.cycles cycles (or until cycle.target_depth).
/// Never throws for numerical trouble: the summary's status and message say where and why. Throws
/// InputError for invalid options.
RunSummary RunCycles(const Scene& scene, const CycleOptions& options = {}, const CycleRecorder& recorder = {});

}  // namespace burrow::rom
