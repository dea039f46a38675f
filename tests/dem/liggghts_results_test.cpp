// Reading LIGGGHTS' output (dem_reference/liggghts_results.h): forces.txt rows, a cut-off last row
// dropped, malformed rows named; the log's notes, errors and loop times; the IP curve and the works
// from the samples (W = sum fz v N dt: exact for a constant force).
#include "dem_reference/liggghts_results.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <unistd.h>

#include "common/cycle_rules.h"
#include "common/error.h"

namespace {

using namespace burrow;
using namespace burrow::dem;

const char* kForces =
    "# Time-averaged data for fix forces\n"
    "# TimeStep v_t v_z_cone f_a[1] f_a[2] f_a[3] f_b[1] f_b[2] f_b[3]\n"
    "10 0.001 0.5 0 0 1.5 0.1 0.2 2\n"
    "20 0.002 0.49 0 0 1.5 0.1 0.2 -4e-1\n";

TEST(LiggghtsResults, ForcesRowsAreParsedAndACutOffLastRowDropped) {
  auto s = ParseLiggghtsForces(kForces, 2, "forces.txt");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[1].step, 20);
  EXPECT_DOUBLE_EQ(s[1].t, 0.002);
  EXPECT_DOUBLE_EQ(s[1].z_cone, 0.49);
  EXPECT_DOUBLE_EQ(s[0].force[1][1], 0.2);
  EXPECT_DOUBLE_EQ(s[1].force[1][2], -0.4);
  // a run stopped while writing: the short last row is dropped
  EXPECT_EQ(ParseLiggghtsForces(std::string(kForces) + "30 0.003 0.48 0 0", 2, "forces.txt").size(), 2u);
  // a short row before the end, a word, too many columns: errors naming the file and line
  try {
    ParseLiggghtsForces("10 0.001 0.5 0 0\n20 0.002 0.49 0 0 1 0 0 1\n", 2, "forces.txt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("forces.txt line 1: a short row"), std::string::npos) << e.what();
  }
  try {
    ParseLiggghtsForces("10 0.001 nope 0 0 1 0 0 1\n", 2, "forces.txt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("forces.txt line 1: \"10 0.001 nope"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected 9 numbers"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseLiggghtsForces("10 0.001 0.5 0 0 1 0 0 1 7\n", 2, "forces.txt"), InputError);
}

TEST(LiggghtsResults, LogNotesErrorsAndLoopTimes) {
  const LiggghtsLog log = ParseLiggghtsLog(
      "LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)\n"
      "burrow: inserted 10 of 10 grains\n"
      "Loop time of 1.5 on 2 procs for 100 steps with 10 atoms, finish time now\n"
      "WARNING: something\n"
      "Loop time of 2.25 on 2 procs for 300 steps with 9 atoms\n"
      "ERROR: Lost atoms: original 10 current 9 (./src/thermo.cpp:1)\n"
      "burrow: ip done at step 400\n");
  EXPECT_EQ(log.notes, (std::vector<std::string>{"inserted 10 of 10 grains", "ip done at step 400"}));
  ASSERT_EQ(log.errors.size(), 1u);
  EXPECT_NE(log.errors[0].find("Lost atoms"), std::string::npos);
  EXPECT_DOUBLE_EQ(log.loop_time, 3.75);
  EXPECT_EQ(log.steps, 400);
  EXPECT_EQ(log.ranks, 2);
  EXPECT_EQ(log.atoms, 9);
  EXPECT_TRUE(log.ip_done);
  EXPECT_FALSE(ParseLiggghtsLog("burrow: ip starts at step 0\n").ip_done);
}

TEST(LiggghtsResults, IpCurveAndWorksFromTheSamples) {
  // parts: shaft, cone; a constant 3 N on the cone and 1 N on the shaft over 4 windows of 10 steps
  std::vector<LiggghtsForceSample> s(4);
  const double v = 0.4, dt = 1e-5, surface = 0.1;
  for (int k = 0; k < 4; ++k) {
    s[k].step = 10 * (k + 1);
    s[k].z_cone = surface + 1e-3 - v * dt * 10 * (k + 1);
    s[k].force = {{0.0, 0.0, 1.0}, {0.5, 0.0, 3.0}};
  }
  s[3].force[1][2] = 5.0;
  const LiggghtsIp ip = LiggghtsIpFromSamples(s, {"shaft", "cone"}, surface, v, dt, 10);
  ASSERT_EQ(ip.depth.size(), 4u);
  EXPECT_NEAR(ip.depth[0], -1e-3 + v * dt * 10, 1e-15);  // surface - z_cone
  EXPECT_DOUBLE_EQ(ip.Q_T[0], 3.0);  // every part but the shaft, vertical only
  EXPECT_DOUBLE_EQ(ip.Q_S[0], 1.0);
  EXPECT_DOUBLE_EQ(ip.Q_T_end, 5.0);
  EXPECT_DOUBLE_EQ(ip.Q_S_max, 1.0);
  EXPECT_DOUBLE_EQ(ip.depth_end, ip.depth[3]);
  // W = sum fz v N dt: shaft 4 x 1 N, cone 3 x 3 N + 5 N, each over 10 steps at 0.4 m/s
  EXPECT_NEAR(ip.work[0], 4 * 1.0 * v * 10 * dt, 1e-15);
  EXPECT_NEAR(ip.work[1], (3 * 3.0 + 5.0) * v * 10 * dt, 1e-15);
  EXPECT_NEAR(ip.work_total, ip.work[0] + ip.work[1], 1e-15);
}

// The cycle from the deck's log lines: each stage's record from its end line and the one before
// (MakeStageRecord), the works of the last line, the targets by cycle_rules.h from the deck's
// measured inputs beside the deck's own.
TEST(LiggghtsResults, CycleStagesAndTargetsFromTheLog) {
  const std::string stage_tail =
      " W_TP 0 W_TO 0 W_TAE 0 W_SC 0 W_SR 0 W_TAC 0";
  std::vector<std::string> notes = {
      "ip done at step 100",
      "targets F_S_r_peak 2 F_S_r_target 1.6 Q_S_max 0.3",
      "stage SE end C1 step 900 t 0.01 u_S 0.0005 u_T 0 F_S_r 1.6 F_Tcyl_r 0 Q_T 1.1 Q_S 0.2 tip_advance 0 "
      "shaft_advance 0 W_tot 0.002 W_SE 0.002" + stage_tail,
      "stage TPO end C4 step 1500 t 0.02 u_S 0.0006 u_T 0 F_S_r 1.5 F_Tcyl_r 0 Q_T 1.2 Q_S 0.2 tip_advance 0.0006 "
      "shaft_advance 0 W_tot 0.003 W_SE 0.0025 W_TP 0.0005 W_TO 0 W_TAE 0 W_SC 0 W_SR 0 W_TAC 0",
      "tip target F_Tcyl_r_target 5.4545 Q_T_end 1.2 Q_S_max 0.3",
      "stage TAE end C5 step 2000 t 0.03 u_S 0.0006 u_T 0.0003 F_S_r 1.4 F_Tcyl_r 5.5 Q_T 1 Q_S 0.2 tip_advance 0.0006 "
      "shaft_advance 0 W_tot 0.005 W_SE 0.0025 W_TP 0.0005 W_TO 0 W_TAE 0.002 W_SC 0 W_SR 0 W_TAC 0",
      "cycle stopped timeout at step 3000"};
  CycleSpec cy;
  cy.target_fraction = 0.8;
  const LiggghtsCycle c = LiggghtsCycleFromNotes(notes, cy, 0.005, 0.004, 0.275);
  ASSERT_EQ(c.stages.size(), 3u);
  EXPECT_EQ(c.stages[0].stage, Stage::SE);
  EXPECT_EQ(c.stages[0].end, StageEnd::C1);
  EXPECT_DOUBLE_EQ(c.stages[0].ER_S_end, 0.0005 / 0.005);
  EXPECT_DOUBLE_EQ(c.stages[0].v_S_r_mean, 0.0005 / 0.01);
  EXPECT_DOUBLE_EQ(c.stages[0].work, 0.002);
  EXPECT_DOUBLE_EQ(c.stages[1].t_start, 0.01);
  EXPECT_DOUBLE_EQ(c.stages[1].Q_T_end, 1.2);  // TPO's only
  EXPECT_DOUBLE_EQ(c.stages[1].tip_advance, 0.0006);
  EXPECT_NEAR(c.stages[1].work, 0.001, 1e-15);
  EXPECT_EQ(c.stages[2].end, StageEnd::C5);
  EXPECT_DOUBLE_EQ(c.stages[2].ER_T_end, 0.0003 / 0.004);
  EXPECT_DOUBLE_EQ(c.work.W_TAE, 0.002);
  EXPECT_DOUBLE_EQ(c.F_S_r_peak, 2.0);
  EXPECT_DOUBLE_EQ(c.F_S_r_target, ShaftAnchorTarget(cy, 2.0));
  EXPECT_DOUBLE_EQ(c.deck_F_S_r_target, 1.6);
  EXPECT_DOUBLE_EQ(c.F_Tcyl_r_target, TipAnchorTarget(0.3, 1.2, 0.275));
  EXPECT_DOUBLE_EQ(c.deck_F_Tcyl_r_target, 5.4545);
  EXPECT_FALSE(c.done);
  EXPECT_EQ(c.stopped, "timeout");
  // a malformed stage line is named
  notes.push_back("stage SR end C8 step x");
  EXPECT_THROW(LiggghtsCycleFromNotes(notes, cy, 0.005, 0.004, 0.275), InputError);
  notes.back() = "stage XX end C8 t 1";
  EXPECT_THROW(LiggghtsCycleFromNotes(notes, cy, 0.005, 0.004, 0.275), InputError);
}

// A cycle with the probe wished in place is read without forces.txt: the installation from the deck's
// notes (the deleted grains are not counted as lost), no Q_S,max, the IP's depth from the surface and
// the cone point; a settling that did not finish makes the run not_settled.
TEST(LiggghtsResults, WishedInPlaceCycleIsReadWithoutAnIp) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("burrow_lig_wip_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  nlohmann::json m = {{"format", "burrow liggghts deck"}, {"version", 1}, {"stage", "cycle"}, {"particles", 3344},
                      {"gravity", {{"g", 9.81}, {"N", 1.0}}}, {"bed", "burrow"}, {"dt", 4.5e-6},
                      {"cycle", {{"target_fraction", 0.8}, {"shaft_radius", 0.00625}, {"cone_radius", 0.006},
                                 {"soil_friction", 0.275}, {"staves", 6}, {"chunk_steps", 440},
                                 {"ip_install", "wished_in_place"}}}};
  std::ofstream(dir / "deck.json") << m.dump();
  auto stage = [](const char* name, const char* end, double t, double tip, double shaft) {
    return std::string("burrow: stage ") + name + " end " + end + " step 1 t " + std::to_string(t) +
           " u_S 0 u_T 0 F_S_r 1 F_Tcyl_r 1 Q_T 0.1 Q_S 0.1 tip_advance " + std::to_string(tip) + " shaft_advance " +
           std::to_string(shaft) + " W_tot 0.001 W_SE 0.001 W_TP 0 W_TO 0 W_TAE 0 W_SC 0 W_SR 0 W_TAC 0\n";
  };
  auto log = [&](const std::string& settling) {
    return "burrow: wished in place at step 0: surface 0.072 m, cone point 0.037 m\n"
           "burrow: wished in place: removed 191 of 3344 grains\n" + settling +
           "burrow: targets F_S_r_peak 1 F_S_r_target 0.8 Q_S_max 0\n" + stage("SE", "C1", 0.01, 0, 0) +
           stage("TPO", "C4", 0.02, 0.00036, 0) + "burrow: tip target F_Tcyl_r_target 0.12 Q_T_end 0.034 Q_S_max 0\n" +
           stage("TAE", "C5", 0.03, 0.00036, 0) + stage("SC", "C7", 0.04, 0.00036, 0) +
           stage("SR", "C8", 0.05, 0.00036, 0.00036) + stage("TAC", "C10", 0.06, 0.00036, 0.00036) +
           "burrow: cycle done at step 9\nLoop time of 1.5 on 2 procs for 36960 steps with 3153 atoms\n";
  };
  std::ofstream(dir / "log.liggghts") << log("burrow: wished in place settled after 14000 steps: E_kin ratio 1.3e-06\n");
  LiggghtsImport r = ImportLiggghtsRun(dir.string(), "");
  EXPECT_EQ(r.status, RunStatus::Ok) << r.message;
  EXPECT_EQ(r.summary["install"]["method"], "wished_in_place");
  EXPECT_EQ(r.summary["install"]["removed_grains"], 191);
  EXPECT_EQ(r.summary["install"]["settle_steps"], 14000);
  EXPECT_TRUE(r.summary["install"]["settled"].get<bool>());
  EXPECT_NEAR(r.summary["ip"]["depth"].get<double>(), 0.035, 1e-12);
  EXPECT_EQ(r.summary["ip"]["Q_S_max"], 0.0);
  EXPECT_NEAR(r.summary["depth_reached"].get<double>(), 0.035 + 0.00036, 1e-12);
  EXPECT_TRUE(r.ip_csv.empty());
  // 191 more grains missing are lost
  std::string lost = log("burrow: wished in place settled after 14000 steps: E_kin ratio 1.3e-06\n");
  lost.replace(lost.find("3153 atoms"), 4, "2962");
  std::ofstream(dir / "log.liggghts") << lost;
  EXPECT_EQ(ImportLiggghtsRun(dir.string(), "").status, RunStatus::ParticlesLost);
  std::ofstream(dir / "log.liggghts")
      << log("burrow: wished in place not settled: E_kin ratio 0.01 after 2000000 steps\n");
  r = ImportLiggghtsRun(dir.string(), "");
  EXPECT_EQ(r.status, RunStatus::NotSettled);
  EXPECT_FALSE(r.summary["install"]["settled"].get<bool>());
  fs::remove_all(dir);
}

}  // namespace
