// burrow dem: bad dem.* input gives one clear error line, exit 2 and no output folder; a tiny scene
// writes the summary JSON; a second run loads the cached bed; a corrupt cache file is ignored and
// the bed recomputed; --json - puts only JSON on stdout.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "burrow_process.h"
#include "golden.h"

namespace {

namespace fs = std::filesystem;
using burrow_test::Burrow;

fs::path TempDir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("burrow_dem_cli_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  return d;
}

int Lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

TEST(DemCli, BadDemInputIsOneErrorLineExit2AndNoFolder) {
  fs::path out = TempDir("bad");
  struct Case {
    std::string set, expect;
  };
  for (const Case& c : std::vector<Case>{
           {"dem.zone_radii=[0.6,0.5,1]", "dem.zone_radii = [0.6, 0.5, 1]: must be increasing"},
           {"dem.size_ratio=0.5", "dem.size_ratio = 0.5"},
           {"dem.stiffness_scale=1e-6", "dem.stiffness_scale = 1e-06"},
           {"dem.rotaton=free", "did you mean \"dem.rotation\""},
           {"dem.settle_friction=0.5", "must be <= soil.friction"}}) {
    auto r = Burrow("dem scenes/dem_bed.toml --set " + c.set + " --out " + out.string() + " --no-cache");
    EXPECT_EQ(r.status, 2) << c.set << ": " << r.err;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
    EXPECT_FALSE(fs::exists(out)) << c.set;
  }
  auto r = Burrow("dem scenes/dem_bed.toml --out " + out.string() + " --resume --no-cache");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("dem --resume: no checkpoint " + (out / "checkpoint_cycle.bed").string() + " or " +
                       (out / "checkpoint.bed").string() + " to continue"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(DemCli, ElementTestsWriteTheirSummaryAndRefuseBadInput) {
  fs::path out = TempDir("soil");
  // bad input: one line naming the key, exit 2, no folder
  auto bad = Burrow("dem scenes/dem_soil.toml --stage triaxial --set soil_test.zone=9 --out " + out.string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(Lines(bad.err), 1) << bad.err;
  EXPECT_NE(bad.err.find("soil_test.zone = 9"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(out));
  // a tiny oedometer end to end
  auto r = Burrow("dem scenes/dem_soil.toml --stage oedometer --threads 1 --no-plots --set soil_test.particles=300 "
                  "--set soil_test.pressure=5e3 --set soil_test.oedometer_stress=50e3 --set soil_test.inertial_number=1e-2 "
                  "--out " + out.string() + " --json -");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["stage"], "oedometer");
  EXPECT_EQ(j["status"], "ok");
  EXPECT_GT(j["oedometer"]["K0"].get<double>(), 0.1);
  EXPECT_LT(j["oedometer"]["K0"].get<double>(), 1.0);
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "oedometer.csv"));
  EXPECT_TRUE(fs::exists(out / "scene.toml"));
  fs::remove_all(out);
}

TEST(DemCli, TinySceneWritesJsonAndUsesTheCache) {
  fs::path dir = TempDir("tiny");
  fs::create_directories(dir);
  const fs::path scene = dir / "tiny.toml", cache = dir / "cache", out = dir / "out";
  std::ofstream(scene) << "[dem]\nzone_radii = [0.5, 1.0]\nzone_scales = [20, 30]\nchamber_scale = 0.05\n"
                          "stiffness_scale = 1e-3\nsize_ratio = 1.2\ninsertion_fraction = 0.3\n";
  const std::string base = "dem " + scene.string() + " --cache-dir " + cache.string() + " --threads 1 --no-plots";
  auto r = Burrow(base + " --out " + out.string() + " --json " + (dir / "s.json").string());
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(std::ifstream(dir / "s.json"));
  EXPECT_EQ(j["engine"], "dem");
  EXPECT_DOUBLE_EQ(j["gravity"]["g"].get<double>(), 9.81);
  EXPECT_EQ(j["bed"]["source"], "settled");
  double n = j["bed"]["porosity"];
  EXPECT_GT(n, 0.3);
  EXPECT_LT(n, 0.5);
  EXPECT_GT(j["bed"]["coordination"].get<double>(), 3.0);
  EXPECT_GT(j["bed"]["K0"].get<double>(), 0.2);
  EXPECT_EQ(j["bed"]["profile"].size(), 10u);
  for (const char* f : {"bed_report.json", "stress_profile.csv", "scene.toml", "vtk/bed_final.vtk"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_FALSE(fs::exists(out / "checkpoint.bed"));  // removed once the bed is settled
  const std::string key = j["bed"]["key"];
  EXPECT_TRUE(fs::exists(cache / (key + ".bed")));
  EXPECT_NE(r.out.find("porosity (core)"), std::string::npos);

  // second run: loaded from the cache, same bed; --json - is JSON only on stdout
  auto r2 = Burrow(base + " --out " + (dir / "out2").string() + " --json -");
  ASSERT_EQ(r2.status, 0) << r2.err;
  EXPECT_NE(r2.err.find("loaded from the cache"), std::string::npos) << r2.err;
  auto j2 = nlohmann::json::parse(r2.out);
  EXPECT_EQ(j2["bed"]["source"], "cache");
  EXPECT_EQ(j2["bed"]["porosity"], j["bed"]["porosity"]);
  EXPECT_EQ(j2["bed"]["K0"], j["bed"]["K0"]);

  // a probe-stage velocity does not change the bed's key; gravity does
  auto r3 = Burrow(base + " --set cycle.peak_velocity=0.05 --out " + (dir / "out3").string() + " --json -");
  ASSERT_EQ(r3.status, 0) << r3.err;
  EXPECT_EQ(nlohmann::json::parse(r3.out)["bed"]["source"], "cache");

  // corrupt cache file: ignored with a message, recomputed, rewritten
  {
    std::fstream f(cache / (key + ".bed"), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(200);
    f.put('\x5a');
  }
  auto r4 = Burrow(base + " --out " + (dir / "out4").string() + " --json -");
  ASSERT_EQ(r4.status, 0) << r4.err;
  EXPECT_NE(r4.err.find("ignored (checksum mismatch"), std::string::npos) << r4.err;
  auto j4 = nlohmann::json::parse(r4.out);
  EXPECT_EQ(j4["bed"]["source"], "settled");
  EXPECT_EQ(j4["bed"]["porosity"], j["bed"]["porosity"]);  // deterministic: the same bed again
  fs::remove_all(dir);
}

// dem.prepare_gravity: one assembly prepared under 1 g and taken to equilibrium under 5 g and 1/6 g
// (and, dem.prepare_stiffness_scale, with stiffer grains at 1 g).
// The prepared bed is cached once (under the key of a 1 g bed) and shared; each gravity's bed is
// cached under its own key; the vertical stress follows the gravity; the equilibration is reported.
TEST(DemCli, OneAssemblyTakenToEquilibriumUnderEachGravity) {
  fs::path dir = TempDir("assembly");
  fs::create_directories(dir);
  const fs::path scene = dir / "tiny.toml", cache = dir / "cache";
  std::ofstream(scene) << "[dem]\nzone_radii = [0.5, 1.0]\nzone_scales = [20, 30]\nchamber_scale = 0.05\n"
                          "stiffness_scale = 1e-2\nsize_ratio = 1.2\ninsertion_fraction = 0.3\nprepare_gravity = 1\n";
  const std::string base = "dem " + scene.string() + " --cache-dir " + cache.string() + " --threads 1 --no-plots --json -";
  auto one = Burrow(base + " --out " + (dir / "n1").string());
  ASSERT_EQ(one.status, 0) << one.err;
  auto j1 = nlohmann::json::parse(one.out);
  EXPECT_TRUE(j1["bed"]["equilibration"].is_null());  // prepared under its own gravity
  const std::string key1 = j1["bed"]["key"];

  auto five = Burrow(base + " --set gravity.N=5 --out " + (dir / "n5").string());
  ASSERT_EQ(five.status, 0) << five.err;
  EXPECT_NE(five.err.find("bed loaded from the cache"), std::string::npos) << five.err;  // the 1 g assembly
  auto j5 = nlohmann::json::parse(five.out);
  EXPECT_NE(j5["bed"]["key"], key1);
  const auto& e5 = j5["bed"]["equilibration"];
  ASSERT_TRUE(e5.is_object()) << j5["bed"].dump();
  EXPECT_EQ(e5["prepared_key"], key1);
  EXPECT_EQ(e5["settled"], true);
  EXPECT_GT(e5["steps"].get<int>(), 0);
  EXPECT_LT(e5["unbalanced_force"].get<double>(), 1e-2);  // at rest and in balance, not at a turning point
  EXPECT_EQ(j5["bed"]["particles"], j1["bed"]["particles"]);  // the same assembly
  // in static equilibrium the force across every level's plane is the weight above it (the deepest
  // plane, below most grain centres, excepted); at a turning point of the elastic oscillation a
  // changed gravity sets off, it is not
  auto in_balance = [](const nlohmann::json& bed) {
    const auto& p = bed["profile"];
    for (size_t k = 1; k < p.size(); ++k)
      EXPECT_NEAR(p[k]["sigma_v_plane"].get<double>() / p[k]["sigma_v_weight"].get<double>(), 1.0, 0.03)
          << "level " << k << " at z " << p[k]["z"];
  };
  in_balance(j1["bed"]);
  in_balance(j5["bed"]);
  const double s1 = j1["bed"]["profile"][1]["sigma_v_plane"], s5 = j5["bed"]["profile"][1]["sigma_v_plane"];
  EXPECT_NEAR(s5 / s1, 5.0, 0.25);
  EXPECT_LT(std::abs(j5["bed"]["porosity"].get<double>() - j1["bed"]["porosity"].get<double>()), 0.02);

  auto again = Burrow(base + " --set gravity.N=5 --out " + (dir / "n5b").string());
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.err.find("bed equilibrated under g = 49.05 m/s2 loaded from the cache"), std::string::npos) << again.err;
  auto j5b = nlohmann::json::parse(again.out);
  EXPECT_EQ(j5b["bed"]["porosity"], j5["bed"]["porosity"]);
  EXPECT_EQ(j5b["bed"]["equilibration"]["steps"], e5["steps"]);

  auto moon = Burrow(base + " --set gravity.N=1/6 --out " + (dir / "n1_6").string());
  ASSERT_EQ(moon.status, 0) << moon.err;
  auto jm = nlohmann::json::parse(moon.out);
  EXPECT_EQ(jm["bed"]["equilibration"]["prepared_key"], key1);
  in_balance(jm["bed"]);
  const double sm = jm["bed"]["profile"][1]["sigma_v_plane"];
  EXPECT_NEAR(sm / s1, 1.0 / 6.0, 0.01);

  // dem.prepare_stiffness_scale: the same 1 g assembly, prepared with G x 0.01, taken to equilibrium
  // with G x 0.025 (2.5x the contact forces at the prepared overlaps: the bed must expand to balance)
  auto stiff = Burrow(base + " --set dem.stiffness_scale=0.025 --set dem.prepare_stiffness_scale=0.01 --out " +
                      (dir / "g25").string());
  ASSERT_EQ(stiff.status, 0) << stiff.err;
  EXPECT_NE(stiff.err.find("bed loaded from the cache"), std::string::npos) << stiff.err;
  EXPECT_NE(stiff.err.find("with G x 0.01 to equilibrium under g = 9.81 m/s2 with G x 0.025"), std::string::npos)
      << stiff.err;
  auto js = nlohmann::json::parse(stiff.out);
  const auto& es = js["bed"]["equilibration"];
  ASSERT_TRUE(es.is_object()) << js["bed"].dump();
  EXPECT_EQ(es["prepared_key"], key1);
  EXPECT_EQ(es["prepare_stiffness_scale"], 0.01);
  EXPECT_EQ(es["settled"], true);
  EXPECT_GT(es["steps"].get<int>(), 0);
  EXPECT_NE(js["bed"]["key"], key1);
  EXPECT_NE(js["bed"]["key"], j5["bed"]["key"]);
  in_balance(js["bed"]);
  EXPECT_NEAR(js["bed"]["profile"][1]["sigma_v_plane"].get<double>() / s1, 1.0, 0.05);
  EXPECT_LT(std::abs(js["bed"]["porosity"].get<double>() - j1["bed"]["porosity"].get<double>()), 0.02);
  // the bed prepared with G x 0.025 itself is another bed (another key)
  auto direct = Burrow(base + " --set dem.stiffness_scale=0.025 --stage bed --out " + (dir / "g25d").string());
  ASSERT_EQ(direct.status, 0) << direct.err;
  EXPECT_NE(nlohmann::json::parse(direct.out)["bed"]["key"], js["bed"]["key"]);
  fs::remove_all(dir);
}

}  // namespace

// a tiny bed (~240 grains of ~4 mm in a 35 mm chamber) and a 6 mm probe: seconds per stage
const char* const kTinyProbeScene =
    "[dem]\nzone_radii = [0.5, 1.0]\nzone_scales = [20, 30]\nchamber_scale = 0.05\n"
    "stiffness_scale = 1e-2\nsize_ratio = 1.2\ninsertion_fraction = 0.3\n"
    "[probe]\ncone_diameter = 0.006\nshaft_diameter = 0.0065\nshaft_length = 0.005\n"
    "neck_length = 0.001\ntip_length = 0.005\n[ip]\ndepth = 0.018\nvelocity = 0.4\n";

// the cone's oscillation scaled to the 6 mm cone (as scenes/liggghts_cycle.toml: periods of 8 ms)
const std::string kTinyOscillation =
    " --set cycle.oscillation_velocity=0.05 --set cycle.oscillation_left=0.002"
    " --set cycle.oscillation_right=0.004 --set cycle.oscillation_back=0.002";

// the initial-penetration stage: the probe pushed into the tiny bed writes Q_T and Q_S against depth
TEST(DemCli, IpStageWritesForcesAgainstDepth) {
  fs::path dir = TempDir("tiny_ip");
  fs::create_directories(dir);
  const fs::path scene = dir / "tiny.toml", cache = dir / "cache", out = dir / "out";
  std::ofstream(scene) << kTinyProbeScene;
  const std::string base = "dem " + scene.string() + " --cache-dir " + cache.string() + " --threads 1 --no-plots";
  auto r = Burrow(base + " --stage ip --out " + out.string() + " --json -");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("ip")) << r.out;
  EXPECT_NEAR(j["ip"]["depth"].get<double>(), 0.018, 1e-4);
  EXPECT_GE(j["ip"]["Q_T_end"].get<double>(), 0.0);
  EXPECT_GE(j["ip"]["Q_S_max"].get<double>(), 0.0);
  EXPECT_TRUE(std::isfinite(j["ip"]["work"].get<double>()));
  EXPECT_EQ(j["solver"]["stages_run"].size(), 2u);
  ASSERT_TRUE(fs::exists(out / "ip.csv"));
  std::ifstream csv(out / "ip.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "depth_m,Q_T_N,Q_S_N,contacts");
  int rows = 0;
  double max_QT = 0.0;
  for (std::string line; std::getline(csv, line); ++rows) {
    double depth, QT, QS;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf", &depth, &QT, &QS), 3) << line;
    max_QT = std::max(max_QT, QT);
  }
  EXPECT_GT(rows, 100);
  EXPECT_GT(max_QT, 0.0);  // the cone met the grains

  // an ip.depth the bed cannot hold: one error naming the key, exit 2, no output folder
  const fs::path out2 = dir / "out_deep";
  auto bad = Burrow(base + " --stage ip --set ip.depth=0.05 --out " + out2.string());
  EXPECT_EQ(bad.status, 2) << bad.err;
  EXPECT_NE(bad.err.find("ip.depth = 0.05"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(out2));
}

// the cycle stage: the probe wished in place in the tiny bed runs the six stages and answers with
// the ROM's summary (stages, criteria, targets, works) and time series
TEST(DemCli, CycleStageWritesTheStageTableAndSummary) {
  fs::path dir = TempDir("tiny_cycle");
  fs::create_directories(dir);
  const fs::path scene = dir / "tiny.toml", cache = dir / "cache", out = dir / "out";
  std::ofstream(scene) << kTinyProbeScene;
  // the peak test to ER_S 0.25 without the steadiness test: grains 2/3 of the shaft's diameter leave
  // its force at noise level (flat) until ER_S 0.1, which that test would take for the peak
  const std::string sets = " --set ip.install=wished_in_place --set cycle.advance_max=0.3" + kTinyOscillation +
                           " --set dem.peak_expansion=0.25 --set dem.peak_steady_rise=0";
  auto r = Burrow("dem " + scene.string() + " --cache-dir " + cache.string() + " --threads 1 --no-plots --stage cycle" +
                  sets + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  burrow_test::ExpectGolden(j, "dem_tiny_cycle.json");
  EXPECT_EQ(j["engine"], "dem");
  EXPECT_EQ(j["install"]["method"], "wished_in_place");
  EXPECT_GT(j["install"]["removed_grains"].get<int>(), 0);
  const double peak = j["peak_test"]["F_S_r_peak"];
  EXPECT_GT(peak, 0.0);
  EXPECT_NEAR(j["F_S_r_target"].get<double>(), 0.8 * peak, 1e-12 * peak);
  const auto& stages = j["stages"];
  ASSERT_GE(stages.size(), 1u) << j.dump(1);
  const std::vector<std::string> names = {"SE", "TPO", "TAE", "SC", "SR", "TAC"};
  double work = 0.0;
  for (size_t k = 0; k < stages.size(); ++k) {
    EXPECT_EQ(stages[k]["name"], names[k]);
    const std::string end = stages[k]["end"];
    EXPECT_FALSE(end.empty());
    work += stages[k]["work"].get<double>();
  }
  if (j["status"] == "ok") {
    ASSERT_EQ(stages.size(), 6u);
    EXPECT_TRUE(stages[0]["end"] == "C1" || stages[0]["end"] == "C2");
    EXPECT_TRUE(stages[1]["end"] == "C2" || stages[1]["end"] == "C3" || stages[1]["end"] == "C4");
    EXPECT_EQ(stages[3]["end"], "C7");
    EXPECT_EQ(stages[4]["end"], "C8");
    EXPECT_EQ(stages[5]["end"], "C10");
    EXPECT_EQ(j["cycles_completed"], 1);
  }
  EXPECT_NEAR(work, j["work"]["W_tot"].get<double>(), 1e-9 * std::max(1.0, work)) << j["work"].dump();
  EXPECT_NE(r.out.find("F_S,r[N]"), std::string::npos) << r.out;  // the stage table
  std::ifstream ts(out / "timeseries.csv");
  std::string header, row;
  std::getline(ts, header);
  EXPECT_EQ(header, "t_s,cycle,stage,ER_S,ER_T,v_S_m_s,v_T_m_s,z_tip_m,z_shaft_m,F_S_r_N,F_Tcyl_r_N,Q_T_N,Q_S_N,F_x_N,W_tot_J");
  int rows = 0;
  for (; std::getline(ts, row); ++rows) EXPECT_EQ(row.find("nan"), std::string::npos) << row;
  EXPECT_GT(rows, 10);
  EXPECT_TRUE(fs::exists(out / "peak_test.csv"));
  EXPECT_EQ(j["install"]["source"], "settled");

  // again: the installed state comes from the cache and the cycle is the same, bit for bit
  const fs::path out2 = dir / "out2";
  auto r2 = Burrow("dem " + scene.string() + " --cache-dir " + cache.string() +
                   " --threads 1 --no-plots --stage cycle" + sets + " --out " +
                   out2.string());
  ASSERT_EQ(r2.status, 0) << r2.err;
  EXPECT_NE(r2.err.find("installed state loaded from the cache"), std::string::npos) << r2.err;
  auto j2 = nlohmann::json::parse(std::ifstream(out2 / "summary.json"));
  EXPECT_EQ(j2["install"]["source"].get<std::string>().rfind("cache ", 0), 0u) << j2["install"].dump();
  EXPECT_EQ(j2["install"]["removed_grains"], j["install"]["removed_grains"]);
  EXPECT_EQ(j2["stages"], j["stages"]);
  EXPECT_EQ(j2["work"], j["work"]);

  // --stage se: the shaft expansion at depth only (peak test, then SE), the same SE as the cycle's
  const fs::path out3 = dir / "out3";
  auto r3 = Burrow("dem " + scene.string() + " --cache-dir " + cache.string() +
                   " --threads 1 --no-plots --stage se" + sets + " --out " +
                   out3.string());
  ASSERT_EQ(r3.status, 0) << r3.err;
  auto j3 = nlohmann::json::parse(std::ifstream(out3 / "summary.json"));
  ASSERT_EQ(j3["stages"].size(), 1u) << j3.dump(1);
  EXPECT_EQ(j3["stages"][0], j["stages"][0]);
  EXPECT_EQ(j3["cycles_completed"], 0);
  EXPECT_EQ(j3["status"], "ok");
}
