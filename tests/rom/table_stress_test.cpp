// Numerical stress over the parameter table: a few thousand random scenes, each with
// several keys drawn across their whole allowed range (log-uniform where the range spans more
// than two decades) and gravity from 0.01 to 100 g. A scene that ValidateScene rejects is valid
// behaviour (a named input error); every accepted scene must run the cycle to "ok" or a named
// status with a message, with finite numbers everywhere, in bounded time.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <map>
#include <set>

#include "common/error.h"
#include "common/params.h"
#include "common/scene.h"
#include "rom/cycle.h"

namespace burrow::rom {
namespace {

bool Finite(const RunSummary& r) {
  auto f = [](double v) { return std::isfinite(v); };
  bool ok = f(r.ip.Q_T_end) && f(r.ip.Q_S_max) && f(r.F_S_r_target) && f(r.F_Tcyl_r_target) &&
            f(r.F_S_r_peak) && f(r.advance_per_cycle) && f(r.energy_per_m) && f(r.depth_reached) &&
            f(r.work.total());
  for (const auto& s : r.stages)
    ok = ok && f(s.t_start) && f(s.t_end) && f(s.ER_S_end) && f(s.ER_T_end) && f(s.tip_advance) && f(s.work) &&
         f(s.F_S_r_end) && f(s.F_Tcyl_r_end) && f(s.Q_T_end);
  return ok;
}

double Draw(const ParamDef& d, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double lo = d.lower, hi = d.upper;
  if (!std::isfinite(hi)) hi = lo > 0 ? lo * 1e4 : lo + 1e4;
  double v = lo > 0 && hi / lo > 100 ? std::exp(std::log(lo) + u(rng) * std::log(hi / lo)) : lo + u(rng) * (hi - lo);
  // stay inside open bounds
  if ((d.lower_open && v <= d.lower) || (d.upper_open && v >= d.upper)) v = 0.5 * (lo + hi);
  return d.kind == ParamKind::Integer ? std::round(v) : v;
}

TEST(TableStress, RandomScenesAcrossTheBoundsNeverGiveNaNOrHang) {
  // the keys that change the ROM cycle (gravity is drawn separately; the DEM's, the chamber's
  // size and the outputs' keys are left at their defaults)
  std::vector<const ParamDef*> keys;
  for (const auto& d : SceneParams()) {
    if (d.kind != ParamKind::Real && d.kind != ParamKind::Integer) continue;
    if (d.key.rfind("soil.", 0) && d.key.rfind("probe.", 0) && d.key.rfind("rom.", 0) && d.key.rfind("cycle.", 0) &&
        d.key.rfind("ip.", 0))
      continue;
    if (d.key == "cycle.cycles" || d.key == "cycle.target_depth" || (!d.real && !d.integer)) continue;
    keys.push_back(&d);
  }
  ASSERT_GT(keys.size(), 30u);
  const std::set<std::string> known = {"ok", "anchor_slip", "no_advance", "chamber_bottom", "solver_failure",
                                       "timeout", "target_not_reached", "invalid_input"};
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<size_t> pick(0, keys.size() - 1);
  const int n_points = 2000;
  int rejected = 0, ran = 0, ok = 0;
  double slowest = 0.0;
  std::map<std::string, int> statuses;
  auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n_points; ++i) {
    Scene s = DefaultScene();
    s.gravity = GravityFromN(std::exp(std::log(0.01) + u(rng) * std::log(1e4)));
    std::string what = "N=" + FormatValue(s.gravity.N);
    for (int k = 0; k < 4; ++k) {
      const ParamDef& d = *keys[pick(rng)];
      double v = Draw(d, rng);
      if (d.real) *d.real(s) = v * d.to_si;
      else *d.integer(s) = int(v);
      what += " " + d.key + "=" + FormatValue(v);
    }
    try {
      ValidateScene(s);
    } catch (const InputError&) {
      ++rejected;
      continue;
    }
    RunSummary r = RunCycles(s);
    ++ran;
    ++statuses[RunStatusName(r.status)];
    EXPECT_TRUE(known.count(RunStatusName(r.status))) << r.status << " at " << what;
    EXPECT_TRUE(Finite(r)) << "non-finite output at " << what;
    if (r.status != RunStatus::Ok) {
      EXPECT_FALSE(r.message.empty()) << r.status << " without a message at " << what;
    }
    EXPECT_LT(r.solver.wall_time_s, 10.0) << what;
    slowest = std::max(slowest, r.solver.wall_time_s);
    ok += r.status == RunStatus::Ok;
  }
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ table stress ] %d points: %d rejected by ValidateScene, %d run (%d ok), slowest %.3f s, %.1f s in all\n",
              n_points, rejected, ran, ok, slowest, wall);
  for (const auto& [st, n] : statuses) std::printf("    %-20s %d\n", st.c_str(), n);
  EXPECT_GT(ran, n_points / 4);  // the draws must mostly be valid scenes, or the test tests little
}

}  // namespace
}  // namespace burrow::rom
