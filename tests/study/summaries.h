// Hand-built run summaries for the study tests: one whole first cycle with distinct numbers in
// every stage, so that a value read from the wrong stage or cycle shows.
#pragma once

#include "common/cycle.h"

namespace burrow_test {

/// Stage k of cycle c: ER_S_end = 0.1 k + c, ER_T_end = 0.01 k + c, tip_advance = 1e-3 k + c,
/// v_S_r_mean = 1e-4 k + c, Q_T_end = 10 k + c, F_S_r_end = 100 k + c, t from k to k + 0.5 (+ 10 c).
inline burrow::StageRecord MakeStage(burrow::Stage s, int cycle, const char* end) {
  const int k = static_cast<int>(s) + 1;
  burrow::StageRecord r;
  r.stage = s;
  r.cycle = cycle;
  r.end = *burrow::StageEndFromName(end);
  r.t_start = k + 10.0 * cycle;
  r.t_end = k + 0.5 + 10.0 * cycle;
  r.ER_S_end = 0.1 * k + cycle;
  r.ER_T_end = 0.01 * k + cycle;
  r.tip_advance = 1e-3 * k + cycle;
  r.v_S_r_mean = 1e-4 * k + cycle;
  r.Q_T_end = 10.0 * k + cycle;
  r.F_S_r_end = 100.0 * k + cycle;
  return r;
}

/// A run with cycle 1 complete (SE..TAC) and, when `second_cycle`, the stages of cycle 2 first,
/// so that a reader that takes stages by position picks the wrong ones.
inline burrow::RunSummary MakeRun(bool second_cycle = true) {
  using burrow::Stage;
  burrow::RunSummary r;
  r.gravity = burrow::GravityFromN(1.0);
  r.ip = {0.3, 500.0, 40.0};
  r.F_S_r_peak = 2000.0;
  r.F_S_r_target = 1600.0;
  r.F_Tcyl_r_target = 900.0;
  const char* ends[] = {"C1", "C4", "C5", "C7", "C8", "C10"};
  if (second_cycle)
    for (int k = 0; k < 6; ++k) r.stages.push_back(MakeStage(static_cast<Stage>(k), 2, ends[k]));
  for (int k = 0; k < 6; ++k) r.stages.push_back(MakeStage(static_cast<Stage>(k), 1, ends[k]));
  r.cycles_completed = second_cycle ? 2 : 1;
  r.advance_per_cycle = 0.02;
  r.work = burrow::Works{10.0, 5.0, 20.0, 3.0, 1.0, 8.0, 3.0};  // W_tot = 50 J
  return r;
}

}  // namespace burrow_test
