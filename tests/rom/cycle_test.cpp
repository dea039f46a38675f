#include "rom/cycle.h"

#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>

#include "common/error.h"
#include "common/params.h"
#include "common/scene.h"
#include "rom/anchor.h"
#include "rom/penetration.h"
#include "rom/probe_geometry.h"

namespace burrow::rom {
namespace {

void ExpectFinite(const RunSummary& r) {
  EXPECT_TRUE(std::isfinite(r.F_S_r_target));
  EXPECT_TRUE(std::isfinite(r.work.total()));
  for (const auto& s : r.stages) {
    EXPECT_TRUE(std::isfinite(s.ER_S_end) && std::isfinite(s.ER_T_end) && std::isfinite(s.work) &&
                std::isfinite(s.F_S_r_end) && std::isfinite(s.t_end))
        << StageName(s.stage);
  }
}

TEST(Cycle, CompletesAtTheStudysGravities) {
  for (double N : {1.0 / 6.0, 1.0 / 3.0, 1.0, 5.0, 10.0, 15.0}) {
    Scene s = DefaultScene();
    s.gravity = GravityFromN(N);
    RunSummary r = RunCycles(s);
    ASSERT_EQ(r.status, RunStatus::Ok) << "N = " << N << ": " << r.message;
    ASSERT_EQ(r.stages.size(), 6u);
    ExpectFinite(r);
    const std::set<std::string> ends[6] = {{"C1", "C2"}, {"C2", "C3", "C4"}, {"C5", "C6"}, {"C7"}, {"C8"}, {"C10"}};
    for (int i = 0; i < 6; ++i) {
      EXPECT_EQ(static_cast<int>(r.stages[i].stage), i);
      EXPECT_TRUE(ends[i].count(StageEndName(r.stages[i].end))) << StageName(r.stages[i].stage) << " ended " << r.stages[i].end;
      EXPECT_GE(r.stages[i].t_end, r.stages[i].t_start);
      EXPECT_GE(r.stages[i].work, 0.0);
    }
    // the stage works add up to the works of eqs. (1)-(6)
    double stage_sum = 0.0;
    for (const auto& st : r.stages) stage_sum += st.work;
    EXPECT_NEAR(stage_sum, r.work.total(), 1e-9 * r.work.total());
    // the shaft ends where the tip went (C8) and both anchors are closed again (C7, C10)
    EXPECT_NEAR(r.stages[4].shaft_advance, r.stages[4].tip_advance, 1e-6 * s.probe.cone_diameter);
    EXPECT_NEAR(r.stages.back().ER_T_end, 0.0, 1e-9);
    EXPECT_GT(r.advance_per_cycle, 0.0);
    EXPECT_LE(r.stages[1].tip_advance, s.cycle.advance_max * s.probe.cone_diameter * 1.0001);
    EXPECT_GT(r.F_S_r_target, 0.0);
    EXPECT_NEAR(r.F_S_r_target, s.cycle.target_fraction * r.F_S_r_peak, 1e-9 * r.F_S_r_peak);
  }
}

TEST(Cycle, ShaftRelaxesToItsResidualShareInTPO) {
  // a fast relaxation (l = 2 mm) with nothing left makes the shaft anchor lose its hold in TPO
  // (it runs away, C2, or its force drops below the tip's push, C3); with a residual share r_res
  // it comes to rest where r_res times its curve holds the target, and the tip advances in full (C4)
  Scene s = DefaultScene();
  s.rom.relaxation_length = 0.002;
  s.rom.relaxation_exponent = 0.0;
  RunSummary full = RunCycles(s);
  ASSERT_GE(full.stages.size(), 2u) << full.message;
  EXPECT_NE(full.stages[1].end, StageEnd::C4);

  s.rom.relaxation_residual = 0.9;
  RunSummary r = RunCycles(s);
  ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
  const auto& tpo = r.stages[1];
  EXPECT_EQ(tpo.end, StageEnd::C4);
  const double R = 0.9 + 0.1 * std::exp(-tpo.tip_advance / s.rom.relaxation_length);
  const AnchorCurve shaft = ShaftAnchorAtInstallDepth(s);
  EXPECT_NEAR(R * shaft.Force(tpo.ER_S_end), r.F_S_r_target, 0.01 * r.F_S_r_target);
  EXPECT_GT(tpo.ER_S_end, r.stages[0].ER_S_end);  // it expanded to get there
}

// The default scene's cycle with a ROM option at its default and at `value`; the stages before
// `first_changed` must be the same bit for bit, and both runs must complete.
std::pair<RunSummary, RunSummary> RunWithOption(std::string RomSpec::*option, const char* value, int first_changed,
                                                Scene& s) {
  s = DefaultScene();
  RunSummary base = RunCycles(s);
  s.rom.*option = value;
  RunSummary with = RunCycles(s);
  EXPECT_EQ(base.status, RunStatus::Ok) << base.message;
  EXPECT_EQ(with.status, RunStatus::Ok) << with.message;
  for (int i = 0; i < first_changed && i < int(with.stages.size()); ++i) {
    EXPECT_EQ(with.stages[i].F_S_r_end, base.stages[i].F_S_r_end) << i;
    EXPECT_EQ(with.stages[i].ER_S_end, base.stages[i].ER_S_end) << i;
    EXPECT_EQ(with.stages[i].t_end, base.stages[i].t_end) << i;
  }
  return {base, with};
}

TEST(Cycle, HeldShaftLosesWhatTheTipAnchorRelievesInTAE) {
  // the elastic tip-shaft interaction changes nothing before TAE and then takes k_TS u_T off the
  // held shaft's force (rom/anchor.h TipShaftUnloadingStiffness)
  Scene s;
  const auto [none, elastic] = RunWithOption(&RomSpec::tip_shaft_interaction, "elastic", 2, s);
  ASSERT_EQ(elastic.status, RunStatus::Ok);
  const auto& tae = elastic.stages[2];
  ASSERT_EQ(tae.stage, Stage::TAE);
  EXPECT_EQ(tae.ER_T_end, none.stages[2].ER_T_end);  // the tip anchor does not feel the shaft's force
  const ProbeGeometry g = MakeProbeGeometry(s.probe);
  const AnchorCurve shaft = ShaftAnchorAtInstallDepth(s);
  const double k = TipShaftUnloadingStiffness(shaft.MeanShearModulus(), g.R_c, g.h_T, g.R_S, g.h_S, g.h_N + tae.tip_advance);
  const double drop = none.stages[2].F_S_r_end - tae.F_S_r_end;
  EXPECT_GT(drop, 0.0);
  EXPECT_NEAR(drop, k * tae.ER_T_end * g.R_c, 1e-6 * none.stages[2].F_S_r_end);
}

TEST(Cycle, RetractedShaftMeetsThePassiveStressOnTheLengthItHasEntered) {
  // rom.retraction_resistance = passive_entry: Q_S(s) = tan delta K_p sigma_v(z) 2 pi R_S s in SR,
  // z the shaft bottom's depth; nothing before SR changes
  Scene s;
  const auto [installation, passive] = RunWithOption(&RomSpec::retraction_resistance, "passive_entry", 4, s);
  ASSERT_EQ(passive.stages.size(), 6u);
  EXPECT_EQ(passive.stages[4].end, StageEnd::C8);
  // W_SR = int_0^D (a + b x) x dx over the advance D, a and b from the rate at the ends' depths
  const ProbeGeometry g = MakeProbeGeometry(s.probe);
  const double z0 = DepthsClosed(g, s.ip.depth).shaft_bot, D = passive.stages[4].shaft_advance;
  ASSERT_GT(D, 0.0);
  const double a = PassiveEntryRate(s, z0), b = (PassiveEntryRate(s, z0 + D) - a) / D;
  EXPECT_NEAR(passive.work.W_SR, a * D * D / 2.0 + b * D * D * D / 3.0, 1e-9 * passive.work.W_SR);
  EXPECT_NE(passive.work.W_SR, installation.work.W_SR);
  // by hand: phi 30 degrees gives K_p = 3
  s.soil.strength = "constant";
  s.soil.phi = M_PI / 6.0;
  const double rho_b = s.soil.particle_density * (1.0 - s.soil.porosity);
  EXPECT_NEAR(PassiveEntryRate(s, 0.2),
              s.probe.friction * 3.0 * rho_b * s.gravity.g * 0.2 * M_PI * s.probe.shaft_diameter,
              1e-9 * PassiveEntryRate(s, 0.2));
}

TEST(Cycle, Table2ScalingIsExactForAScaleInvariantScene) {
  // with G proportional to stress (n_G = 1), every prescribed velocity scaled by N^(1/2) and
  // every prescribed duration by N^(-1/2), the ROM must obey Table 2 exactly: F ~ N, W ~ N,
  // v ~ N^(1/2), lengths and ER unchanged (up to the integration tolerance)
  Scene a = DefaultScene();
  a.soil.n_G = 1.0;
  // tight tolerances: the check is of the model's invariance, not of the default tolerances
  CycleOptions oa;
  oa.rtol = 1e-8;
  RunSummary ra = RunCycles(a, oa);
  ASSERT_EQ(ra.status, RunStatus::Ok) << ra.message;
  for (double N : {0.25, 9.0}) {
    Scene b = a;
    b.gravity = GravityFromN(N);
    double sv = std::sqrt(N);
    for (double* v : {&b.cycle.peak_velocity, &b.cycle.settle_velocity, &b.cycle.tip_velocity,
                      &b.cycle.oscillation_velocity, &b.cycle.contraction_velocity, &b.cycle.retraction_velocity})
      *v *= sv;
    for (double* t : {&b.cycle.oscillation_left, &b.cycle.oscillation_right, &b.cycle.oscillation_back}) *t /= sv;
    // the velocity tolerance scales with the velocities, so that the error weights are the same
    CycleOptions ob = oa;
    ob.atol_velocity *= sv;
    RunSummary rb = RunCycles(b, ob);
    ASSERT_EQ(rb.status, RunStatus::Ok) << rb.message;
    EXPECT_NEAR(rb.F_S_r_target / ra.F_S_r_target, N, 1e-6 * N);
    EXPECT_NEAR(rb.F_Tcyl_r_target / ra.F_Tcyl_r_target, N, 1e-6 * N);
    EXPECT_NEAR(rb.work.total() / ra.work.total(), N, 2e-3 * N);
    EXPECT_NEAR(rb.advance_per_cycle / ra.advance_per_cycle, 1.0, 2e-3);
    for (size_t i = 0; i < ra.stages.size(); ++i) {
      EXPECT_EQ(rb.stages[i].end, ra.stages[i].end);
      EXPECT_NEAR(rb.stages[i].ER_S_end, ra.stages[i].ER_S_end, 2e-3 * std::max(0.01, ra.stages[i].ER_S_end));
      EXPECT_NEAR((rb.stages[i].t_end - rb.stages[i].t_start) * sv, ra.stages[i].t_end - ra.stages[i].t_start,
                  2e-3 * (ra.stages[i].t_end - ra.stages[i].t_start) + 1e-9);
    }
  }
}

TEST(Cycle, MultipleCyclesToATargetDepth) {
  Scene s = DefaultScene();
  s.cycle.cycles = 50;
  s.cycle.target_depth = s.ip.depth + 0.05;
  RunSummary r = RunCycles(s);
  ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
  EXPECT_GE(r.depth_reached, s.cycle.target_depth);
  EXPECT_GT(r.cycles_completed, 1);
  EXPECT_EQ(r.stages.size(), 6u * r.cycles_completed);
  EXPECT_NEAR(r.energy_per_m, r.work.total() / (r.advance_per_cycle * r.cycles_completed), 1e-6 * r.energy_per_m);
}

TEST(Cycle, StressTestNeverReturnsNaNOrHangs) {
  // random valid scenes over the parameter table's bounds and gravities 0.01 .. 100 g: every
  // run completes or stops with a named status, in bounded time, and never reports NaN
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::set<std::string> known = {"ok", "anchor_slip", "no_advance", "chamber_bottom", "solver_failure",
                                       "timeout", "target_not_reached", "invalid_input"};
  int ok = 0;
  for (int i = 0; i < 40; ++i) {
    Scene s = DefaultScene();
    s.gravity = GravityFromN(std::exp(std::log(0.01) + u(rng) * std::log(1e4)));
    s.soil.phi = (25 + 20 * u(rng)) * M_PI / 180;
    s.soil.psi = u(rng) * (s.soil.phi - 15 * M_PI / 180);
    s.soil.n_G = u(rng);
    s.soil.G_ref = std::exp(std::log(5e6) + u(rng) * std::log(100.0));
    s.rom.shaft_stress_factor = 0.2 + 3 * u(rng);
    s.rom.wedge_factor = 2 + 200 * u(rng);
    s.rom.relaxation_length = 0.002 + 0.2 * u(rng);
    s.rom.damping_factor = 0.05 + 5 * u(rng);
    s.probe.shaft_diameter = 0.02 + 0.06 * u(rng);
    s.probe.cone_diameter = s.probe.shaft_diameter * (0.7 + 0.3 * u(rng));
    RunSummary r = RunCycles(s);
    EXPECT_TRUE(known.count(RunStatusName(r.status))) << r.status;
    ExpectFinite(r);
    EXPECT_LT(r.solver.wall_time_s, 5.0);
    if (r.status != RunStatus::Ok) {
      EXPECT_FALSE(r.message.empty()) << r.status;
    }
    ok += r.status == RunStatus::Ok;
  }
  EXPECT_GT(ok, 10);  // most of the space burrows
}

TEST(Cycle, TightAndLooseTolerancesAgree) {
  Scene s = DefaultScene();
  CycleOptions tight, loose;
  tight.rtol = 1e-9;
  loose.rtol = 1e-4;
  RunSummary a = RunCycles(s, tight), b = RunCycles(s, loose);
  ASSERT_EQ(a.status, RunStatus::Ok);
  ASSERT_EQ(b.status, RunStatus::Ok);
  EXPECT_NEAR(b.work.total() / a.work.total(), 1.0, 0.02);
  EXPECT_NEAR(b.advance_per_cycle / a.advance_per_cycle, 1.0, 0.02);
}

// At the default tolerances every stage quantity of the calibrated scene is within 2e-4 of a tight
// solution (durations against the cycle's, forces against F_S,r,peak, works against W_tot,
// expansion ratios and advances absolute, per cone diameter): the guard of any change to the
// integration (method, tolerances, step control, interpolation) made for speed (bench/README.md).
// The works' bookkeeping over several cycles: the stage works of each cycle add up to that cycle's
// W_tot, and all stage works to the run's W_tot. A cycle's W_tot is the growth of W_tot from the run
// of k - 1 cycles to the run of k cycles (the first k cycles of a run do not depend on how many follow).
TEST(Cycle, StageWorksAddUpToWtotPerCycleAndInAll) {
  const std::string root = BURROW_SOURCE_DIR;
  auto scene = [&](int cycles) {
    return LoadSceneWithParams(root + "/scenes/paper.toml", {root + "/data/calibrated/wang2024.toml"},
                               {"gravity.body=mars", "cycle.cycles=" + std::to_string(cycles)})
        .scene;
  };
  RunSummary r = RunCycles(scene(3));
  ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
  ASSERT_EQ(r.cycles_completed, 3);
  ASSERT_EQ(r.stages.size(), 18u);
  double previous_total = 0.0, all_stages = 0.0;
  for (int k = 1; k <= 3; ++k) {
    RunSummary first_k = k == 3 ? r : RunCycles(scene(k));
    ASSERT_EQ(first_k.status, RunStatus::Ok) << first_k.message;
    const double cycle_total = first_k.work.total() - previous_total;
    double cycle_stages = 0.0;
    for (const auto& st : r.stages)
      if (st.cycle == k) cycle_stages += st.work;
    EXPECT_GT(cycle_total, 0.0) << "cycle " << k;
    EXPECT_NEAR(cycle_stages, cycle_total, 1e-9 * cycle_total) << "cycle " << k;
    all_stages += cycle_stages;
    previous_total = first_k.work.total();
  }
  const Works& w = r.work;
  EXPECT_NEAR(all_stages, w.total(), 1e-9 * w.total());
  EXPECT_NEAR(w.W_SE + w.W_TP + w.W_TO + w.W_TAE + w.W_SC + w.W_SR + w.W_TAC, w.total(), 1e-12 * w.total());
}

TEST(Cycle, DefaultTolerancesMatchATightSolutionStageByStage) {
  const std::string root = BURROW_SOURCE_DIR;
  for (const char* N : {"1/6", "1", "15"}) {
    Scene s = LoadSceneWithParams(root + "/scenes/paper.toml", {root + "/data/calibrated/wang2024.toml"},
                                  {std::string("gravity.N=") + N})
                  .scene;
    CycleOptions tight;
    tight.rtol = 1e-11, tight.atol_length = 1e-14, tight.atol_velocity = 1e-10;
    RunSummary a = RunCycles(s, tight), b = RunCycles(s);
    ASSERT_EQ(a.status, RunStatus::Ok) << a.message;
    ASSERT_EQ(b.status, RunStatus::Ok) << b.message;
    ASSERT_EQ(a.stages.size(), b.stages.size());
    const double T = a.stages.back().t_end, F = a.F_S_r_peak, W = a.work.total(), d = s.probe.cone_diameter;
    double worst = 0.0;
    std::string where;
    auto check = [&](const StageRecord& x, const char* what, double va, double vb, double scale) {
      double e = std::abs(va - vb) / scale;
      if (e > worst) worst = e, where = std::string(StageName(x.stage)) + " " + what;
    };
    for (size_t i = 0; i < a.stages.size(); ++i) {
      const StageRecord &x = a.stages[i], &y = b.stages[i];
      EXPECT_EQ(x.end, y.end) << StageName(x.stage);
      check(x, "duration", x.t_end - x.t_start, y.t_end - y.t_start, T);
      check(x, "ER_S", x.ER_S_end, y.ER_S_end, 1.0);
      check(x, "ER_T", x.ER_T_end, y.ER_T_end, 1.0);
      check(x, "tip advance", x.tip_advance, y.tip_advance, d);
      check(x, "shaft advance", x.shaft_advance, y.shaft_advance, d);
      check(x, "F_S,r", x.F_S_r_end, y.F_S_r_end, F);
      check(x, "F_Tcyl,r", x.F_Tcyl_r_end, y.F_Tcyl_r_end, F);
      check(x, "Q_T", x.Q_T_end, y.Q_T_end, F);
      check(x, "work", x.work, y.work, W);
    }
    std::printf("N = %s: largest error %.3g (%s)\n", N, worst, where.c_str());
    EXPECT_LT(worst, 2e-4) << "N = " << N << ": " << where;
  }
}

// a bad solver option is an input error naming the option before any work, not a solver failure
TEST(Cycle, InvalidOptionsAreInputErrorsBeforeAnyWork) {
  Scene s = DefaultScene();
  CycleOptions o;
  EXPECT_NO_THROW(ValidateCycleOptions(o));
  o.rtol = 0.0;
  try {
    RunCycles(s, o);
    ADD_FAILURE() << "rtol = 0 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rtol = 0"), std::string::npos) << e.what();
  }
  o = CycleOptions{};
  o.max_stage_time = -1.0;
  EXPECT_THROW(RunCycles(s, o), InputError);
  o = CycleOptions{};
  o.atol_velocity = std::nan("");
  EXPECT_THROW(RunCycles(s, o), InputError);
  o = CycleOptions{};
  o.max_steps = 0;
  EXPECT_THROW(RunCycles(s, o), InputError);
}

}  // namespace
}  // namespace burrow::rom
