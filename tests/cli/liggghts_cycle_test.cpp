// The burrowing cycle's round trip to LIGGGHTS (docs/liggghts.md, "The cycle"): burrow's DEM settles
// the tiny bed of scenes/liggghts_cycle.toml, pushes the probe in and runs one cycle; the same
// settled bed is exported as a cycle deck, run with mpirun -np 2, imported, and the two summaries
// compared: every stage reached on a criterion, positive works where the probe loads the soil and
// next to none where it unloads it, the deck's targets equal to
// cycle_rules.h's for the deck's measured inputs, and the targets and works of the order of burrow's.
// burrow's IP and cycle run beside LIGGGHTS. Minutes on a loaded 2-core machine (docs/liggghts.md);
// left out of the sanitizer stage (label asan_slow).
// Skipped, with a message, only when liggghts or mpirun is absent.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>

#include "burrow_process.h"
#include "liggghts_run.h"

namespace {

namespace fs = std::filesystem;
using burrow_test::Burrow;

const char* const names[] = {"SE", "TPO", "TAE", "SC", "SR", "TAC"};

std::set<std::string> Keys(const nlohmann::json& j) {
  std::set<std::string> k;
  for (const auto& [key, v] : j.items()) k.insert(key);
  return k;
}

// Both engines on one settled bed of scenes/liggghts_cycle.toml with `sets` (--set KEY=VALUE ...):
// burrow's cycle in a thread of its own while LIGGGHTS runs the exported deck; both summaries read
struct BothEngines {
  std::filesystem::path dir, deck;
  nlohmann::json burrow, liggghts;
};

void RunBothEngines(const std::string& name, const std::string& sets, BothEngines& r) {
  r.dir = burrow_test::LiggghtsTempDir(name);
  fs::create_directories(r.dir);
  const fs::path cache = r.dir / "cache", own = r.dir / "burrow";
  r.deck = r.dir / "deck";
  // burrow's settled bed (cached in the test's folder)
  const fs::path own_bed = r.dir / "burrow_bed";
  auto b = Burrow("dem scenes/liggghts_cycle.toml --stage bed --threads 1 --no-plots --cache-dir " + cache.string() +
                  " --out " + own_bed.string() + " --json " + (own_bed / "summary.json").string());
  ASSERT_EQ(b.status, 0) << b.err;
  const std::string bed = nlohmann::json::parse(std::ifstream(own_bed / "summary.json"))["bed"]["cache_file"];
  fs::create_directories(own);
  int own_status = -1;
  std::thread own_cycle([&] {
    const std::string cmd = std::string("cd ") + BURROW_SOURCE_DIR + " && " + BURROW_CLI +
                            " dem scenes/liggghts_cycle.toml --stage cycle " + sets + " --threads 1 --no-plots --cache-dir " +
                            cache.string() + " --out " + own.string() + " --json " + (own / "summary.json").string() +
                            " > " + (own / "stdout.txt").string() + " 2> " + (own / "stderr.txt").string();
    const int raw = std::system(cmd.c_str());
    own_status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  });
  auto e = Burrow("export liggghts scenes/liggghts_cycle.toml --stage cycle " + sets + " --bed " + bed + " --out " +
                  r.deck.string());
  const int lig = e.status == 0 ? burrow_test::RunLiggghts(r.deck) : -1;
  own_cycle.join();
  ASSERT_EQ(e.status, 0) << e.err;
  ASSERT_EQ(lig, 0) << "see " << (r.deck / "mpirun.out") << " and log.liggghts";
  ASSERT_EQ(own_status, 0) << "see " << (own / "stderr.txt");
  r.burrow = nlohmann::json::parse(std::ifstream(own / "summary.json"));
  ASSERT_EQ(r.burrow["status"], "ok") << r.burrow.dump(1);
  auto i = Burrow("import liggghts " + r.deck.string() + " --json " + (r.deck / "summary.json").string());
  r.liggghts = nlohmann::json::parse(std::ifstream(r.deck / "summary.json"));
  ASSERT_EQ(i.status, 0) << i.err << "\n" << r.liggghts.dump(1);
  EXPECT_EQ(r.liggghts["engine"], "liggghts");
  EXPECT_EQ(r.liggghts["status"], "ok");
  EXPECT_EQ(r.liggghts["solver"]["ranks"], 2);
  EXPECT_EQ(r.liggghts["cycles_completed"], 1);
}

// every stage, in order, ended on one of the study's criteria with a positive work; the stage
// records have burrow's keys
void ExpectSixStagesOnCriteria(const nlohmann::json& lj, const nlohmann::json& bj) {
  ASSERT_EQ(lj["stages"].size(), 6u) << lj["stages"].dump(1);
  ASSERT_EQ(bj["stages"].size(), 6u);
  for (int k = 0; k < 6; ++k) {
    const auto& s = lj["stages"][k];
    EXPECT_EQ(s["name"], names[k]);
    const std::string end = s["end"];
    EXPECT_EQ(end[0], 'C') << names[k] << " ended " << end;
    // SE, TPO and TAE push into the soil: positive work; SC, SR and TAC not negative (in SC and SR
    // the tip anchor's servo may still hold its target)
    if (k <= 2) EXPECT_GT(s["work"].get<double>(), 0.0) << names[k];
    else EXPECT_GE(s["work"].get<double>(), 0.0) << names[k];
    EXPECT_GT(s["t_end"].get<double>(), s["t_start"].get<double>()) << names[k];
    EXPECT_EQ(Keys(s), Keys(bj["stages"][k]));
  }
  EXPECT_EQ(Keys(lj["work"]), Keys(bj["work"]));
}

// The engines' forces and work on one bed: printed, and within the round trip's bands. The engines
// share the grains but not the anchors (six rigid staves with gaps against burrow's exact expanding
// cylinder), the force control (a sampled servo against burrow's wall dynamics), the peak test (in
// place and back against a copy of the state), and LIGGGHTS restarts the probe contacts' tangential
// history when the staves replace the solid anchors. The IP alone differed by 5-10 % in the work and
// up to 25 % in half-depth means of Q_T (docs/liggghts.md, the IP round trip), and the anchors'
// forces come from a few grains each: the band is a factor 2 on the forces that set the cycle
// (F_S,r,peak, and through it F_S,r,target) and on the total work. A factor-2 error in a stiffness,
// friction or radius (a diameter read as a radius) falls outside it. F_Tcyl,r,target within a
// factor 3: it carries Q_T's mean over TPO (PeriodMean), where on the round trip's packing
// LIGGGHTS' tip meets 0.31 N on average against burrow's 0.86 N (measured 2026-12-18: target ratio
// 0.49; on packings 2 and 3 the ratios are 0.79 and 0.86; docs/liggghts.md, "The cycle's round
// trip"). A TPO that ended on C3 in both engines would hide this: there Q_T = mu_p F_S,r by
// construction, and the targets follow the shaft forces.
void ExpectWithinTheBands(const nlohmann::json& lj, const nlohmann::json& bj) {
  auto ratio = [&](const char* key) { return lj[key].get<double>() / bj[key].get<double>(); };
  for (const char* k : {"F_S_r_peak", "F_S_r_target", "F_Tcyl_r_target"})
    std::printf("  %-16s [N]  %.4g | %.4g | %.3f\n", k, bj[k].get<double>(), lj[k].get<double>(), ratio(k));
  const double Wb = bj["work"]["W_tot"], Wl = lj["work"]["W_tot"];
  std::printf("  W_tot            [J]  %.4g | %.4g | %.3f\n", Wb, Wl, Wl / Wb);
  for (const char* k : {"F_S_r_peak", "F_S_r_target"}) {
    EXPECT_GT(ratio(k), 0.5) << k;
    EXPECT_LT(ratio(k), 2.0) << k;
  }
  EXPECT_GT(ratio("F_Tcyl_r_target"), 1.0 / 3.0);
  EXPECT_LT(ratio("F_Tcyl_r_target"), 3.0);
  EXPECT_GT(Wl / Wb, 0.5);
  EXPECT_LT(Wl / Wb, 2.0);
}

TEST(LiggghtsCycleRoundTrip, EveryStageReachedWithTargetsOfBurrowsOrder) {
  if (!burrow_test::LiggghtsAvailable())
    GTEST_SKIP() << "liggghts or mpirun not found (Debian packages liggghts, openmpi-bin; scripts/install-deps.sh)";
  setenv("OMP_WAIT_POLICY", "passive", 1);
  BothEngines both;
  ASSERT_NO_FATAL_FAILURE(RunBothEngines("cycle", "", both));
  const fs::path dir = both.dir;
  const nlohmann::json &bj = both.burrow, &lj = both.liggghts;
  EXPECT_EQ(lj["solver"]["particles"], bj["bed"]["particles"]);  // no grain lost

  ExpectSixStagesOnCriteria(lj, bj);
  // the contracting walls leave the grains within a few steps: W_SC and W_TAC below 1 % of the
  // cycle's work in both engines (LIGGGHTS' chunk means are exactly 0 once the grains are off the staves)
  for (const auto* j : {&lj, &bj})
    for (const char* w : {"W_SC", "W_TAC"}) {
      EXPECT_GE((*j)["work"][w].get<double>(), 0.0) << w;
      EXPECT_LT((*j)["work"][w].get<double>(), 0.01 * (*j)["work"]["W_tot"].get<double>()) << w;
    }
  // the shaft follows the tip (C8) and both anchors close (C7, C10)
  EXPECT_EQ(lj["stages"][3]["end"], "C7");
  EXPECT_EQ(lj["stages"][4]["end"], "C8");
  EXPECT_EQ(lj["stages"][5]["end"], "C10");
  EXPECT_NEAR(lj["stages"][5]["shaft_advance"].get<double>(), lj["stages"][5]["tip_advance"].get<double>(),
              1e-9 * 0.012);
  EXPECT_GT(lj["stages"][5]["tip_advance"].get<double>(), 1e-3 * 0.012);  // the tip advanced

  // the deck's targets are cycle_rules.h's (ShaftAnchorTarget, TipAnchorTarget) for its measured inputs
  EXPECT_NEAR(lj["cycle_deck"]["F_S_r_target"].get<double>(), lj["F_S_r_target"].get<double>(),
              1e-9 * lj["F_S_r_target"].get<double>());
  EXPECT_NEAR(lj["cycle_deck"]["F_Tcyl_r_target"].get<double>(), lj["F_Tcyl_r_target"].get<double>(),
              1e-9 * lj["F_Tcyl_r_target"].get<double>());

  // against burrow's DEM on the same bed (ExpectWithinTheBands says why the bands are what they are)
  std::printf("cycle on %s grains:        burrow | LIGGGHTS | ratio\n", bj["bed"]["particles"].dump().c_str());
  ExpectWithinTheBands(lj, bj);
  for (int k = 0; k < 6; ++k)
    std::printf("  %-4s end %-4s | %-4s   work %.3g | %.3g J\n", names[k],
                bj["stages"][k]["end"].get<std::string>().c_str(), lj["stages"][k]["end"].get<std::string>().c_str(),
                bj["stages"][k]["work"].get<double>(), lj["stages"][k]["work"].get<double>());
  std::printf("  LIGGGHTS loop time %.1f s on 2 ranks, %lld steps\n", lj["solver"]["wall_time_s"].get<double>(),
              static_cast<long long>(lj["solver"]["steps"].get<double>()));
  fs::remove_all(dir);
}

// The DEM reference's installation and oscillation on the same bed: the probe wished in place (each
// engine deletes the grains that overlap it and settles the bed around it) and the cone tilting about
// its base at 0.5 m/s, TPO ending after 0.288 mm (cycle.advance_max 0.024): in the deck after three
// 1.99 ms chunks (the last lands on the limit), where the schedule puts the point 0.98 mm off the
// axis (a turn of 5.4 degrees; C3 needs a completed 8 ms period). Both engines
// delete the same grains (the same test: a grain's distance to a part's solid below its radius); the
// cone's mesh in LIGGGHTS ends where the oscillation's schedule puts its point after TPO's duration,
// turned about its base as the probe went down (rotate/variable superposed on the linear move); every
// stage ends on the same criterion as burrow's; the targets and the work within the bands of the
// round trip above (the beds, settled by each engine around the probe, are no longer the same).
TEST(LiggghtsCycleRoundTrip, WishedInPlaceWithTheTiltingCone) {
  if (!burrow_test::LiggghtsAvailable())
    GTEST_SKIP() << "liggghts or mpirun not found (Debian packages liggghts, openmpi-bin; scripts/install-deps.sh)";
  setenv("OMP_WAIT_POLICY", "passive", 1);
  const double v = 0.5;  // [m/s] cycle.oscillation_velocity
  BothEngines both;
  ASSERT_NO_FATAL_FAILURE(RunBothEngines(
      "cycle_wip", "--set ip.install=wished_in_place --set probe.cone_motion=tilt --set cycle.oscillation_velocity=0.5 "
                   "--set cycle.advance_max=0.024",
      both));
  const nlohmann::json &bj = both.burrow, &lj = both.liggghts;
  ASSERT_TRUE(lj.contains("install")) << lj.dump(1);
  EXPECT_EQ(lj["install"]["method"], "wished_in_place");
  EXPECT_GT(lj["install"]["removed_grains"].get<int>(), 0);
  EXPECT_EQ(lj["install"]["removed_grains"], bj["install"]["removed_grains"]);
  EXPECT_TRUE(lj["install"]["settled"].get<bool>());
  // no grain lost: the bed's grains less the deleted ones
  EXPECT_EQ(lj["solver"]["particles"].get<int>() + lj["install"]["removed_grains"].get<int>(),
            bj["bed"]["particles"].get<int>());
  ExpectSixStagesOnCriteria(lj, bj);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(lj["stages"][k]["end"], bj["stages"][k]["end"]) << k;

  // the cone's point: the schedule's offset after TPO's duration (2 ms left, 4 ms right, 2 ms back at
  // v), h_cone below the turned base; to within the step at which each switch of the velocity falls
  const nlohmann::json& tpo = lj["stages"][1];
  const double T = tpo["t_end"].get<double>() - tpo["t_start"].get<double>(), P = 0.008;
  const double tau = T - P * std::floor(T / P);
  const double x = tau < 0.002 ? -v * tau : tau < 0.006 ? v * (tau - 0.004) : v * (0.002 - (tau - 0.006));
  std::array<double, 3> point{0.0, 0.0, 1e9};
  int files = 0;
  for (const auto& f : fs::directory_iterator(both.deck))
    if (f.path().filename().string().rfind("cone_end", 0) == 0) {
      ++files;
      std::ifstream in(f.path());
      for (std::string w; in >> w;)
        if (w == "vertex") {
          std::array<double, 3> p;
          in >> p[0] >> p[1] >> p[2];
          if (p[2] < point[2]) point = p;
        }
    }
  ASSERT_EQ(files, 1) << "the deck writes the cone's mesh once, at the cycle's end";
  const double dt = nlohmann::json::parse(std::ifstream(both.deck / "deck.json"))["dt"];
  const double h = 0.006 / std::tan(30.0 * M_PI / 180.0);  // the 60-degree cone of radius 6 mm
  std::printf("cone point after TPO (%.4g s): x %.4g m in LIGGGHTS' mesh, %.4g m by the schedule\n", T, point[0], x);
  EXPECT_GT(std::abs(x), 0.9e-3);  // the cone is turned
  EXPECT_NEAR(point[0], x, 4.0 * v * dt);
  const double surface = lj["ip"]["surface_height"], tip = tpo["tip_advance"];
  const double tilt = std::asin(x / h);
  EXPECT_NEAR(point[2], surface - 0.035 - tip + h * (1.0 - std::cos(tilt)), 4.0 * v * dt);
  // the round trip's bands on the same bed, here on each engine's own settled bed around the probe
  ExpectWithinTheBands(lj, bj);
  fs::remove_all(both.dir);
}

}  // namespace
