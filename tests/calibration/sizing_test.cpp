// Sizing: every limit holds on every stage of every cycle of the sized design's run, NO DESIGN
// names the limit, the search box is validated, and the written overrides give the sized scene.
// Small depths and budgets keep each test to a few seconds.
#include "calibration/sizing.h"

#include "calibration/uncertainty.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "common/scene.h"
#include "rom/cycle.h"

namespace burrow::calibration {
namespace {

using ::testing::HasSubstr;

Scene Base(const std::string& gravity_set) {
  return LoadSceneWithParams(std::string(BURROW_SOURCE_DIR) + "/scenes/paper.toml",
                             {std::string(BURROW_SOURCE_DIR) + "/data/calibrated/wang2024.toml"}, {gravity_set})
      .scene;
}

SizingSpec Small(double depth, double max_force) {
  SizingSpec s;
  s.target_depth = depth;
  s.objective = "cycles";
  s.limits.max_force = max_force;
  s.global_evaluations = 120;
  s.local_evaluations = 40;
  return s;
}

// reruns the sized scene and checks every limit on every stage of every cycle
void ExpectLimitsHoldOnEveryCycle(const SizingResult& r, const SizingSpec& spec) {
  RunSummary run = rom::RunCycles(r.scene);
  ASSERT_EQ(run.status, burrow::RunStatus::Ok) << run.message;
  EXPECT_GE(run.depth_reached, spec.target_depth);
  EXPECT_LE(run.cycles_completed, spec.max_cycles);
  const double F = spec.limits.max_force;
  if (F > 0) {
    EXPECT_LE(run.F_S_r_target, F);
    EXPECT_LE(run.F_Tcyl_r_target, F);
    for (const auto& st : run.stages) {
      EXPECT_LE(st.F_S_r_end, F) << StageName(st.stage) << " of cycle " << st.cycle;
      EXPECT_LE(st.F_Tcyl_r_end, F) << StageName(st.stage) << " of cycle " << st.cycle;
    }
  }
  if (spec.limits.energy_budget > 0) {
    EXPECT_LE(run.work.total(), spec.limits.energy_budget);
  }
  if (spec.limits.max_diameter > 0) {
    EXPECT_LE(r.scene.probe.shaft_diameter * (1 + r.scene.cycle.ER_S_max), spec.limits.max_diameter);
  }
  // the result's measures are this run's
  RunMeasures m = MeasureRun(r.scene, run, spec.target_depth);
  EXPECT_DOUBLE_EQ(m.F_max(), r.measures.F_max());
  EXPECT_DOUBLE_EQ(m.energy, r.measures.energy);
  EXPECT_EQ(m.cycles, r.measures.cycles);
  // forces grow with depth: the run's largest force is above the first cycle's targets
  EXPECT_GE(m.F_max(), std::max(run.F_S_r_target, run.F_Tcyl_r_target));
}

TEST(Sizing, DefaultBoxIsValidAndOverridesAreChecked) {
  Scene s = Base("gravity.body=moon");
  SizingLimits L;
  SizingBox box = DefaultSizingBox(s, L);
  ASSERT_EQ(box.ranges.size(), 4u);
  for (const auto& r : box.ranges) EXPECT_LT(r.lower, r.upper) << r.key;
  ApplyBoxOverride(box, "shaft_diameter=0.02:0.05", L);
  EXPECT_DOUBLE_EQ(box.Find("shaft_diameter")->lower, 0.02);
  EXPECT_DOUBLE_EQ(box.Find("shaft_diameter")->upper, 0.05);
  ApplyBoxOverride(box, "target_fraction=0.8:0.8", L);  // a fixed variable
  EXPECT_DOUBLE_EQ(box.Find("target_fraction")->upper, 0.8);
  auto message = [&](const std::string& text) {
    try {
      SizingBox b = box;
      ApplyBoxOverride(b, text, SizingLimits{0, 0, 0.4, 0, 0, 0});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message("shaft_diamter=0.01:0.1"), HasSubstr("did you mean \"shaft_diameter\""));
  EXPECT_THAT(message("shaft_diamter=0.01:0.1"), HasSubstr("allowed: shaft_diameter, shaft_length, target_fraction, ER_S_max"));
  EXPECT_THAT(message("shaft_length=0.1"), HasSubstr("must be LO:HI"));
  EXPECT_THAT(message("shaft_length=a:0.2"), HasSubstr("must be LO:HI"));
  EXPECT_THAT(message("shaft_length=0.3:0.2"), HasSubstr("LO must not exceed HI"));
  EXPECT_THAT(message("target_fraction=0.5:1.5"), HasSubstr("cycle.target_fraction"));
  EXPECT_THAT(message("ER_S_max=0.1:0.6"), HasSubstr("--max-expansion = 0.4"));
}

TEST(Sizing, MoonDesignHoldsItsLimitsOnEveryCycle) {
  Scene base = Base("gravity.body=moon");
  SizingSpec spec = Small(0.5, 400.0);
  spec.limits.max_diameter = 0.06;
  SizingResult r = SizeProbe(base, spec);
  ASSERT_TRUE(r.feasible) << r.message;
  EXPECT_FALSE(r.limited_by.empty());
  EXPECT_EQ(r.starts.size(), 2u);
  EXPECT_FALSE(r.convergence.empty());
  ExpectLimitsHoldOnEveryCycle(r, spec);
  // the force limit is where the design stops growing: it binds (or the box or a failure edge does)
  bool force_binds = false;
  for (const auto& c : r.constraints)
    if (c.name == "max_force") force_binds = c.binding;
  EXPECT_TRUE(force_binds || !r.at_bounds.empty() || r.limited_by.find("edge") != std::string::npos) << r.limited_by;
}

TEST(Sizing, MarsDesignHoldsItsLimitsOnEveryCycle) {
  Scene base = Base("gravity.body=mars");
  SizingSpec spec = Small(0.45, 900.0);
  spec.objective = "energy";
  spec.limits.energy_budget = 400.0;
  SizingResult r = SizeProbe(base, spec);
  ASSERT_TRUE(r.feasible) << r.message;
  ExpectLimitsHoldOnEveryCycle(r, spec);
}

TEST(Sizing, NoDesignNamesTheLimitAndByHowMuch) {
  Scene base = Base("gravity.body=mars");
  SizingSpec spec = Small(0.45, 1.0);
  spec.global_evaluations = 60;
  spec.local_evaluations = 10;
  SizingResult r = SizeProbe(base, spec);
  EXPECT_FALSE(r.feasible);
  EXPECT_THAT(r.message, HasSubstr("max_force cannot be met"));
  EXPECT_THAT(r.message, HasSubstr("over the limit of 1 N by"));
  EXPECT_GT(r.measures.F_max(), 1.0);  // the closest candidate's forces, not zeros
}

TEST(Sizing, MeasuresCoverEveryCycleAndWorksAddUp) {
  Scene s = Base("gravity.body=moon");
  s.chamber.height = 1.0;
  s.cycle.cycles = 4;
  RunSummary run = rom::RunCycles(s);
  ASSERT_EQ(run.status, burrow::RunStatus::Ok) << run.message;
  RunMeasures m = MeasureRun(s, run, 0.9);
  EXPECT_EQ(m.cycles, 4);
  EXPECT_FALSE(m.reached);
  EXPECT_GT(m.F_max(), run.F_S_r_target);  // the fourth cycle is deeper than the first
  EXPECT_GT(m.advance_mean, 0.0);
  EXPECT_GT(m.cycles_to_depth, 4.0);
  // the run to its own final depth: the prorated cycles and energy are the run's
  RunMeasures own = MeasureRun(s, run, run.depth_reached);
  EXPECT_TRUE(own.reached);
  EXPECT_NEAR(own.cycles_to_depth, 4.0, 1e-9);
  EXPECT_NEAR(own.energy_to_depth, run.work.total(), 1e-9 * run.work.total());
  // halfway into the last cycle: three cycles and a half, and less energy than the whole run
  double last = run.stages.back().tip_advance;
  RunMeasures half = MeasureRun(s, run, run.depth_reached - 0.5 * last);
  EXPECT_NEAR(half.cycles_to_depth, 3.5, 1e-9);
  EXPECT_LT(half.energy_to_depth, run.work.total());
  EXPECT_GT(half.energy_to_depth, 0.7 * run.work.total());
}

TEST(Sizing, DesignOverridesGiveTheSizedScene) {
  std::string scene = std::string(BURROW_SOURCE_DIR) + "/scenes/paper.toml";
  std::vector<std::string> params = {std::string(BURROW_SOURCE_DIR) + "/data/calibrated/wang2024.toml"};
  Scene base = LoadSceneWithParams(scene, params, {"gravity.body=moon"}).scene;
  SizingSpec spec = Small(0.45, 600.0);
  spec.global_evaluations = 60;
  spec.local_evaluations = 10;
  SizingResult r = SizeProbe(base, spec);
  ASSERT_TRUE(r.feasible) << r.message;
  std::vector<std::string> sets = {"gravity.body=moon"};
  for (const auto& s : DesignOverrides(r)) sets.push_back(s);
  Scene again = LoadSceneWithParams(scene, params, sets).scene;
  EXPECT_EQ(again.probe.shaft_diameter, r.scene.probe.shaft_diameter);
  EXPECT_EQ(again.probe.cone_diameter, r.scene.probe.cone_diameter);
  EXPECT_EQ(again.probe.shaft_length, r.scene.probe.shaft_length);
  EXPECT_EQ(again.cycle.target_fraction, r.scene.cycle.target_fraction);
  EXPECT_EQ(again.cycle.ER_S_max, r.scene.cycle.ER_S_max);
  RunSummary a = rom::RunCycles(again), b = rom::RunCycles(r.scene);
  EXPECT_EQ(a.work.total(), b.work.total());
  EXPECT_EQ(a.cycles_completed, b.cycles_completed);
}

// --confidence 0.95: the limits hold at the upper bounds of the design's own intervals, checked by
// a propagation of its own, and the margins the result reports are those at the upper bounds
TEST(Sizing, ConfidenceDesignKeepsItsUpperBoundsWithinTheLimits) {
  Scene base = Base("gravity.body=moon");
  SizingSpec spec = Small(0.5, 400.0);
  spec.limits.max_diameter = 0.06;
  CalibrationCovariance cov = CalibratedCovariance(std::string(BURROW_SOURCE_DIR) + "/calibration/paper.toml",
                                                   std::string(BURROW_SOURCE_DIR) + "/data/calibrated/wang2024.toml");
  ConfidenceSpec cs;
  cs.confidence = 0.95;
  SizingResult r = SizeProbeWithConfidence(base, spec, &cov, cs);
  ASSERT_TRUE(r.feasible) << r.message;
  ASSERT_TRUE(r.has_uncertainty);
  EXPECT_TRUE(r.uncertainty.used_for_limits);
  EXPECT_GE(r.uncertainty.rounds, 1);
  ExpectLimitsHoldOnEveryCycle(r, spec);
  DesignUncertainty u = PropagateToDesign(cov, r.scene, spec.target_depth, 0.95);
  const PredictionInterval *shaft = u.Find("F_shaft_max"), *tip = u.Find("F_tip_max");
  ASSERT_TRUE(shaft && tip);
  EXPECT_GT(shaft->half_width, 0.0);
  EXPECT_LE(std::max(shaft->upper, tip->upper), spec.limits.max_force);
  for (const auto& c : r.constraints) {
    if (c.name == "depth") continue;
    EXPECT_FALSE(std::isnan(c.upper)) << c.name;
    EXPECT_GE(c.margin_upper, 0.0) << c.name;
    EXPECT_DOUBLE_EQ(c.margin, c.margin_upper) << c.name;
    EXPECT_GE(c.upper, c.value) << c.name;
  }
  // without a confidence the intervals are reported at 0.95 but the nominal run decides
  SizingResult nominal = SizeProbeWithConfidence(base, spec, &cov, ConfidenceSpec{});
  ASSERT_TRUE(nominal.feasible) << nominal.message;
  ASSERT_TRUE(nominal.has_uncertainty);
  EXPECT_FALSE(nominal.uncertainty.used_for_limits);
  EXPECT_DOUBLE_EQ(nominal.uncertainty.confidence, 0.95);
  EXPECT_THROW(SizeProbeWithConfidence(base, spec, nullptr, cs), InputError);  // a confidence needs a covariance
  cs.confidence = 1.0;
  EXPECT_THROW(SizeProbeWithConfidence(base, spec, &cov, cs), InputError);
}

TEST(Sizing, BadSpecIsRefused) {
  Scene base = Base("gravity.body=moon");
  SizingSpec spec = Small(0.2, 100.0);
  EXPECT_THROW(SizeProbe(base, spec), InputError);  // above the initial penetration depth
  spec.target_depth = 0.5;
  spec.objective = "speed";
  EXPECT_THROW(SizeProbe(base, spec), InputError);
}

}  // namespace
}  // namespace burrow::calibration
