// End-to-end tests of the burrow command as a user runs it: exit codes, one-line errors, no
// partial output, JSON on stdout, docs in step with the parameter table.
#include <gtest/gtest.h>

#include "burrow_process.h"
#include <gmock/gmock.h>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>

namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

using burrow_test::Burrow;
using burrow_test::Result;

int Lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

fs::path TempDir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("burrow_cli_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  return d;
}

TEST(Cli, HelpOnEverySubcommand) {
  EXPECT_EQ(Burrow("--help").status, 0);
  for (const char* sub : {"run", "scale", "keys", "calibrate", "cavity", "bench", "paper", "dataset", "sweep", "size"}) {
    Result r = Burrow(std::string(sub) + " --help");
    EXPECT_EQ(r.status, 0) << sub;
    EXPECT_THAT(r.out, HasSubstr("Usage")) << sub;
  }
  EXPECT_NE(Burrow("").status, 0);  // a subcommand is required
}

TEST(Cli, RunPrintsResolvedInputsAndSoilState) {
  Result r = Burrow("run scenes/paper.toml --stage inputs --set gravity.body=moon");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("gravity: g = 1.62 m/s2"));
  EXPECT_THAT(r.out, HasSubstr("shaft anchor"));
  EXPECT_THAT(r.out, HasSubstr("gravity.body"));
}

TEST(Cli, JsonToStdoutIsJsonOnly) {
  Result r = Burrow("run scenes/paper.toml --stage inputs --set gravity.N=1/6 --json -");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["engine"], "rom");
  EXPECT_NEAR(j["gravity"]["N"].get<double>(), 1.0 / 6.0, 1e-12);
  EXPECT_GT(j["soil_state"]["shaft_anchor"]["p0"].get<double>(), 0.0);
}

TEST(Cli, BadSceneGivesOneLineExit2AndNoOutput) {
  fs::path out = TempDir("bad");
  struct Case {
    std::string args, expect;
  };
  std::vector<Case> cases = {
      {"--set probe.shaft_diameter=-0.01", "probe.shaft_diameter = -0.01 m (--set): must be > 0"},
      {"--set probe.shaft_diamter=0.04", "did you mean \"probe.shaft_diameter\""},
      {"--set soil.porosity=nan", "soil.porosity = nan (--set): must be a finite number"},
      {"--set gravity.N=0", "gravity.N = 0"},
      {"--set gravity.body=vulcan", "gravity.body = \"vulcan\""},
      {"--set probe.cone_diameter=0.05", "must be <= probe.shaft_diameter"},
  };
  for (const auto& c : cases) {
    Result r = Burrow("run scenes/paper.toml " + c.args + " --out " + out.string() + " --json " +
                   (out / "s.json").string());
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.expect));
    EXPECT_THAT(r.err, HasSubstr("burrow: error: scene scenes/paper.toml: ")) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  Result missing = Burrow("run no/such/scene.toml");
  EXPECT_EQ(missing.status, 2);
  EXPECT_THAT(missing.err, HasSubstr("scene no/such/scene.toml: cannot be read"));
}

TEST(Cli, OutFolderIsComplete) {
  fs::path out = TempDir("out");
  Result r = Burrow("run scenes/paper.toml --stage inputs --set gravity.N=5 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"scene.toml", "soil_profile.csv", "summary.json"}) EXPECT_TRUE(fs::exists(out / f)) << f;
  // the resolved scene reproduces the run
  Result again = Burrow("run " + (out / "scene.toml").string() + " --stage inputs --json -");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(again.out)["gravity"]["N"].get<double>(), 5.0);
  // Table 2 scaling of the summary back to 1 g
  Result scaled = Burrow("scale " + (out / "summary.json").string() + " --to 1 --json -");
  ASSERT_EQ(scaled.status, 0) << scaled.err;
  auto j5 = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  auto j1 = nlohmann::json::parse(scaled.out);
  EXPECT_NEAR(j1["soil_state"]["shaft_anchor"]["p0"].get<double>(),
              j5["soil_state"]["shaft_anchor"]["p0"].get<double>() / 5.0, 1e-9);
  fs::remove_all(out);
}

TEST(Cli, ScaleSingleQuantity) {
  Result r = Burrow("scale --quantity force --value 1600 --from 1 --to 5");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("-> 8000 at N = 5"));
  EXPECT_EQ(Burrow("scale --quantity forse --value 1 --from 1 --to 5").status, 2);
  EXPECT_EQ(Burrow("scale --quantity force --value 1 --from 1 --to 0").status, 2);
}

TEST(Cli, SceneDocsAreInStepWithTheTable) {
  Result r = Burrow("keys --markdown");
  ASSERT_EQ(r.status, 0);
  std::ifstream doc(std::string(BURROW_SOURCE_DIR) + "/docs/scenes.md");
  std::stringstream ss;
  ss << doc.rdbuf();
  EXPECT_EQ(ss.str(), r.out) << "regenerate with: build/src/cli/burrow keys --markdown > docs/scenes.md";
}


TEST(Cli, CavityCommand) {
  // the reference case of docs/cavity.md: cylinder phi 40, psi 10, G/p0 500, nu 0.3 -> p_lim/p0 = 28.69
  Result r = Burrow("cavity --geometry cylinder --phi 40 --psi 10 --shear-modulus 500 --poisson 0.3 --p0 1 --json -");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["p_lim"].get<double>(), 28.69, 0.01);
  EXPECT_GT(j["p1y"].get<double>(), 1.0);
  EXPECT_GE(j["curve"].size(), 100u);
  Result bad = Burrow("cavity --geometry sphere --phi 60 --psi 10 --shear-modulus 500 --poisson 0.3 --p0 1");
  EXPECT_EQ(bad.status, 2);
  EXPECT_THAT(bad.err, HasSubstr("phi = 60 deg"));
  EXPECT_NE(Burrow("cavity --geometry cube --phi 30 --psi 0 --shear-modulus 5 --poisson 0.3 --p0 1").status, 0);
}

TEST(Cli, RunCycleWritesSummaryTimeSeriesAndFigures) {
  fs::path out = TempDir("cycle");
  Result r = Burrow("run scenes/paper.toml --params data/calibrated/wang2024.toml --out " + out.string() + " --json -");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "ok");
  ASSERT_EQ(j["stages"].size(), 6u);
  EXPECT_GT(j["work"]["W_tot"].get<double>(), 0.0);
  EXPECT_TRUE(fs::exists(out / "timeseries.csv"));
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    EXPECT_TRUE(fs::exists(out / "forces.png"));
  }
  // the time series spans the cycle: its last time is the last stage's end
  std::ifstream ts(out / "timeseries.csv");
  std::string line, last;
  while (std::getline(ts, line)) last = line;
  EXPECT_NEAR(std::stod(last.substr(0, last.find(','))), j["stages"][5]["t_end"].get<double>(), 1e-9);
  fs::remove_all(out);
}

TEST(Cli, InitialPenetrationStage) {
  Result r = Burrow("run scenes/paper.toml --stage ip --set gravity.N=5 --json -");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["ip"]["Q_T_end"].get<double>(), 0.0);
  EXPECT_GT(j["ip"]["Q_T_end_scaled_from_1g"].get<double>(), 0.0);
  EXPECT_EQ(j["ip"]["curve"].size(), 68u);
}

TEST(Cli, BenchReportsEveryTolerance) {
  Result r = Burrow("bench --repeats 1");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* tol : {"1e-03", "1e-05", "1e-09"}) EXPECT_THAT(r.out, HasSubstr(tol));
}

TEST(Cli, CalibrateRejectsBadFilesBeforeWork) {
  fs::path dir = TempDir("calib");
  fs::create_directories(dir);
  std::ofstream(dir / "bad.toml") << "scene = \"" << BURROW_SOURCE_DIR << "/scenes/paper.toml\"\ngravities = [1]\n"
                                  << "[[parameter]]\nkey = \"soil.phii\"\n[[target]]\nquantity = \"F_S_r_target\"\n";
  Result r = Burrow("calibrate " + (dir / "bad.toml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("did you mean \"soil.phi\""));
  std::ofstream(dir / "typo.toml") << "scene = \"x.toml\"\ngravitys = [1]\n";
  Result t = Burrow("calibrate " + (dir / "typo.toml").string());
  EXPECT_EQ(t.status, 2);
  EXPECT_THAT(t.err, HasSubstr("unknown key gravitys"));
  // --dataset replaces the file's dataset: a missing one is named, nothing is written
  Result d = Burrow("calibrate calibration/dem.toml --dataset " + (dir / "none.json").string() + " --out " +
                    (dir / "out_d").string());
  EXPECT_EQ(d.status, 2);
  EXPECT_THAT(d.err, HasSubstr("none.json"));
  EXPECT_EQ(Lines(d.err), 1) << d.err;
  EXPECT_FALSE(fs::exists(dir / "out_d"));
  fs::remove_all(dir);
}

TEST(Cli, CalibrateEndToEndWithATinyBudget) {
  fs::path dir = TempDir("calib_run");
  fs::create_directories(dir);
  std::ofstream(dir / "c.toml") << "scene = \"" << BURROW_SOURCE_DIR << "/scenes/paper.toml\"\n"
                                << "gravities = [1, 5]\nvalidate = [\"1/3\"]\n"
                                << "[[parameter]]\nkey = \"soil.phi\"\nlower = 35\nupper = 48\n"
                                << "[[target]]\nquantity = \"F_S_r_target\"\nsigma = 0.05\n"
                                << "[optimizer]\nglobal = \"none\"\nlocal = \"bobyqa\"\nlocal_evaluations = 15\n";
  Result r = Burrow("calibrate " + (dir / "c.toml").string() + " --out " + (dir / "out").string() + " --no-plots");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"parameters.toml", "report.md", "calibration.json", "history.csv"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  // the calibrated file loads into run
  Result run = Burrow("run scenes/paper.toml --stage inputs --params " + (dir / "out" / "parameters.toml").string());
  EXPECT_EQ(run.status, 0) << run.err;
  auto j = nlohmann::json::parse(std::ifstream(dir / "out" / "calibration.json"));
  EXPECT_LE(j["objective_after"].get<double>(), j["objective_before"].get<double>());
  EXPECT_FALSE(j["validation"].empty());
  fs::remove_all(dir);
}


TEST(Cli, CalibrateAgainstSummariesRecoversTheirParameter) {
  // reference results from run summaries (as the DEM will produce them): made at phi = 43 deg,
  // calibrated from the scene's 40 deg
  fs::path dir = TempDir("summaries");
  fs::create_directories(dir);
  for (const char* N : {"1", "5"}) {
    Result r = Burrow(std::string("run scenes/paper.toml --no-params --set soil.phi=43 --set gravity.N=") + N + " --json " +
                      (dir / (std::string("s") + N + ".json")).string());
    ASSERT_EQ(r.status, 0) << r.err;
  }
  Result d = Burrow("dataset " + (dir / "s1.json").string() + " " + (dir / "s5.json").string() + " --out " +
                    (dir / "ref.json").string());
  ASSERT_EQ(d.status, 0) << d.err;
  std::ofstream(dir / "c.toml") << "scene = \"" << BURROW_SOURCE_DIR << "/scenes/paper.toml\"\n"
                                << "dataset = \"ref.json\"\ngravities = [1, 5]\n"
                                << "[[parameter]]\nkey = \"soil.phi\"\nlower = 35\nupper = 48\n"
                                << "[[target]]\nquantity = \"F_S_r_target\"\nsigma = 0.01\n"
                                << "[optimizer]\nglobal = \"none\"\nlocal = \"bobyqa\"\nlocal_evaluations = 40\n"
                                << "x_tolerance = 1e-7\n";
  Result c = Burrow("calibrate " + (dir / "c.toml").string() + " --out " + (dir / "out").string() + " --no-plots");
  ASSERT_EQ(c.status, 0) << c.err;
  auto j = nlohmann::json::parse(std::ifstream(dir / "out" / "calibration.json"));
  EXPECT_NEAR(j["parameters"][0]["value"].get<double>(), 43.0, 0.01);
  Result bad = Burrow("dataset " + (dir / "c.toml").string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_THAT(bad.err, HasSubstr("not valid JSON"));
  fs::remove_all(dir);
}


TEST(Cli, TargetsStageSkipsTheCycle) {
  Result t = Burrow("run scenes/paper.toml --params data/calibrated/wang2024.toml --stage targets --json -");
  ASSERT_EQ(t.status, 0) << t.err;
  Result c = Burrow("run scenes/paper.toml --params data/calibrated/wang2024.toml --json -");
  ASSERT_EQ(c.status, 0) << c.err;
  auto jt = nlohmann::json::parse(t.out), jc = nlohmann::json::parse(c.out);
  EXPECT_EQ(jt["status"], "targets_only");
  EXPECT_FALSE(jt.contains("stages"));  // no cycle was integrated
  EXPECT_NEAR(jt["F_S_r_target"].get<double>(), jc["F_S_r_target"].get<double>(), 1e-9 * jc["F_S_r_target"].get<double>());
}


// results.csv without its last two columns, wall_time_s and message (the wall time is the only
// field that differs between identical runs)
std::string ResultsWithoutTimes(const fs::path& file) {
  std::ifstream in(file);
  std::string line, out;
  while (std::getline(in, line)) {
    std::string head = line.substr(0, line.rfind(','));
    out += head.substr(0, head.rfind(',')) + "\n";
  }
  return out;
}

TEST(Cli, SweepResumesAfterAnInterruptionWithTheSameResults) {
  fs::path a = TempDir("sweep_a"), b = TempDir("sweep_b");
  Result full = Burrow("sweep scenes/sweep_gravity.toml --no-plots --out " + a.string());
  ASSERT_EQ(full.status, 0) << full.err;
  // interrupted after 17 points, with a torn last line as a kill would leave it, then resumed
  Result part = Burrow("sweep scenes/sweep_gravity.toml --no-plots --max-points 17 --out " + b.string());
  ASSERT_EQ(part.status, 0) << part.err;
  EXPECT_THAT(part.out, HasSubstr("--resume"));
  std::ofstream(b / "points.csv", std::ios::app) << "99,ok,0.5";
  Result again = Burrow("sweep scenes/sweep_gravity.toml --no-plots --out " + b.string());
  EXPECT_EQ(again.status, 2);  // refuses to overwrite without --resume
  Result resumed = Burrow("sweep scenes/sweep_gravity.toml --no-plots --resume --out " + b.string());
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_THAT(resumed.err, HasSubstr("17 done, 43 to run"));
  EXPECT_EQ(ResultsWithoutTimes(a / "results.csv"), ResultsWithoutTimes(b / "results.csv"));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Cli, SweepRejectsBadFiles) {
  fs::path dir = TempDir("sweep_bad");
  fs::create_directories(dir);
  std::ofstream(dir / "s.toml") << "scene = \"" << BURROW_SOURCE_DIR << "/scenes/paper.toml\"\ndesign = \"grid\"\n"
                                << "[[parameter]]\nkey = \"probe.shaft_diamter\"\nlower = 0.03\nupper = 0.05\n";
  Result r = Burrow("sweep " + (dir / "s.toml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("did you mean \"probe.shaft_diameter\""));
  EXPECT_FALSE(fs::exists(dir / "out"));
  fs::remove_all(dir);
}


// burrow size: tests/cli/size_cli_test.cpp

}  // namespace

// the cells of one CSV line (double quotes around a cell that holds commas)
std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> f;
  std::string cell;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) f.push_back(cell), cell.clear();
    else cell += c;
  }
  f.push_back(cell);
  return f;
}

// burrow bench --against-dem: a ROM summary relabelled as a DEM result must compare with no error
// beyond the solver's tolerance and the same end criteria; a folder without a summary is refused
TEST(Cli, BenchAgainstDemComparesTheSameKeys) {
  fs::path dir = TempDir("against_dem");
  fs::create_directories(dir);
  const fs::path fake = dir / "N1", out = dir / "cmp";
  auto r = Burrow("run scenes/dem_cycle.toml --no-plots --out " + fake.string());
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(std::ifstream(fake / "summary.json"));
  j["engine"] = "dem";
  j["solver"]["wall_time_s"] = 100.0;
  std::ofstream(fake / "summary.json") << j.dump();
  r = Burrow("bench --against-dem " + fake.string() + " --repeats 1 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("| F_S,r,target | N |"));
  std::ifstream csv(out / "dem_comparison.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "run,N,quantity,unit,dem,rom,rel_error,rom_time_s,dem_time_s,speedup");
  int numbers = 0;
  while (std::getline(csv, line)) {
    // run,N,"quantity",unit,dem,rom,rel_error,...: the DEM and ROM cells are equal
    std::vector<std::string> f = SplitCsvLine(line);
    ASSERT_EQ(f.size(), 10u) << line;
    // (burrow run with --out records a time series: its solver stops at the samples, so the two ROM
    // runs agree to the solver's tolerance, not bit for bit)
    if (f[6].empty()) {
      EXPECT_EQ(f[4], f[5]) << line;
    } else if (f[2].find("(TAE)") != std::string::npos) {
      // the tip anchor's curve: the ROM's own TAE samples averaged over ER_T +-5 % against its
      // quasi-static curve at the window's centre (the samples crowd where increments settle)
      EXPECT_LT(std::abs(std::stod(f[6])), 2e-2) << line;
    } else {
      EXPECT_LT(std::abs(std::stod(f[6])), 1e-3) << line;
      ++numbers;
    }
    EXPECT_GT(std::stod(f[9]), 1.0) << line;  // 100 s against milliseconds
  }
  EXPECT_GE(numbers, 12);
  // a run that stopped after SE (burrow dem --stage se): no targets or works of later stages
  const fs::path se = dir / "se";
  fs::create_directories(se);
  fs::copy_file(fake / "scene.toml", se / "scene.toml");
  j["stages"].erase(j["stages"].begin() + 1, j["stages"].end());
  std::ofstream(se / "summary.json") << j.dump();
  r = Burrow("bench --against-dem " + se.string() + " --repeats 1");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("| F_S,r,target | N |"));
  EXPECT_THAT(r.out, HasSubstr("| W_tot | J | - |"));
  EXPECT_THAT(r.out, HasSubstr("| F_Tcyl,r,target | N | - |"));
  EXPECT_THAT(r.out, HasSubstr("| W_TAE | J | - |"));
  r = Burrow("bench --against-dem " + dir.string() + "/missing");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("no summary.json"));
  EXPECT_EQ(Lines(r.err), 1) << r.err;
}

// burrow bench --against-dem ... --reference: the work-precision study across engines. Fake DEM
// folders made from one ROM run: the reference itself (error 0), a "coarse" run with two values
// changed by known factors and a run that stopped in TAE; the errors, the DEM times (bed and
// installation settling taken off), the ROM rows and the Pareto front must follow from them.
TEST(Cli, BenchWorkPrecisionAcrossEngines) {
  fs::path dir = TempDir("engines");
  fs::create_directories(dir);
  auto r = Burrow("run scenes/dem_cycle.toml --no-plots --out " + (dir / "ref").string());
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(std::ifstream(dir / "ref" / "summary.json"));
  j["engine"] = "dem";
  j["solver"]["wall_time_s"] = 100.0;
  j["bed"] = {{"source", "settled"}, {"settle", {{"wall_time_s", {20.0, 5.0}}}}};
  j["install"] = {{"source", "settled"}, {"wall_time_s", 10.0}};
  std::ofstream(dir / "ref" / "summary.json") << j.dump();
  for (const char* d : {"coarse", "failed"}) {
    fs::create_directories(dir / d);
    fs::copy_file(dir / "ref" / "scene.toml", dir / d / "scene.toml");
  }
  auto c = j;
  c["solver"]["wall_time_s"] = 30.0;
  c.erase("bed"), c.erase("install");
  c["work"]["W_SE"] = 1.1 * j["work"]["W_SE"].get<double>();
  c["F_S_r_target"] = 0.8 * j["F_S_r_target"].get<double>();
  std::ofstream(dir / "coarse" / "summary.json") << c.dump();
  auto f = j;
  f["status"] = "dem_failure";
  f["stages"].erase(f["stages"].begin() + 2, f["stages"].end());  // SE and TPO: all five quantities
  std::ofstream(dir / "failed" / "summary.json") << f.dump();

  const fs::path out = dir / "out";
  r = Burrow("bench --against-dem " + (dir / "coarse").string() + " " + (dir / "failed").string() + " " +
             (dir / "ref").string() + " --reference " + (dir / "ref").string() +
             " --variant data/calibrated/dem_cycle.toml --repeats 1 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream csv(out / "engines_work_precision.csv");
  std::string line;
  std::getline(csv, line);
  const auto head = SplitCsvLine(line);
  ASSERT_EQ(head.size(), 15u) << line;
  EXPECT_EQ(head[5], "err F_S,r,target");
  EXPECT_EQ(head[9], "err W_SE");
  std::map<std::string, std::vector<std::string>> rows;
  int rom_rows = 0;
  while (std::getline(csv, line)) {
    auto cells = SplitCsvLine(line);
    ASSERT_EQ(cells.size(), 15u) << line;
    rom_rows += cells[1] == "rom";
    rows[cells[0]] = cells;
  }
  EXPECT_EQ(rom_rows, 6);  // defaults and one variant at three tolerances
  const auto &ref = rows.at("ref"), &coarse = rows.at("coarse"), &failed = rows.at("failed");
  EXPECT_DOUBLE_EQ(std::stod(ref[4]), 65.0);  // 100 s less 25 s of bed and 10 s of installation
  EXPECT_EQ(ref[3], "C1 C4 C5 C7 C8 C10");
  EXPECT_DOUBLE_EQ(std::stod(ref[12]), 0.0);
  EXPECT_DOUBLE_EQ(std::stod(coarse[4]), 30.0);
  EXPECT_NEAR(std::stod(coarse[5]), 0.2, 1e-12);   // F_S,r,target x 0.8
  EXPECT_NEAR(std::stod(coarse[9]), 0.1, 1e-12);   // W_SE x 1.1
  EXPECT_NEAR(std::stod(coarse[10]), 0.2, 1e-12);  // forces
  EXPECT_NEAR(std::stod(coarse[11]), 0.1, 1e-12);  // works
  EXPECT_NEAR(std::stod(coarse[12]), 0.2, 1e-12);  // the largest
  EXPECT_EQ(coarse[13], "1");
  // stopped by a numerical failure after TPO: its numbers are listed, it is not usable
  EXPECT_EQ(failed[2], "dem_failure");
  EXPECT_EQ(failed[3], "C1 C4");
  EXPECT_DOUBLE_EQ(std::stod(failed[12]), 0.0);
  EXPECT_EQ(failed[13], "0");
  EXPECT_EQ(failed[14], "0");
  // the ROM on the reference's own scene: within the solver's tolerance of it, in milliseconds,
  // so it is on the front and the coarse run (slower, 20 % off) is not; the reference is (error 0)
  const auto& rom = rows.at("ROM defaults rtol 1e-05");
  EXPECT_LT(std::stod(rom[12]), 1e-3);
  EXPECT_EQ(rom[14], "1");
  EXPECT_EQ(coarse[14], "0");
  EXPECT_EQ(ref[14], "1");
  EXPECT_TRUE(fs::exists(out / "engines_pareto.csv"));
  EXPECT_TRUE(fs::exists(out / "engines_work_precision.md"));
  // --variant without --reference
  r = Burrow("bench --against-dem " + (dir / "ref").string() + " --variant data/calibrated/dem_cycle.toml");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("--variant needs --reference"));
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  fs::remove_all(dir);
}

// burrow sweep --set/--params: applied to the base scene, recorded, re-applied by --resume and a
// changed set refused; points the scene refuses are counted by reason
TEST(Cli, SweepOverridesAndInvalidPointsByReason) {
  fs::path dir = TempDir("sweep_set");
  fs::create_directories(dir);
  // three shaft lengths; the longest probe (0.3 m shaft) does not fit the paper scene's 0.34 m IP
  std::ofstream(dir / "s.toml") << "scene = \"" << BURROW_SOURCE_DIR << "/scenes/paper.toml\"\n"
                                << "params = [\"" << BURROW_SOURCE_DIR << "/data/calibrated/wang2024.toml\"]\n"
                                << "design = \"grid\"\n[[parameter]]\nkey = \"probe.shaft_length\"\nlower = 0.1\n"
                                << "upper = 0.3\ncount = 3\n";
  std::ofstream(dir / "deep.toml") << "[ip]\ndepth = 0.45\n";
  const std::string sweep = "sweep " + (dir / "s.toml").string() + " --no-plots --out ";
  auto summary = [](const fs::path& out) {
    return nlohmann::json::parse(std::ifstream(out / "summary.json"));
  };

  Result plain = Burrow(sweep + (dir / "plain").string());
  ASSERT_EQ(plain.status, 0) << plain.err;
  auto s = summary(dir / "plain");
  EXPECT_EQ(s["failed"], 1);
  EXPECT_EQ(s["invalid_by_reason"], (nlohmann::json{{"invalid_point: ip.depth", 1}})) << s.dump();
  EXPECT_THAT(plain.out, HasSubstr("invalid_point: ip.depth 1"));
  EXPECT_TRUE(fs::exists(dir / "plain" / "pareto.csv"));

  // a deeper IP, by --set or by a parameter file, makes every point valid
  Result set = Burrow(sweep + (dir / "set").string() + " --set ip.depth=0.45");
  ASSERT_EQ(set.status, 0) << set.err;
  s = summary(dir / "set");
  EXPECT_EQ(s["failed"], 0) << s.dump();
  EXPECT_EQ(s["invalid_by_reason"], nlohmann::json::object());
  EXPECT_EQ(s["overrides"]["set"], (nlohmann::json{"ip.depth=0.45"}));
  Result params = Burrow(sweep + (dir / "params").string() + " --params " + (dir / "deep.toml").string());
  ASSERT_EQ(params.status, 0) << params.err;
  EXPECT_EQ(summary(dir / "params")["failed"], 0);
  EXPECT_EQ(ResultsWithoutTimes(dir / "set" / "results.csv"), ResultsWithoutTimes(dir / "params" / "results.csv"));

  // --resume: another set is refused with no change to the folder, none re-applies the recorded one
  Result partial = Burrow(sweep + (dir / "resumed").string() + " --set ip.depth=0.45 --max-points 1");
  ASSERT_EQ(partial.status, 0) << partial.err;
  Result changed = Burrow(sweep + (dir / "resumed").string() + " --resume --set ip.depth=0.5");
  EXPECT_EQ(changed.status, 2);
  EXPECT_THAT(changed.err, HasSubstr("differ from the ones the sweep"));
  EXPECT_EQ(Lines(changed.err), 1) << changed.err;
  Result resumed = Burrow(sweep + (dir / "resumed").string() + " --resume");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_THAT(resumed.err, HasSubstr("1 done, 2 to run"));
  EXPECT_EQ(summary(dir / "resumed")["failed"], 0);
  EXPECT_EQ(ResultsWithoutTimes(dir / "set" / "results.csv"), ResultsWithoutTimes(dir / "resumed" / "results.csv"));
  fs::remove_all(dir);
}

// burrow scale: the first-order note, and --check sets the scaled value against a direct run
TEST(Cli, ScaleCheckRunsTheTargetGravity) {
  Result one = Burrow("scale --quantity force --value 1600 --from 1 --to 5");
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_THAT(one.out, HasSubstr("first order"));

  Result r = Burrow("scale --check --from moon --to mars --json -");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["N_from"].get<double>(), 1.62 / 9.81, 0.01);
  EXPECT_NEAR(j["N_to"].get<double>(), 3.71 / 9.81, 0.01);
  bool advance = false;
  for (const auto& row : j["rows"]) {
    EXPECT_NEAR(row["difference"].get<double>(), row["direct"].get<double>() - row["scaled"].get<double>(),
                1e-9 * std::abs(row["direct"].get<double>()) + 1e-15);
    if (row["name"] == "advance_per_cycle") {
      advance = true;
      // lengths do not scale (Table 2), so the scaled value is the Moon's
      EXPECT_EQ(row["scaled"], row["at_from"]);
      EXPECT_GT(row["direct"].get<double>(), 0.0);
    }
  }
  EXPECT_TRUE(advance) << r.out;

  Result text = Burrow("scale --check --from moon --to mars");
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("advance per cycle"));
  EXPECT_THAT(text.out, HasSubstr("run at N_to"));

  Result bad = Burrow("scale --check --to mars");
  EXPECT_EQ(bad.status, 2);
  EXPECT_THAT(bad.err, HasSubstr("--check needs --from"));
  Result mixed = Burrow("scale --quantity force --value 1 --from 1 --to 5 --scene scenes/paper.toml");
  EXPECT_EQ(mixed.status, 2);
}

TEST(Cli, RunNamesItsParameterSetExplainsStageEndsAndWarnsOnGravityInMs2) {
  Result r = Burrow("run scenes/paper.toml --set gravity.N=9.81");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("parameters: data/calibrated/wang2024.toml (the study's calibrated set"));
  EXPECT_THAT(r.out, HasSubstr("ends:\n  C1             the shaft anchor reached its target force F_S,r,target"));
  EXPECT_THAT(r.err, HasSubstr("burrow: warning: gravity.N = 9.81: that is 9.81 x 9.81 m/s2"));
  EXPECT_THAT(r.err, HasSubstr("for Earth use gravity.N = 1 or gravity.g = 9.81"));
  Result d = Burrow("run scenes/paper.toml --no-params --set gravity.g=9.81 --json -");
  ASSERT_EQ(d.status, 0) << d.err;
  EXPECT_EQ(d.err, "");  // gravity.g = 9.81 is Earth: no warning
  auto j = nlohmann::json::parse(d.out);
  EXPECT_EQ(j["stages"][0]["end_meaning"], "the shaft anchor reached its target force F_S,r,target");
  Result n = Burrow("run scenes/paper.toml --no-params");
  EXPECT_THAT(n.out, HasSubstr("parameters: scene defaults"));
  Result in = Burrow("run scenes/paper.toml --stage inputs");
  EXPECT_THAT(in.out, testing::ContainsRegex("soil.G_ref +[0-9.e+]+ +Pa +parameter file"));
  Result both = Burrow("run scenes/paper.toml --no-params --params data/calibrated/wang2024.toml");
  EXPECT_EQ(both.status, 2);
}
