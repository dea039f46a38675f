// The LIGGGHTS deck's cost estimate, README and Slurm job (dem_reference/liggghts_job.h): a cycle
// deck's estimate counts the peak test and every stage, each from its rule (the ROM's duration
// times the safety factor for SE and TAE, the constant-velocity limit for the others, exact for the
// peak test), the README's cost table has a row for each, and the job's time covers the estimate.
#include "dem_reference/liggghts_job.h"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>

#include "common/cycle_rules.h"
#include "common/scene.h"

namespace {

using namespace burrow;
using namespace burrow::dem;

struct CycleDeck {
  Scene scene;
  LiggghtsDeck deck;
};

CycleDeck MakeCycleDeck(const std::string& stage = "cycle") {
  LoadedScene L = LoadScene(std::string(BURROW_SOURCE_DIR) + "/scenes/liggghts_cycle.toml");
  LiggghtsExportOptions o;
  o.stage = stage;
  return {L.scene, MakeLiggghtsDeck(L.scene, MakeBedSetup(L.scene), o)};
}

const LiggghtsCostPart* Part(const LiggghtsCost& c, const std::string& name) {
  for (const auto& p : c.parts)
    if (p.name == name) return &p;
  return nullptr;
}

// [h] the #SBATCH --time of a job
double SlurmHours(const std::string& job) {
  std::smatch m;
  if (!std::regex_search(job, m, std::regex("#SBATCH --time=(\\d+):(\\d+):(\\d+)"))) return -1.0;
  return std::stod(m[1]) + std::stod(m[2]) / 60.0 + std::stod(m[3]) / 3600.0;
}

TEST(LiggghtsJob, CycleEstimateCountsThePeakTestAndEveryStage) {
  const auto [sc, deck] = MakeCycleDeck();
  ASSERT_GT(deck.cycle_chunk, 0);
  const std::int64_t C = deck.cycle_chunk;
  const double T = C * deck.dt;
  RomStageTimes rom;
  rom.seconds = {0.004, 0.001, 0.006, 0.002, 0.002, 0.001};
  rom.source = "test ROM";
  const LiggghtsCost c = EstimateLiggghtsCost(deck, sc.gravity.g, &rom);
  // the parts in the order the deck runs them: its own settling (no --bed), the IP, the peak test, the stages
  std::vector<std::string> names;
  for (const auto& p : c.parts) names.push_back(p.name);
  EXPECT_EQ(names, (std::vector<std::string>{"settling", "initial penetration", "peak test", "SE", "TPO", "TAE", "SC",
                                             "SR", "TAC"}));
  // the peak test: out to dem.peak_expansion at cycle.peak_velocity and back, whole chunks, plus the alignment
  const double R_S = sc.probe.shaft_diameter / 2, R_c = sc.probe.cone_diameter / 2;
  const long pk = long(std::ceil(sc.dem.peak_expansion * R_S / (sc.cycle.peak_velocity * T) - 1e-9));
  EXPECT_EQ(Part(c, "peak test")->steps, (2 * pk + 1) * C);
  // force control: the safety factor times the ROM's duration in whole chunks
  EXPECT_EQ(Part(c, "SE")->steps, long(std::ceil(kRomDurationSafety * 0.004 / T)) * C);
  EXPECT_EQ(Part(c, "TAE")->steps, long(std::ceil(kRomDurationSafety * 0.006 / T)) * C);
  EXPECT_DOUBLE_EQ(Part(c, "SE")->rom_seconds, 0.004);
  // constant velocity to a limit: the chunks to that limit, whatever the ROM says
  const double adv = AdvanceLimit(sc.cycle, 2 * R_c);
  EXPECT_EQ(Part(c, "TPO")->steps, long(std::ceil(adv / (sc.cycle.tip_velocity * T) - 1e-9)) * C);
  EXPECT_EQ(Part(c, "SR")->steps, long(std::ceil(adv / (sc.cycle.retraction_velocity * T) - 1e-9)) * C);
  const double over = sc.cycle.peak_velocity * T;
  EXPECT_EQ(Part(c, "SC")->steps,
            long(std::ceil((sc.cycle.ER_S_max * R_S + over) / (sc.cycle.contraction_velocity * T) - 1e-9)) * C);
  EXPECT_EQ(Part(c, "TAC")->steps,
            long(std::ceil((sc.cycle.ER_T_max * R_c + over) / (sc.cycle.contraction_velocity * T) - 1e-9)) * C);
  // the cycle's steps are the parts' and cost more per step than the IP's (the staves' meshes)
  std::int64_t cycle = 0;
  double hours = 0.0;
  for (const auto& p : c.parts) {
    EXPECT_GT(p.steps, 0) << p.name;
    EXPECT_NEAR(p.seconds, p.steps * deck.dt, 1e-12) << p.name;
    if (p.name != "settling" && p.name != "initial penetration") cycle += p.steps;
    hours += p.core_hours;
  }
  EXPECT_EQ(c.cycle_steps, cycle);
  EXPECT_NEAR(c.core_hours, hours, 1e-12 * hours);
  EXPECT_DOUBLE_EQ(c.step_core_seconds, deck.particles / kLiggghtsRate);
  EXPECT_DOUBLE_EQ(c.cycle_step_core_seconds, (deck.particles + c.ranks * kLiggghtsCycleStepOverhead) / kLiggghtsRate);
  EXPECT_GT(c.cycle_step_core_seconds, c.step_core_seconds);
  EXPECT_NEAR(Part(c, "SE")->core_hours, Part(c, "SE")->steps * c.cycle_step_core_seconds / 3600.0, 1e-15);
  // the same deck's IP-only estimate is the first two parts
  const auto ip = MakeCycleDeck("ip");
  const LiggghtsCost ci = EstimateLiggghtsCost(ip.deck, sc.gravity.g);
  EXPECT_EQ(ci.parts.size(), 2u);
  EXPECT_EQ(ci.cycle_steps, 0);
  EXPECT_NEAR(c.core_hours - ci.core_hours, cycle * c.cycle_step_core_seconds / 3600.0, 1e-9 * c.core_hours);
  // a longer ROM stage: more steps; a stage the ROM did not reach (or no ROM): the timeout
  rom.seconds[0] = 0.04;
  EXPECT_GT(EstimateLiggghtsCost(deck, sc.gravity.g, &rom).cycle_steps, c.cycle_steps);
  rom.seconds[2] = -1.0;
  EXPECT_EQ(Part(EstimateLiggghtsCost(deck, sc.gravity.g, &rom), "TAE")->steps, deck.max_stage_chunks * C);
  EXPECT_EQ(Part(EstimateLiggghtsCost(deck, sc.gravity.g), "SE")->steps, deck.max_stage_chunks * C);
  rom.seconds[0] = 1e3;  // capped at the timeout
  EXPECT_EQ(Part(EstimateLiggghtsCost(deck, sc.gravity.g, &rom), "SE")->steps, deck.max_stage_chunks * C);
}

TEST(LiggghtsJob, ReadmeCostTableHasEveryStageAndTheJobCoversTheEstimate) {
  const auto [sc, deck] = MakeCycleDeck();
  RomStageTimes rom;
  rom.seconds = {0.004, 0.001, 0.006, 0.002, 0.002, 0.001};
  rom.source = "the test's ROM durations";
  const LiggghtsCost c = EstimateLiggghtsCost(deck, sc.gravity.g, &rom);
  const std::string readme = DeckReadme(deck, sc, c, "burrow export liggghts X", "DIR", false);
  for (const char* row : {"| settling |", "| initial penetration |", "| peak test |", "| SE |", "| TPO |", "| TAE |",
                          "| SC |", "| SR |", "| TAC |", "| **total** |"})
    EXPECT_NE(readme.find(row), std::string::npos) << row;
  EXPECT_NE(readme.find("**they are estimates**"), std::string::npos);
  EXPECT_NE(readme.find("the test's ROM durations"), std::string::npos);
  EXPECT_NE(readme.find("burrow import liggghts DIR"), std::string::npos);
  EXPECT_NE(readme.find("sbatch job.slurm"), std::string::npos);
  EXPECT_NE(readme.find("-var cycle_probe_chunks"), std::string::npos);
  EXPECT_EQ(readme.find("not in the estimate"), std::string::npos);
  // the job: the estimate's ranks, a time that covers the core-hours at the ranks (at 50 % efficiency)
  const std::string job = DeckSlurmJob(deck, c);
  EXPECT_NE(job.find("#SBATCH --ntasks=" + std::to_string(c.ranks) + "\n"), std::string::npos);
  const double h = SlurmHours(job);
  EXPECT_GE(h, c.wall_hours);
  EXPECT_GE(h * c.ranks, 2.0 * c.core_hours);
  // the deck's own -var settle_max_steps in both when the settling estimate needs more steps
  LiggghtsDeck short_settle = deck;
  short_settle.settle_max_steps = c.settle_steps / 2;
  const std::string vars = DeckRunVars(short_settle, c);
  EXPECT_EQ(vars, " -var settle_max_steps " + std::to_string(2 * c.settle_steps));
  EXPECT_NE(DeckSlurmJob(short_settle, c).find("-log log.liggghts" + vars + "\n"), std::string::npos);
  EXPECT_NE(DeckReadme(short_settle, sc, c, "x", "DIR", false).find("-log log.liggghts" + vars + "\n"),
            std::string::npos);
  EXPECT_EQ(DeckRunVars(deck, c), "");
}

TEST(LiggghtsJob, RomStageTimesAreTheFirstCyclesDurations) {
  RunSummary s;
  StageRecord r;
  r.stage = Stage::SE, r.t_start = 0.0, r.t_end = 0.3;
  s.stages.push_back(r);
  r.stage = Stage::TPO, r.t_start = 0.3, r.t_end = 0.5;
  s.stages.push_back(r);
  r.cycle = 2, r.stage = Stage::SE, r.t_start = 1.0, r.t_end = 2.0;  // a second cycle does not count
  s.stages.push_back(r);
  const RomStageTimes t = RomStageTimesOf(s, "src");
  EXPECT_DOUBLE_EQ(t.seconds[0], 0.3);
  EXPECT_DOUBLE_EQ(t.seconds[1], 0.2);
  EXPECT_LT(t.seconds[2], 0.0);
  EXPECT_EQ(t.source, "src");
}

}  // namespace
