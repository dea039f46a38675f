// The cycle rules both engines apply (src/common/cycle_rules.h) and the cycle's vocabulary
// (src/common/cycle.h): targets, increments, settling, limits, records, work booking, names.
#include "common/cycle_rules.h"

#include <gtest/gtest.h>

#include <sstream>

#include "common/error.h"

namespace burrow {
namespace {

TEST(CycleRules, TargetsFollowTheStudysDefinitions) {
  CycleSpec cy;
  cy.target_fraction = 0.8;
  EXPECT_DOUBLE_EQ(ShaftAnchorTarget(cy, 2000.0), 1600.0);
  // the tip anchor carries Q_S,max + Q_T through the soil's friction
  EXPECT_DOUBLE_EQ(TipAnchorTarget(100.0, 175.0, 0.275), 1000.0);
  EXPECT_DOUBLE_EQ(TipAnchorTarget(0.0, 275.0, 0.275), 1000.0);  // wished in place: no IP
}

TEST(CycleRules, IncrementsEndExactlyOnTheTarget) {
  ForceIncrements inc{100.0, 1100.0, 4};
  EXPECT_FALSE(inc.AlreadyReached());
  EXPECT_DOUBLE_EQ(inc.Step(), 250.0);
  EXPECT_DOUBLE_EQ(inc.Applied(1), 350.0);
  EXPECT_DOUBLE_EQ(inc.Applied(2), 600.0);
  EXPECT_DOUBLE_EQ(inc.Applied(3), 850.0);
  // the last applies the target bit for bit, whatever the rounding of the steps
  ForceIncrements odd{0.1, 1.0 / 3.0 + 7.0, 7};
  EXPECT_EQ(odd.Applied(7), odd.F_target);
  for (int k = 1; k < 7; ++k) EXPECT_LT(odd.Applied(k), odd.Applied(k + 1));
  EXPECT_TRUE((ForceIncrements{500.0, 400.0, 5}).AlreadyReached());
  EXPECT_TRUE((ForceIncrements{400.0, 400.0, 5}).AlreadyReached());
}

TEST(CycleRules, AnIncrementSettlesWhenTheVelocityFallsBelowTheLimitAfterItsPeak) {
  const double v_settle = 1e-3;
  IncrementSettling s;
  // rising: never settled, even below the limit
  EXPECT_FALSE(s.Sample(2e-4, v_settle));
  EXPECT_FALSE(s.Sample(5e-3, v_settle));
  EXPECT_FALSE(s.Sample(8e-3, v_settle));
  EXPECT_FALSE(s.Sample(2e-3, v_settle));  // falling, still above the limit
  EXPECT_TRUE(s.Sample(9e-4, v_settle));
  // a peak below the limit: settled once the velocity has halved (the debounce for noisy DEM loads)
  s.Reset();
  EXPECT_FALSE(s.Sample(4e-4, v_settle));
  EXPECT_FALSE(s.Sample(6e-4, v_settle));
  EXPECT_FALSE(s.Sample(5e-4, v_settle));
  EXPECT_TRUE(s.Sample(2.9e-4, v_settle));
  // the first samples of an increment never settle it
  s.Reset();
  EXPECT_FALSE(s.Sample(1e-2, v_settle));
  EXPECT_FALSE(s.Sample(0.0, v_settle));
  EXPECT_TRUE(s.Sample(0.0, v_settle));
}

TEST(CycleRules, CriteriaMargins) {
  CycleSpec cy;
  cy.advance_max = 1.0;
  EXPECT_DOUBLE_EQ(AdvanceLimit(cy, 0.0356), 0.0356);
  EXPECT_LT(ShaftPushMargin(0.35, 100.0, 36.0), 0.0);  // C3: 35 N cannot push 36 N
  EXPECT_GT(ShaftPushMargin(0.35, 100.0, 34.0), 0.0);
  EXPECT_LT(TipHoldMargin(0.275, 100.0, 28.0), 0.0);  // C9: the tip anchor slips
  EXPECT_GT(TipHoldMargin(0.275, 100.0, 27.0), 0.0);
  EXPECT_TRUE(NoAdvance(0.9e-3 * 0.0356, 0.0356));
  EXPECT_FALSE(NoAdvance(1.1e-3 * 0.0356, 0.0356));
  EXPECT_TRUE(AtExpansionLimit(0.5, 0.5));
  EXPECT_TRUE(AtExpansionLimit(0.5 * (1 - 1e-10), 0.5));
  EXPECT_FALSE(AtExpansionLimit(0.499, 0.5));
}

TEST(CycleRules, TheTipResistanceOfAnOscillationIsItsMeanOverEachCompletedPeriod) {
  CycleSpec cy;
  cy.oscillation_velocity = 0.8;
  cy.oscillation_left = 0.025, cy.oscillation_right = 0.05, cy.oscillation_back = 0.025;
  EXPECT_DOUBLE_EQ(OscillationPeriod(cy), 0.1);
  cy.oscillation_velocity = 0.0;
  EXPECT_EQ(OscillationPeriod(cy), 0.0);  // no oscillation, no period
  PeriodMean m;
  m.period = 0.1;
  // Q_T = 10 N with a 2 ms spike of 500 N in each period of 1000 steps of 0.1 ms
  int completed = 0;
  for (int k = 0; k < 2500; ++k) {
    const double x = (k % 1000 >= 450 && k % 1000 < 470) ? 500.0 : 10.0;
    if (m.Add(x, 1e-4)) {
      ++completed;
      EXPECT_EQ(k % 1000, 999) << "a period completes on its last step";
      EXPECT_NEAR(m.Mean(), 10.0 + 0.02 * 490.0, 1e-9);
    }
  }
  EXPECT_EQ(completed, 2);
  EXPECT_NEAR(m.Mean(), 19.8, 1e-9);  // the half period under way does not count yet
  PeriodMean first;
  first.period = 0.1;
  first.Add(4.0, 0.01), first.Add(8.0, 0.03);
  EXPECT_FALSE(first.complete);
  EXPECT_DOUBLE_EQ(first.Mean(), 7.0);  // before a period completes: the mean so far
}

TEST(CycleRules, StageRecordFromTwoSnapshots) {
  StageSnapshot start{1.0, 0.001, 0.0, 10.0}, now{1.5, 0.003, 0.0005, 12.5};
  StageRecord r = MakeStageRecord(Stage::TPO, 2, StageEnd::C4, start, now, StageLoads{900.0, 50.0, 300.0}, 0.03,
                                  0.0, 0.02, 0.01);
  EXPECT_EQ(r.stage, Stage::TPO);
  EXPECT_EQ(r.cycle, 2);
  EXPECT_EQ(r.end, StageEnd::C4);
  EXPECT_DOUBLE_EQ(r.t_start, 1.0);
  EXPECT_DOUBLE_EQ(r.t_end, 1.5);
  EXPECT_DOUBLE_EQ(r.ER_S_end, 0.15);
  EXPECT_DOUBLE_EQ(r.ER_T_end, 0.05);
  EXPECT_DOUBLE_EQ(r.v_S_r_mean, 0.004);
  EXPECT_DOUBLE_EQ(r.v_T_r_mean, 0.001);
  EXPECT_DOUBLE_EQ(r.work, 2.5);  // this stage's own work
  EXPECT_DOUBLE_EQ(r.Q_T_end, 300.0);
  EXPECT_DOUBLE_EQ(MakeStageRecord(Stage::SR, 1, StageEnd::C8, start, now, StageLoads{0, 0, 300.0}, 0, 0, 1, 1).Q_T_end,
                   0.0);  // Q_T_end is TPO's alone
}

TEST(CycleRules, WorksAreBookedByStage) {
  MotionPowers p{1.0, 2.0, 4.0, 8.0, 16.0};
  auto total = [](const Works& w) { return w.total(); };
  EXPECT_DOUBLE_EQ(WorkRates(Stage::SE, p).W_SE, 1.0);
  EXPECT_DOUBLE_EQ(total(WorkRates(Stage::SE, p)), 1.0);
  Works tpo = WorkRates(Stage::TPO, p);
  EXPECT_DOUBLE_EQ(tpo.W_SE, 1.0);  // eq. (2): the shaft's expansion while it holds its force
  EXPECT_DOUBLE_EQ(tpo.W_TP, 4.0);
  EXPECT_DOUBLE_EQ(tpo.W_TO, 8.0);
  EXPECT_DOUBLE_EQ(total(tpo), 13.0);
  EXPECT_DOUBLE_EQ(WorkRates(Stage::TAE, p).W_TAE, 2.0);
  Works sc = WorkRates(Stage::SC, p);
  EXPECT_DOUBLE_EQ(sc.W_SC, 1.0);
  EXPECT_DOUBLE_EQ(sc.W_TAE, 2.0);  // the tip anchor expanding to hold its target
  Works sr = WorkRates(Stage::SR, p);
  EXPECT_DOUBLE_EQ(sr.W_SR, 16.0);
  EXPECT_DOUBLE_EQ(sr.W_TAE, 2.0);
  EXPECT_DOUBLE_EQ(total(WorkRates(Stage::TAC, p)), 2.0);
  Works w;
  AddWorks(w, tpo, 0.5);
  EXPECT_DOUBLE_EQ(w.total(), 6.5);
}

TEST(CycleVocabulary, NamesRoundTripAndFailuresMapToStatuses) {
  for (StageEnd e : {StageEnd::C1, StageEnd::C2, StageEnd::C3, StageEnd::C4, StageEnd::C5, StageEnd::C6, StageEnd::C7,
                     StageEnd::C8, StageEnd::C10, StageEnd::AnchorSlip, StageEnd::SolverFailure, StageEnd::Timeout}) {
    ASSERT_TRUE(StageEndFromName(StageEndName(e)).has_value()) << StageEndName(e);
    EXPECT_EQ(*StageEndFromName(StageEndName(e)), e);
    EXPECT_GT(std::string(StageEndMeaning(e)).size(), 10u);
  }
  EXPECT_STREQ(StageEndName(StageEnd::C10), "C10");
  EXPECT_TRUE(IsCriterion(StageEnd::C8));
  EXPECT_FALSE(IsCriterion(StageEnd::AnchorSlip));
  EXPECT_EQ(StatusOf(StageEnd::AnchorSlip), RunStatus::AnchorSlip);
  EXPECT_EQ(StatusOf(StageEnd::Timeout), RunStatus::Timeout);
  EXPECT_FALSE(StageEndFromName("C9").has_value());  // a slip is anchor_slip, never C9
  EXPECT_FALSE(RunStatusFromName("no_push").has_value());
  EXPECT_EQ(*RunStatusFromName("porosity_off_target"), RunStatus::PorosityOffTarget);
  std::ostringstream os;
  os << RunStatus::NoAdvance << ' ' << StageEnd::C4;
  EXPECT_EQ(os.str(), "no_advance C4");
}

}  // namespace
}  // namespace burrow
