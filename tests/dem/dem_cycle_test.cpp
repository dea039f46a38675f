// The DEM cycle's stage machine (dem_reference/dem_cycle.h) on scripted loads: the anchors' soil
// is a linear spring F = F0 + k u, Q_T grows linearly with the tip's advance, Q_S is constant. Each
// stage must end on the criterion the script makes true first, with the forces and works the
// script implies; a machine saved and restored along the way runs the same cycle bit for bit; then
// the grain removal of the wished-in-place installation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>

#include "common/error.h"
#include "dem_reference/bed_prepare.h"
#include "dem_reference/binary_io.h"
#include "dem_reference/dem_cycle.h"

namespace burrow::dem {
namespace {

struct Script {
  double F0_S = 2.0, k_S = 2000.0;  // [N], [N/m] shaft soil
  double F0_T = 1.0, k_T = 3000.0;  // [N], [N/m] tip soil
  double dQT_dz = 20.0;             // [N/m] Q_T per metre of tip advance
  double Q_S = 0.5;                 // [N] shaft resistance in SR
  double F_x = 0.3;                 // [N] lateral cone force magnitude
  double spike = 0.0;               // [N] added to Q_T for 2 ms of each 0.1 s of TPO (from 45 ms on)
};

DemCycleSetup ScriptedSetup() {
  DemCycleSetup s;
  s.dims.shaft_radius = 0.0187;
  s.dims.cone_radius = 0.0178;
  s.dims.shaft_length = 0.178;
  s.dims.neck_length = 0.0356;
  s.dims.tip_length = 0.0356;
  s.dims.cone_angle = 60.0;
  s.pose0.z_cone_point = 0.1;
  s.pose0.z_shaft_bottom = 0.1 + ConeHeight(s.dims) + s.dims.tip_length + s.dims.neck_length;
  CycleSpec& c = s.cycle;
  c.peak_velocity = 0.02;
  c.target_fraction = 0.8;
  c.increments = 10;
  c.settle_velocity = 0.001;
  c.tip_velocity = 0.05;
  c.oscillation_velocity = 0.8;
  c.oscillation_left = 0.025;
  c.oscillation_right = 0.05;
  c.oscillation_back = 0.025;
  c.contraction_velocity = 0.1;
  c.retraction_velocity = 0.1;
  c.ER_S_max = 0.5;
  c.ER_T_max = 0.5;
  c.advance_max = 1.0;
  c.cycles = 1;
  s.probe_friction = 0.35;
  s.soil_friction = 0.275;
  s.shaft_mass = 0.5;
  s.tip_mass = 0.2;
  s.servo_damping = 60.0;  // [N s/m] near-critical for the scripted springs
  s.filter_time = 0.0;
  s.F_S_r_peak = 20.0;
  s.Q_S_max_ip = 0.5;
  s.max_stage_time = 5.0;
  return s;
}

struct ScriptRun {
  std::vector<StageRecord> stages;
  RunStatus status = RunStatus::Ok;
  Works works;
  double tip_advance = 0.0, shaft_advance = 0.0, F_S_target = 0.0, F_T_target = 0.0;
  long steps = 0;
  std::vector<CycleSample> samples;
  ProbePose pose;
  std::vector<double> probe_work;  // [J] per part
  int restores = 0;
};

// the machine on the script; restore_every > 0: every so many steps the machine is saved and
// replaced by a new one (made with another set-up, surface and start time) restored from the bytes
ScriptRun RunScript(const DemCycleSetup& setup, const Script& sc, double dt = 1e-5, long restore_every = 0) {
  auto machine = std::make_unique<DemCycleMachine>(setup, 0.5, 0.0);
  double t = 0.0;
  std::vector<PartLoad> loads;
  ScriptRun r;
  auto restore = [&] {
    BinaryWriter w;
    machine->Save(w);
    DemCycleSetup other = setup;
    other.F_S_r_peak *= 2.0;
    other.filter_time = 0.0;
    other.cycle.tip_velocity *= 3.0;
    other.pose0.z_cone_point -= 0.01;
    other.pose0.z_shaft_bottom -= 0.01;
    machine = std::make_unique<DemCycleMachine>(other, 9.0, 7.0);
    BinaryReader in(w.str());
    ASSERT_TRUE(machine->Restore(in) && in.AtEnd());
    ++r.restores;
  };
  double t_tpo = -1.0;  // [s] when TPO began
  auto evaluate = [&]() {
    DemCycleMachine& m = *machine;
    if (m.stage() == Stage::TPO && t_tpo < 0.0) t_tpo = t;
    const ProbePose& p = m.probe().pose();
    loads.assign(m.probe().parts().size(), PartLoad{});
    const int S = m.probe().Slot(ProbePartKind::Shaft), T = m.probe().Slot(ProbePartKind::Tip),
              C = m.probe().Slot(ProbePartKind::Cone);
    loads[size_t(S)].f_radial = sc.F0_S + sc.k_S * p.u_S;
    loads[size_t(T)].f_radial = sc.F0_T + sc.k_T * p.u_T;
    const double advance = setup.pose0.z_cone_point - p.z_cone_point;
    loads[size_t(T)].fz = m.stage() == Stage::TPO ? sc.dQT_dz * advance : 0.0;
    if (m.stage() == Stage::TPO) {
      const double phase = std::fmod(t - t_tpo, 0.1);
      if (phase >= 0.045 && phase < 0.047) loads[size_t(T)].fz += sc.spike;
    }
    loads[size_t(S)].fz = m.stage() == Stage::SR ? sc.Q_S : 0.0;
    loads[size_t(C)].fx = m.stage() == Stage::TPO ? sc.F_x : 0.0;
    for (PartLoad& l : loads) l.power = 1e-3 * l.f_radial;  // (the parts' work)
  };
  machine->PartsAt(t);
  evaluate();
  bool go = machine->Loads(t, 0.0, loads);
  while (go && r.steps < 5000000) {
    if (restore_every > 0 && r.steps % restore_every == 0) restore();
    t += dt;
    machine->PartsAt(t);
    evaluate();
    go = machine->Loads(t, dt, loads);
    ++r.steps;
  }
  const DemCycleMachine& m = *machine;
  EXPECT_TRUE(m.finished()) << "the machine did not finish in " << r.steps << " steps";
  r.stages = m.stages();
  r.status = m.status();
  r.works = m.works();
  r.tip_advance = m.tip_advance();
  r.shaft_advance = m.shaft_advance();
  r.F_S_target = m.F_S_r_target();
  r.F_T_target = m.F_Tcyl_r_target();
  r.samples = m.samples();
  r.pose = m.probe().pose();
  r.probe_work = m.probe().work();
  return r;
}

std::vector<std::uint64_t> Bits(std::initializer_list<double> values) {
  std::vector<std::uint64_t> b;
  for (double v : values) {
    std::uint64_t u;
    std::memcpy(&u, &v, 8);
    b.push_back(u);
  }
  return b;
}

// two runs of the script agree in every bit of what the machine reports
void ExpectSameRun(const ScriptRun& a, const ScriptRun& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.steps, b.steps);
  ASSERT_EQ(a.stages.size(), b.stages.size());
  for (size_t k = 0; k < a.stages.size(); ++k) {
    const StageRecord &x = a.stages[k], &y = b.stages[k];
    EXPECT_EQ(x.stage, y.stage);
    EXPECT_EQ(x.end, y.end);
    EXPECT_EQ(Bits({x.t_start, x.t_end, x.ER_S_end, x.ER_T_end, x.tip_advance, x.shaft_advance, x.F_S_r_end,
                    x.F_Tcyl_r_end, x.Q_T_end, x.v_S_r_mean, x.v_T_r_mean, x.work}),
              Bits({y.t_start, y.t_end, y.ER_S_end, y.ER_T_end, y.tip_advance, y.shaft_advance, y.F_S_r_end,
                    y.F_Tcyl_r_end, y.Q_T_end, y.v_S_r_mean, y.v_T_r_mean, y.work}))
        << "stage " << k;
  }
  const Works &u = a.works, &v = b.works;
  EXPECT_EQ(Bits({u.W_SE, u.W_TP, u.W_TO, u.W_TAE, u.W_SC, u.W_SR, u.W_TAC, a.F_S_target, a.F_T_target}),
            Bits({v.W_SE, v.W_TP, v.W_TO, v.W_TAE, v.W_SC, v.W_SR, v.W_TAC, b.F_S_target, b.F_T_target}));
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (size_t k = 0; k < a.samples.size(); ++k) {
    const CycleSample &x = a.samples[k], &y = b.samples[k];
    ASSERT_EQ(x.stage, y.stage) << "sample " << k;
    ASSERT_EQ(Bits({x.t, x.ER_S, x.ER_T, x.v_S, x.v_T, x.z_tip, x.z_shaft, x.x_TO, x.F_S_r, x.F_Tcyl_r, x.Q_T, x.Q_S,
                    x.F_x, x.W_tot}),
              Bits({y.t, y.ER_S, y.ER_T, y.v_S, y.v_T, y.z_tip, y.z_shaft, y.x_TO, y.F_S_r, y.F_Tcyl_r, y.Q_T, y.Q_S,
                    y.F_x, y.W_tot}))
        << "sample " << k;
  }
  const ProbePose &p = a.pose, &q = b.pose;
  EXPECT_EQ(Bits({p.z_cone_point, p.z_shaft_bottom, p.u_S, p.u_T, p.x_cone}),
            Bits({q.z_cone_point, q.z_shaft_bottom, q.u_S, q.u_T, q.x_cone}));
  EXPECT_EQ(a.probe_work, b.probe_work);
}

std::string Ends(const ScriptRun& r) {
  std::string s;
  for (const auto& st : r.stages) s += std::string(StageName(st.stage)) + ":" + StageEndName(st.end) + " ";
  return s;
}

TEST(DemCycleMachine, WholeCycleEndsOnTheScriptedCriteria) {
  DemCycleSetup setup = ScriptedSetup();
  Script sc;
  ScriptRun r = RunScript(setup, sc);
  ASSERT_EQ(r.status, RunStatus::Ok) << Ends(r);
  ASSERT_EQ(r.stages.size(), 6u) << Ends(r);
  EXPECT_EQ(Ends(r), "SE:C1 TPO:C4 TAE:C5 SC:C7 SR:C8 TAC:C10 ");
  // SE reaches the target 0.8 x 20 N within the settling tolerance (v < 1 mm/s: F within c v + k dt v)
  EXPECT_DOUBLE_EQ(r.F_S_target, 16.0);
  EXPECT_NEAR(r.stages[0].F_S_r_end, 16.0, 0.2);
  EXPECT_NEAR(r.stages[0].ER_S_end, (16.0 - sc.F0_S) / sc.k_S / setup.dims.shaft_radius, 0.01);
  // TPO: one cone diameter at 0.05 m/s, the shaft holding its force
  EXPECT_NEAR(r.stages[1].tip_advance, 0.0356, 0.05 * 1e-5 * 2);
  EXPECT_NEAR(r.stages[1].t_end - r.stages[1].t_start, 0.0356 / 0.05, 1e-4);
  EXPECT_NEAR(r.stages[1].F_S_r_end, 16.0, 0.2);
  // Q_T at the end: its mean over the last completed oscillation period, 0.6-0.7 s (advance 30-35 mm)
  EXPECT_NEAR(r.stages[1].Q_T_end, sc.dQT_dz * 0.0325, 1e-3);
  // TAE target (Q_S,max + Q_T end) / mu
  EXPECT_NEAR(r.F_T_target, (0.5 + sc.dQT_dz * 0.0325) / 0.275, 1e-2);
  EXPECT_NEAR(r.stages[2].F_Tcyl_r_end, r.F_T_target, 0.1);
  // SC and TAC back to the original radii, SR as far as the tip went
  EXPECT_NEAR(r.stages[3].ER_S_end, 0.0, 1e-4);
  EXPECT_NEAR(r.shaft_advance, r.tip_advance, 0.1 * 1e-5 + 1e-9);
  EXPECT_NEAR(r.stages[5].ER_T_end, 0.0, 1e-4);
  // works: W_SE = int F du of the spring to its SE end; W_TP = int Q_T v_p dt = dQT/dz a^2 / 2;
  // W_TO = F_x v_TO t_TPO; W_SR = Q_S x shaft advance
  const double u = r.stages[0].ER_S_end * setup.dims.shaft_radius;
  EXPECT_NEAR(r.works.W_SE, sc.F0_S * u + 0.5 * sc.k_S * u * u, 0.01 * r.works.W_SE);
  EXPECT_NEAR(r.works.W_TP, 0.5 * sc.dQT_dz * 0.0356 * 0.0356, 1e-3 * r.works.W_TP);
  EXPECT_NEAR(r.works.W_TO, sc.F_x * 0.8 * 0.0356 / 0.05, 1e-3 * r.works.W_TO);
  EXPECT_NEAR(r.works.W_SR, sc.Q_S * r.shaft_advance, 1e-3 * r.works.W_SR);
  EXPECT_GT(r.works.W_SC, 0.0);
  EXPECT_GT(r.works.W_TAC, 0.0);
  double sum = 0.0;
  for (const auto& s : r.stages) sum += s.work;
  EXPECT_NEAR(sum, r.works.total(), 1e-12 * r.works.total());
}

TEST(DemCycleMachine, TipResistanceBeyondTheShaftAnchorEndsTpoOnC3) {
  DemCycleSetup setup = ScriptedSetup();
  Script sc;
  sc.dQT_dz = 300.0;  // mu_p F_S = 0.35 x 16 = 5.6 N is reached at 18.7 mm
  // without oscillation C3 tests the (filtered) Q_T at every step
  setup.cycle.oscillation_velocity = 0.0;
  ScriptRun r = RunScript(setup, sc);
  ASSERT_GE(r.stages.size(), 2u) << Ends(r);
  EXPECT_EQ(r.stages[1].end, StageEnd::C3) << Ends(r);
  EXPECT_NEAR(r.stages[1].tip_advance, 0.35 * r.stages[1].F_S_r_end / 300.0, 2e-4);
  EXPECT_EQ(r.status, RunStatus::Ok) << Ends(r);
  // oscillating, C3 tests Q_T's mean as each 0.1 s period completes: the mean of the period
  // ending at 0.5 s (Q_T at 22.5 mm, 6.75 N) is the first above 5.6 N (that ending at 0.4 s: 5.25 N)
  setup.cycle.oscillation_velocity = 0.8;
  r = RunScript(setup, sc);
  ASSERT_GE(r.stages.size(), 2u) << Ends(r);
  EXPECT_EQ(r.stages[1].end, StageEnd::C3) << Ends(r);
  EXPECT_NEAR(r.stages[1].tip_advance, 0.025, 1e-4);
  EXPECT_NEAR(r.stages[1].Q_T_end, 300.0 * 0.0225, 0.02);
  EXPECT_NEAR(r.F_T_target, (0.5 + 300.0 * 0.0225) / 0.275, 0.1);
}

TEST(DemCycleMachine, ASpikeInOnePhaseOfTheOscillationCountsByItsShareOfThePeriod) {
  DemCycleSetup setup = ScriptedSetup();
  Script sc;
  sc.spike = 40.0;  // 2 ms of 40 N in every 0.1 s: 0.8 N of the period's mean, 7 x mu_p F_S = 5.6 N
  ScriptRun r = RunScript(setup, sc);
  ASSERT_EQ(r.status, RunStatus::Ok) << Ends(r);
  EXPECT_EQ(Ends(r), "SE:C1 TPO:C4 TAE:C5 SC:C7 SR:C8 TAC:C10 ");
  // the target carries the last completed period's mean, the ramp's 0.65 N and the spike's 0.8 N
  EXPECT_NEAR(r.stages[1].Q_T_end, sc.dQT_dz * 0.0325 + 0.8, 2e-3);
  EXPECT_NEAR(r.F_T_target, (0.5 + sc.dQT_dz * 0.0325 + 0.8) / 0.275, 1e-2);
  // tested on every step, the spikes end TPO at the first one (45 ms)
  setup.cycle.oscillation_velocity = 0.0;
  r = RunScript(setup, sc);
  ASSERT_GE(r.stages.size(), 2u) << Ends(r);
  EXPECT_EQ(r.stages[1].end, StageEnd::C3) << Ends(r);
  EXPECT_NEAR(r.stages[1].t_end - r.stages[1].t_start, 0.045, 1e-4);
}

TEST(DemCycleMachine, SoftShaftSoilEndsSeOnC2AndTheTipCannotAdvance) {
  DemCycleSetup setup = ScriptedSetup();
  Script sc;
  sc.k_S = 200.0;  // 16 N would need u = 70 mm: ER 3.7 > 0.5
  ScriptRun r = RunScript(setup, sc);
  ASSERT_GE(r.stages.size(), 1u);
  EXPECT_EQ(r.stages[0].end, StageEnd::C2) << Ends(r);
  EXPECT_GT(r.stages[0].ER_S_end, 0.5);
  EXPECT_EQ(r.status, RunStatus::NoAdvance) << Ends(r);
}

TEST(DemCycleMachine, SoftTipSoilEndsTaeOnC6AndTheAnchorStaysAtItsLimit) {
  DemCycleSetup setup = ScriptedSetup();
  Script sc;
  sc.k_T = 20.0;
  sc.Q_S = 0.1;  // below mu F_Tcyl,r = 0.275 x 1.18 N of the soft anchor at its limit (else C9)
  ScriptRun r = RunScript(setup, sc);
  ASSERT_EQ(r.stages.size(), 6u) << Ends(r);
  EXPECT_EQ(r.stages[2].end, StageEnd::C6) << Ends(r);
  EXPECT_NEAR(r.stages[3].ER_T_end, r.stages[2].ER_T_end, 1e-9);  // held at the limit through SC
}

TEST(DemCycleMachine, ShaftResistanceAboveTheTipAnchorIsAnAnchorSlip) {
  DemCycleSetup setup = ScriptedSetup();
  Script sc;
  sc.Q_S = 100.0;
  ScriptRun r = RunScript(setup, sc);
  ASSERT_EQ(r.stages.size(), 5u) << Ends(r);
  EXPECT_EQ(r.stages[4].end, StageEnd::AnchorSlip);
  EXPECT_EQ(r.status, RunStatus::AnchorSlip);
}

TEST(DemCycleMachine, AStageThatCannotEndTimesOut) {
  DemCycleSetup setup = ScriptedSetup();
  setup.cycle.tip_velocity = 1e-3;  // 35.6 s for one diameter
  setup.max_stage_time = 0.5;
  Script sc;
  ScriptRun r = RunScript(setup, sc);
  EXPECT_EQ(r.status, RunStatus::Timeout);
}

// A machine saved and restored into a new one every 997 steps (in every stage, mid-increment,
// mid-oscillation, with the load filter and the time series on) or every other step (what matters
// for a few steps only: an increment's settling counts its samples) runs the cycle of the
// uninterrupted machine bit for bit; so does the cycle whose tip anchor is held at its limit.
TEST(DemCycleMachine, SavedAndRestoredAlongTheWayRunsTheSameCycle) {
  DemCycleSetup setup = ScriptedSetup();
  setup.filter_time = 2e-4;
  setup.record_every = 53;
  Script sc;
  const ScriptRun whole = RunScript(setup, sc);
  ASSERT_EQ(Ends(whole), "SE:C1 TPO:C4 TAE:C5 SC:C7 SR:C8 TAC:C10 ");
  const ScriptRun restored = RunScript(setup, sc, 1e-5, 997);
  EXPECT_GT(restored.restores, 20);
  ExpectSameRun(whole, restored);
  DemCycleSetup quiet = setup;
  quiet.record_every = 0;  // (each save copies the samples)
  ExpectSameRun(RunScript(quiet, sc), RunScript(quiet, sc, 1e-5, 2));
  Script held;
  held.k_T = 20.0;
  held.Q_S = 0.1;
  const ScriptRun whole_held = RunScript(setup, held);
  ASSERT_EQ(whole_held.stages.size(), 6u);
  ASSERT_EQ(whole_held.stages[2].end, StageEnd::C6);
  ExpectSameRun(whole_held, RunScript(setup, held, 1e-5, 997));
}

TEST(DemCycleMachine, RestoreRefusesTruncatedBytes) {
  DemCycleMachine m(ScriptedSetup(), 0.5, 0.0);
  BinaryWriter w;
  m.Save(w);
  const std::string cut = w.str().substr(0, w.str().size() - 3);
  DemCycleMachine other(ScriptedSetup(), 0.5, 0.0);
  BinaryReader in(cut);
  EXPECT_FALSE(other.Restore(in));
}

TEST(DemCycleMachine, RejectsAMissingPeakForce) {
  DemCycleSetup setup = ScriptedSetup();
  setup.F_S_r_peak = 0.0;
  EXPECT_THROW(DemCycleMachine(setup, 0.5, 0.0), InputError);
}

// the peak test's steadiness: a force still rising by more than the allowed fraction per window is
// never steady; a saturating one is, where its rise over the window first falls below the fraction
TEST(PeakCurve, SteadyWhereTheRiseOverTheWindowFallsBelowTheFraction) {
  PeakCriterion c;  // window 0.05, rise 0.03
  const double dER = 1e-4;
  PeakCurve rising(c);
  for (double ER = dER; ER <= 0.5; ER += dER) ASSERT_FALSE(rising.Add(ER, 1000.0 * (1.0 + ER))) << ER;  // +3.4 %..5 %
  EXPECT_NEAR(rising.last_rise(), 0.05 / 1.45, 1e-3);

  PeakCurve saturating(c);
  auto F = [](double ER) { return 1000.0 * (1.0 - std::exp(-ER / 0.05)); };
  double steady_at = 0.0;
  for (double ER = dER; ER <= 0.5 && steady_at == 0.0; ER += dER)
    if (saturating.Add(ER, F(ER))) steady_at = ER;
  // F(ER) / F(ER - 0.05) = 1.03: exp(-ER / 0.05) = 0.03 / (1.03 e - 1)
  const double expected = -0.05 * std::log(0.03 / (1.03 * std::exp(1.0) - 1.0));
  EXPECT_NEAR(steady_at, expected, 2 * dER);
  EXPECT_NEAR(saturating.largest(), F(steady_at), 1e-9);
  EXPECT_NEAR(saturating.ER_at_largest(), steady_at, 1e-12);
  // the peak: the mean over the last window, F's integral over it / 0.05, at its middle
  const double window_mean = 1000.0 * (1.0 - (std::exp(-(steady_at - 0.05) / 0.05) - std::exp(-steady_at / 0.05)));
  EXPECT_NEAR(saturating.peak(), window_mean, 0.5);
  EXPECT_LT(saturating.peak(), saturating.largest());
  EXPECT_NEAR(saturating.ER_at_peak(), steady_at - 0.025, 1e-12);
}

// F_S,r,peak is the steady value, not the noise's maximum: a plateau with +-10 % noise (as at 1/6 g)
// gives its mean within 1 %, where the largest sample is 10 % above it
TEST(PeakCurve, ThePeakIsTheLargestWindowMeanNotTheNoisesMaximum) {
  PeakCriterion c;  // window 0.05
  PeakCurve noisy(c);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-0.1, 0.1);
  const double dER = 1e-5;  // about the samples of the reference's peak test
  for (double ER = dER; ER <= 0.27; ER += dER) noisy.Add(ER, 170.0 * std::min(1.0, ER / 0.1) * (1.0 + noise(rng)));
  EXPECT_GT(noisy.largest(), 1.09 * 170.0);
  EXPECT_NEAR(noisy.peak(), 170.0, 0.01 * 170.0);
  // fewer samples than one window: their mean
  PeakCurve short_test(c);
  short_test.Add(0.01, 100.0);
  short_test.Add(0.02, 200.0);
  EXPECT_DOUBLE_EQ(short_test.peak(), 150.0);
  EXPECT_DOUBLE_EQ(short_test.ER_at_peak(), 0.015);
}

// a flat start is not the peak; a spike in the plateau neither ends the test before a window has
// passed nor keeps it going, and moves the peak by its share of the window; with rise 0 the test
// never ends by steadiness
TEST(PeakCurve, ASpikeIsTheLargestSampleNotThePeakAndNoTestWithRiseZero) {
  PeakCriterion c;
  const double dER = 1e-3;
  PeakCurve flat(c);
  double steady_at = 0.0;
  for (int k = 1; k <= 500 && steady_at == 0.0; ++k) {
    const double ER = k * dER;
    // flat (no load-bearing contact yet) to 0.08, rising to 0.18, then a plateau with a spike
    const double F = ER < 0.08 ? 1.0 : ER < 0.18 ? 10000.0 * (ER - 0.08) : (k == 200 ? 1500.0 : 1000.0);
    if (flat.Add(ER, F)) steady_at = ER;
  }
  EXPECT_NEAR(steady_at, 0.25, 1.5 * dER);  // one window after the spike (0.2) raised the largest force
  EXPECT_DOUBLE_EQ(flat.largest(), 1500.0);
  EXPECT_NEAR(flat.ER_at_largest(), 0.2, 1e-9);
  EXPECT_NEAR(flat.peak(), 1000.0 + 500.0 / 50.0, 1e-6);  // the spike is one sample of the window's 50

  c.rise = 0.0;
  PeakCurve off(c);
  for (int k = 1; k <= 500; ++k) ASSERT_FALSE(off.Add(k * dER, 1000.0));
}

TEST(RemoveParticles, KeepsTheOthersInOrderWithTheirIds) {
  DemState s;
  for (int i = 0; i < 5; ++i) {
    s.x.push_back(i), s.y.push_back(0), s.z.push_back(0);
    s.vx.push_back(10 * i), s.vy.push_back(0), s.vz.push_back(0);
    s.fx.push_back(0), s.fy.push_back(0), s.fz.push_back(0);
    s.radius.push_back(1e-3), s.mass.push_back(1.0 + i), s.id.push_back(100 + i);
  }
  s.contacts.valid = true;
  s.forces_valid = true;
  RemoveParticles(s, {0, 1, 0, 1, 0});
  ASSERT_EQ(s.size(), 3);
  EXPECT_EQ(s.id, (std::vector<int>{100, 102, 104}));
  EXPECT_EQ(s.vx, (std::vector<double>{0, 20, 40}));
  EXPECT_EQ(s.mass, (std::vector<double>{1, 3, 5}));
  EXPECT_FALSE(s.contacts.valid);
  EXPECT_FALSE(s.forces_valid);
}

TEST(DimensionsOf, ConvertsTheScenesConeAngleToDegrees) {
  ProbeSpec p;
  p.shaft_diameter = 0.0374;
  p.cone_diameter = 0.0356;
  p.shaft_length = 0.178;
  p.neck_length = 0.0356;
  p.tip_length = 0.0356, p.cone_angle = 60.0 * M_PI / 180.0;  // the scene holds radians
  ProbeDimensions d = DimensionsOf(p);
  EXPECT_NEAR(d.cone_angle, 60.0, 1e-12);
  EXPECT_NEAR(ConeHeight(d), 0.0178 * std::sqrt(3.0), 1e-12);  // R_c / tan 30 deg
}

// the shipped scenes: the full-size one has the study's order of grains (104,320 there; 69,582 here:
// the study's grading within a zone is not given, ours is uniform with d_max / d_min = 1.5 around
// n d50, docs/dem_cycle.md); the compact one ~10^4
TEST(DemScenes, FullSizeSceneHasTheStudysParticleCountAndTheCompactOneIsSmall) {
  const std::string dir = std::string(BURROW_SOURCE_DIR) + "/scenes/";
  BedSetup full = MakeBedSetup(LoadScene(dir + "dem_paper.toml").scene);
  EXPECT_GT(full.total_particles(), 0.5 * 104320);
  EXPECT_LT(full.total_particles(), 1.5 * 104320);
  EXPECT_EQ(full.zones.size(), 5u);
  LoadedScene compact = LoadScene(dir + "dem_cycle.toml");
  BedSetup small = MakeBedSetup(compact.scene);
  EXPECT_LT(small.total_particles(), 12000);
  EXPECT_EQ(compact.scene.ip.install, "wished_in_place");
  // the whole probe is embedded at ip.depth and the cone stays above the floor after its advance
  const ProbeDimensions d = DimensionsOf(compact.scene.probe);
  const double length = d.shaft_length + d.neck_length + d.tip_length + ConeHeight(d);
  EXPECT_GE(compact.scene.ip.depth, length);
  EXPECT_LT(compact.scene.ip.depth + compact.scene.cycle.advance_max * 2 * d.cone_radius, small.bed_height - 0.03);
}

}  // namespace
}  // namespace burrow::dem
