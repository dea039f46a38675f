// burrow export liggghts / import liggghts (docs/liggghts.md): bad input is one line, exit 2, no
// output; the paper scene's deck holds the full-size bed, the meshes, README and job, and its cycle
// deck the cycle's cost estimate; a deck
// that inserts and settles its own bed, run with mpirun -np 2 for a bounded number of steps, is
// imported with status not_settled (exit 3) and every grain inserted. The round trip against burrow's
// DEM is liggghts_round_trip_test.cpp. The LIGGGHTS run is skipped (with a message) only when
// liggghts or mpirun is absent.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <vector>

#include "burrow_process.h"
#include "liggghts_run.h"

namespace {

namespace fs = std::filesystem;
using burrow_test::Burrow;
using burrow_test::LiggghtsTempDir;

int Lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

std::string Text(const fs::path& p) {
  std::stringstream s;
  s << std::ifstream(p).rdbuf();
  return s.str();
}

TEST(LiggghtsCli, BadInputIsOneLineExit2AndNoOutput) {
  fs::path dir = LiggghtsTempDir("bad");
  fs::create_directories(dir);
  const fs::path out = dir / "deck";
  struct Case {
    std::string args, expect;
  };
  const std::string missing = (dir / "missing.bed").string();
  for (const Case& c : std::vector<Case>{
           {"--set ip.depth=0.08", "ip.depth = 0.08 m: the DEM bed is"},
           {"--mesh-segments 4", "--mesh-segments = 4: must be in [8, 1024]"},
           {"--output-every -3", "--output-every = -3 steps: must be >= 0"},
           {"--bed " + missing, "--bed " + missing + ": "},
           {"--set dem.zone_scales=[15]", "dem.zone_scales"}}) {
    auto r = Burrow("export liggghts scenes/liggghts_ip.toml --out " + out.string() + " " + c.args);
    EXPECT_EQ(r.status, 2) << c.args << ": " << r.err;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  // a folder that is not a deck; a deck without a run
  auto r = Burrow("import liggghts " + dir.string() + " --json " + (dir / "s.json").string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("no deck.json"), std::string::npos) << r.err;
  ASSERT_EQ(Burrow("export liggghts scenes/liggghts_ip.toml --out " + out.string()).status, 0);
  r = Burrow("import liggghts " + out.string() + " --json " + (dir / "s.json").string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("no LIGGGHTS log"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "s.json"));
  fs::remove_all(dir);
}

// The cycle deck's input: a cycle it cannot run, a bad oscillation, bad staves or output interval:
// one line naming the key, the value and what is allowed; exit 2; no folder.
TEST(LiggghtsCli, CycleDeckBadInputIsOneLineExit2AndNoOutput) {
  fs::path dir = LiggghtsTempDir("cycle_bad");
  fs::create_directories(dir);
  const fs::path out = dir / "deck";
  struct Case {
    std::string args, expect;
  };
  for (const Case& c : std::vector<Case>{
           {"--set probe.cone_motion=wobble", "probe.cone_motion = \"wobble\" (--set): must be one of translate, tilt"},
           {"--set cycle.cycles=3", "cycle.cycles = 3: the LIGGGHTS cycle deck runs one cycle (allowed: 1)"},
           {"--staves 2", "--staves = 2: must be in [4, 64]"},
           {"--output-every 12", "--output-every = 12 steps: with --stage cycle must be a multiple of 5"},
           {"--set cycle.increments=0", "cycle.increments"}}) {
    auto r = Burrow("export liggghts scenes/liggghts_cycle.toml --stage cycle --out " + out.string() + " " + c.args);
    EXPECT_EQ(r.status, 2) << c.args << ": " << r.err;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  // the deck's folder: the deck, the IP's solid anchors, the staves, the manifest's cycle numbers
  auto r = Burrow("export liggghts scenes/liggghts_cycle.toml --stage cycle --staves 5 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"in.burrow", "deck.json", "meshes/shaft.stl", "meshes/tip.stl", "meshes/neck.stl",
                        "meshes/cone.stl", "meshes/shaft_5.stl", "meshes/tip_5.stl"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_FALSE(fs::exists(out / "meshes/shaft_6.stl"));
  auto m = nlohmann::json::parse(std::ifstream(out / "deck.json"));
  EXPECT_EQ(m["stage"], "cycle");
  EXPECT_EQ(m["cycle"]["staves"], 5);
  EXPECT_EQ(m["cycle"]["meshes"].size(), 12u);
  EXPECT_GT(m["cycle"]["chunk_steps"].get<int>(), 0);
  // a cycle deck without a run: the import names the missing log
  r = Burrow("import liggghts " + out.string() + " --json " + (dir / "s.json").string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("no LIGGGHTS log"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

TEST(LiggghtsCli, PaperSceneDeckHasTheFullSizeBedMeshesReadmeAndJob) {
  fs::path out = LiggghtsTempDir("paper");
  auto r = Burrow("export liggghts scenes/paper.toml --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"in.burrow", "deck.json", "README.md", "job.slurm", "scene.toml", "meshes/shaft.stl",
                        "meshes/neck.stl", "meshes/tip.stl", "meshes/cone.stl"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_FALSE(fs::exists(out / "bed.data"));  // LIGGGHTS inserts and settles this bed itself
  auto m = nlohmann::json::parse(std::ifstream(out / "deck.json"));
  // the full-size bed (burrow's PRM set-up of the study's zones; docs/liggghts.md compares it with the
  // study's 104,320)
  EXPECT_GT(m["particles"].get<int>(), 50000);
  EXPECT_EQ(m["bed"], "liggghts");
  EXPECT_EQ(m["parts"], nlohmann::json({"shaft", "neck", "tip", "cone"}));
  EXPECT_GT(m["cost"]["core_hours"].get<double>(), 1.0);
  const std::string d = Text(out / "in.burrow");
  for (const char* cmd : {"pair_style gran model hertz tangential history limitForce on", "fix integrate all nve/limit",
                          "particles_in_region", "mesh/surface/stress file meshes/cone.stl",
                          "move/mesh mesh cone linear 0 0 -0.4", "fix forces all ave/time", "zcylinder 0.35 ",
                          "fix gravity all gravity 9.81 vector 0 0 -1"})
    EXPECT_NE(d.find(cmd), std::string::npos) << cmd;
  // five PRM zones whose counts add up to the deck's grains
  int zones = 0;
  long grains = 0;
  const std::string key = "particles_in_region ";
  for (size_t p = d.find(key); p != std::string::npos; p = d.find(key, p + 1)) ++zones, grains += std::stol(d.substr(p + key.size()));
  EXPECT_EQ(zones, 5);
  EXPECT_EQ(grains, m["particles"].get<long>());
  const std::string readme = Text(out / "README.md");
  EXPECT_NE(readme.find("mpirun -np 2 liggghts -in in.burrow -echo none -screen /dev/null"), std::string::npos);
  EXPECT_NE(readme.find("core-hours"), std::string::npos);
  EXPECT_NE(Text(out / "job.slurm").find("srun liggghts -in in.burrow"), std::string::npos);
  // free rotation: nve/sphere, no speed cap
  r = Burrow("export liggghts scenes/paper.toml --set dem.rotation=free --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(Text(out / "in.burrow").find("fix integrate all nve/sphere"), std::string::npos);
  fs::remove_all(out);
}

// The full-size cycle deck (no LIGGGHTS run): the estimate has the peak test and the six stages, the
// SE and TAE from the ROM of the study's scene with its calibrated set, the README's cost table a
// row for each, the job the settling's -var and a time that covers the estimate.
TEST(LiggghtsCli, PaperSceneCycleDeckHasTheCycleInItsCostReadmeAndJob) {
  fs::path out = LiggghtsTempDir("paper_cycle");
  auto r = Burrow("export liggghts scenes/paper.toml --stage cycle --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"in.burrow", "deck.json", "README.md", "job.slurm", "meshes/shaft_6.stl", "meshes/tip_6.stl"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  auto m = nlohmann::json::parse(std::ifstream(out / "deck.json"));
  const auto& cost = m["cost"];
  std::vector<std::string> names;
  double hours = 0.0;
  long long cycle = 0;
  for (const auto& p : cost["parts"]) {
    names.push_back(p["name"]);
    EXPECT_GT(p["steps"].get<long long>(), 0) << p.dump();
    hours += p["core_hours"].get<double>();
    if (names.size() > 2) cycle += p["steps"].get<long long>();
  }
  EXPECT_EQ(names, (std::vector<std::string>{"settling", "initial penetration", "peak test", "SE", "TPO", "TAE", "SC",
                                             "SR", "TAC"}));
  EXPECT_EQ(cost["cycle_steps_estimate"].get<long long>(), cycle);
  EXPECT_NEAR(cost["core_hours"].get<double>(), hours, 1e-9 * hours);
  // the ROM gave SE and TAE their durations (the study's scene: 1 g, C1 ... C10 in the ROM)
  EXPECT_GT(cost["parts"][3]["rom_seconds"].get<double>(), 0.0);
  EXPECT_GT(cost["parts"][5]["rom_seconds"].get<double>(), 0.0);
  EXPECT_GT(cost["cycle_step_core_s"].get<double>(), cost["step_core_s"].get<double>());
  const std::string readme = Text(out / "README.md");
  for (const char* row : {"| peak test |", "| SE |", "| TPO |", "| TAE |", "| SC |", "| SR |", "| TAC |"})
    EXPECT_NE(readme.find(row), std::string::npos) << row;
  EXPECT_NE(readme.find("wang2024.toml"), std::string::npos);  // the ROM ran with the study's calibrated set
  EXPECT_NE(readme.find("burrow import liggghts " + out.string()), std::string::npos);
  EXPECT_NE(readme.find("sbatch job.slurm"), std::string::npos);
  // the settling needs more steps than dem.settle_max_steps: the run commands say so
  const std::string vars = "-var settle_max_steps " + std::to_string(2 * cost["settle_steps_estimate"].get<long long>());
  EXPECT_NE(readme.find("-log log.liggghts " + vars), std::string::npos);
  const std::string job = Text(out / "job.slurm");
  EXPECT_NE(job.find("srun liggghts -in in.burrow -echo none -screen /dev/null -log log.liggghts " + vars),
            std::string::npos)
      << job;
  EXPECT_NE(job.find("#SBATCH --ntasks=" + cost["ranks"].dump() + "\n"), std::string::npos);
  std::smatch t;
  ASSERT_TRUE(std::regex_search(job, t, std::regex("#SBATCH --time=(\\d+):(\\d+):00")));
  const double job_hours = std::stod(t[1]) + std::stod(t[2]) / 60.0;
  EXPECT_GE(job_hours * cost["ranks"].get<int>(), cost["core_hours"].get<double>());
  EXPECT_GE(job_hours + 1e-9, cost["wall_hours"].get<double>());
  fs::remove_all(out);
}

TEST(LiggghtsCli, InsertingDeckRunsAndAnUnsettledRunIsFlagged) {
  if (!burrow_test::LiggghtsAvailable())
    GTEST_SKIP() << "liggghts or mpirun not found (Debian packages liggghts, openmpi-bin; scripts/install-deps.sh)";
  fs::path deck = LiggghtsTempDir("insert");
  auto e = Burrow("export liggghts scenes/liggghts_ip.toml --out " + deck.string());
  ASSERT_EQ(e.status, 0) << e.err;
  // a bounded trial: 2000 settling steps per phase (far from settled), 400 steps of the push
  ASSERT_EQ(burrow_test::RunLiggghts(deck, "-var settle_max_steps 2000 -var ip_steps 400"), 0)
      << "see " << (deck / "mpirun.out");
  auto i = Burrow("import liggghts " + deck.string() + " --json " + (deck / "summary.json").string());
  EXPECT_EQ(i.status, 3) << i.err;  // outputs written, then the exit status says it did not complete
  EXPECT_NE(i.err.find("not settled"), std::string::npos) << i.err;
  auto j = nlohmann::json::parse(std::ifstream(deck / "summary.json"));
  EXPECT_EQ(j["status"], "not_settled");
  auto m = nlohmann::json::parse(std::ifstream(deck / "deck.json"));
  EXPECT_EQ(j["bed"]["particles"], m["particles"]);  // every zone's grains inserted, none lost
  const std::string n = m["particles"].dump();
  EXPECT_NE(j["bed"]["notes"].dump().find("inserted " + n + " of " + n + " grains"), std::string::npos)
      << j["bed"]["notes"];
  // complete averaging windows within the 400 steps
  const int every = m["ip"]["output_every"];
  EXPECT_GE(j["ip"]["samples"].get<int>(), 400 / every - 1);
  EXPECT_LE(j["ip"]["samples"].get<int>(), 400 / every);
  fs::remove_all(deck);
}

}  // namespace
