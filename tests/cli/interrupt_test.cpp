// Ctrl-C at any stage: burrow dem (the bed's settling, the IP with the bed from the cache, the
// cycle), burrow sweep and burrow calibrate get SIGINT while they run, write their summary with
// status "interrupted" and exit with status 130 (docs/dem.md, docs/sweep.md, docs/calibration.md);
// the bed and the cycle continue with --resume.
// Each run is started in the background; the signal is sent once its progress on stderr shows
// that it is in the stage under test.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <sys/wait.h>
#include <unistd.h>

#include "burrow_process.h"

namespace {

namespace fs = std::filesystem;
using burrow_test::Burrow;

constexpr int kExitInterrupted = 130;

fs::path TempDir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("burrow_interrupt_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string ReadAll(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// burrow running in the background (from the source tree), stdout and stderr to files
class Background {
 public:
  Background(const std::string& args, const fs::path& dir) : out_(dir / "stdout"), err_(dir / "stderr") {
    const std::string cmd = std::string("cd ") + BURROW_SOURCE_DIR + " && exec " + BURROW_CLI + " " + args + " >" +
                            out_.string() + " 2>" + err_.string();
    pid_ = fork();
    if (pid_ == 0) {
      execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  ~Background() {
    if (pid_ > 0 && !done_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  // waits until stderr contains `text` (true) or the process ended or `seconds` passed (false)
  bool WaitFor(const std::string& text, double seconds = 300.0) {
    auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < seconds) {
      if (ReadAll(err_).find(text) != std::string::npos) return true;
      int st;
      if (waitpid(pid_, &st, WNOHANG) == pid_) {
        done_ = true, status_ = st;
        return false;  // ended before it got there
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
  void Signal(int sig) { kill(pid_, sig); }
  // the exit status (-1: ended by a signal, -2: still running after `seconds`, then killed)
  int Wait(double seconds = 300.0) {
    auto t0 = std::chrono::steady_clock::now();
    while (!done_) {
      int st;
      if (waitpid(pid_, &st, WNOHANG) == pid_) {
        done_ = true, status_ = st;
        break;
      }
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > seconds) return -2;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
  }
  std::string err() const { return ReadAll(err_); }

 private:
  fs::path out_, err_;
  pid_t pid_ = -1;
  bool done_ = false;
  int status_ = 0;
};

// the tiny probe scene of dem_cli_test.cpp (~240 grains, a 6 mm probe)
const char* const kTinyProbeScene =
    "[dem]\nzone_radii = [0.5, 1.0]\nzone_scales = [20, 30]\nchamber_scale = 0.05\n"
    "stiffness_scale = 1e-2\nsize_ratio = 1.2\ninsertion_fraction = 0.3\n"
    "[probe]\ncone_diameter = 0.006\nshaft_diameter = 0.0065\nshaft_length = 0.005\n"
    "neck_length = 0.001\ntip_length = 0.005\n[ip]\ndepth = 0.018\nvelocity = 0.4\n";

struct TinyScene {
  fs::path dir, scene, cache;
  std::string base;  // "dem SCENE --cache-dir CACHE --threads 1 --no-plots"
};

TinyScene MakeTiny(const std::string& name) {
  TinyScene t;
  t.dir = TempDir(name);
  t.scene = t.dir / "tiny.toml";
  t.cache = t.dir / "cache";
  std::ofstream(t.scene) << kTinyProbeScene;
  t.base = "dem " + t.scene.string() + " --cache-dir " + t.cache.string() + " --threads 1 --no-plots";
  return t;
}

nlohmann::json ReadJson(const fs::path& f) { return nlohmann::json::parse(std::ifstream(f)); }

// the IP with the bed from the cache: the handler is there although no settling ran
TEST(Interrupt, DemIpWithTheCachedBedWritesTheSummaryAndExits130) {
  TinyScene t = MakeTiny("dem_ip");
  auto fill = Burrow(t.base + " --out " + (t.dir / "bed").string());
  ASSERT_EQ(fill.status, 0) << fill.err;
  // a slow push (ip.velocity 0.01 m/s: ~0.5 M steps) so that the IP runs for seconds
  const fs::path out = t.dir / "ip";
  Background run(t.base + " --stage ip --set ip.velocity=0.01 --out " + out.string(), t.dir);
  ASSERT_TRUE(run.WaitFor("ip: depth")) << run.err();
  run.Signal(SIGINT);
  EXPECT_EQ(run.Wait(), kExitInterrupted) << run.err();
  const std::string err = run.err();
  EXPECT_NE(err.find("bed loaded from the cache"), std::string::npos) << err;
  EXPECT_NE(err.find("burrow: interrupted"), std::string::npos) << err;
  ASSERT_TRUE(fs::exists(out / "summary.json")) << err;
  auto j = ReadJson(out / "summary.json");
  EXPECT_EQ(j["status"], "interrupted") << j.dump(1);
  EXPECT_EQ(j["bed"]["source"], "cache");
  EXPECT_EQ(j["solver"]["stages_run"], nlohmann::json({"bed", "ip"}));
  EXPECT_LT(j["ip"]["depth"].get<double>(), 0.018);  // stopped before ip.depth
  EXPECT_EQ(ReadJson(out / "bed_report.json"), j);
  EXPECT_TRUE(fs::exists(out / "ip.csv"));
  fs::remove_all(t.dir);
}

// the bed's settling: a checkpoint and the summary, exit 130; --resume then finishes the bed
TEST(Interrupt, DemBedSettlingWritesACheckpointAndResumes) {
  TinyScene t = MakeTiny("dem_bed");
  const fs::path out = t.dir / "bed";
  Background run(t.base + " --no-cache --out " + out.string(), t.dir);
  ASSERT_TRUE(run.WaitFor("dem: settling")) << run.err();
  run.Signal(SIGINT);
  EXPECT_EQ(run.Wait(), kExitInterrupted) << run.err();
  EXPECT_NE(run.err().find("--resume"), std::string::npos) << run.err();
  EXPECT_TRUE(fs::exists(out / "checkpoint.bed"));
  auto j = ReadJson(out / "bed_report.json");
  EXPECT_EQ(j["status"], "interrupted") << j.dump(1);
  EXPECT_EQ(j["bed"]["status"], "interrupted");
  auto resumed = Burrow(t.base + " --no-cache --resume --out " + out.string() + " --json -");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  auto r = nlohmann::json::parse(resumed.out);
  EXPECT_EQ(r["bed"]["source"], "resumed");
  EXPECT_NE(r["status"], "interrupted");
  EXPECT_FALSE(fs::exists(out / "checkpoint.bed"));
  fs::remove_all(t.dir);
}

// the cycle: SE's increments never settle (cycle.settle_velocity far below the grains' noise), so SE
// runs until the signal
TEST(Interrupt, DemCycleWritesTheStagesSoFarAndExits130) {
  TinyScene t = MakeTiny("dem_cycle");
  const fs::path out = t.dir / "cycle";
  Background run(t.base + " --stage cycle --set ip.install=wished_in_place --set cycle.settle_velocity=1e-12"
                 " --set dem.max_stage_time=100 --out " + out.string(), t.dir);
  ASSERT_TRUE(run.WaitFor("cycle: SE")) << run.err();
  run.Signal(SIGINT);
  EXPECT_EQ(run.Wait(), kExitInterrupted) << run.err();
  ASSERT_TRUE(fs::exists(out / "summary.json")) << run.err();
  auto j = ReadJson(out / "summary.json");
  EXPECT_EQ(j["status"], "interrupted") << j.dump(1);
  EXPECT_NE(j["message"].get<std::string>().find("in SE"), std::string::npos) << j["message"];
  EXPECT_TRUE(j.contains("peak_test"));
  EXPECT_TRUE(j.contains("cycle_solver"));
  EXPECT_EQ(j["cycles_completed"], 0);
  fs::remove_all(t.dir);
}

// the summary JSON without its wall times (the only numbers a resumed run may change)
nlohmann::json WithoutWallTimes(const nlohmann::json& j) {
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto it = j.begin(); it != j.end(); ++it)
      if (it.key().find("wall_time") == std::string::npos) out[it.key()] = WithoutWallTimes(it.value());
    return out;
  }
  if (j.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& x : j) out.push_back(WithoutWallTimes(x));
    return out;
  }
  return j;
}

// "line N: A | B" for the first line where two texts differ ("" when they are equal)
std::string FirstDifferentLine(const std::string& a, const std::string& b) {
  std::istringstream x(a), y(b);
  std::string la, lb;
  for (int n = 1;; ++n) {
    const bool ga = bool(std::getline(x, la)), gb = bool(std::getline(y, lb));
    if (!ga && !gb) return "";
    if (ga != gb || la != lb)
      return "line " + std::to_string(n) + ": " + (ga ? la : "(end)") + " | " + (gb ? lb : "(end)");
  }
}

// the cycle: a checkpoint, the summary and how to continue, exit 130; --resume then finishes the
// cycle with the summary (wall times aside), time series, peak test and stress profile of the run
// that was not interrupted. A slow contraction (SC and TAC ~80k steps, ~2 s) keeps the cycle
// running long enough to be interrupted in it.
TEST(Interrupt, DemCycleWritesACheckpointAndResumesToTheUninterruptedCycle) {
  TinyScene t = MakeTiny("dem_cycle_resume");
  // (the oscillation scaled to the 6 mm cone, as scenes/liggghts_cycle.toml: periods of 8 ms)
  const std::string cycle = t.base + " --stage cycle --set ip.install=wished_in_place --set cycle.advance_max=0.3"
                                     " --set cycle.contraction_velocity=0.005 --set cycle.oscillation_velocity=0.05"
                                     " --set cycle.oscillation_left=0.002 --set cycle.oscillation_right=0.004"
                                     " --set cycle.oscillation_back=0.002";
  // the bed's and the installed probe's caches first: both runs below take them from there
  auto fill = Burrow(t.base + " --stage se --set ip.install=wished_in_place --out " + (t.dir / "se").string());
  ASSERT_EQ(fill.status, 0) << fill.err;
  const fs::path whole = t.dir / "whole", out = t.dir / "cycle", ckpt = out / "checkpoint_cycle.bed";
  auto uninterrupted = Burrow(cycle + " --out " + whole.string());
  ASSERT_EQ(uninterrupted.status, 0) << uninterrupted.err;

  Background run(cycle + " --out " + out.string(), t.dir);
  ASSERT_TRUE(run.WaitFor("cycle: SE")) << run.err();
  run.Signal(SIGINT);
  EXPECT_EQ(run.Wait(), kExitInterrupted) << run.err();
  const std::string err = run.err();
  EXPECT_NE(err.find("dem: interrupted in the cycle; checkpoint " + ckpt.string()), std::string::npos) << err;
  EXPECT_NE(err.find("dem: continue with: burrow dem " + t.scene.string() + " --stage cycle"), std::string::npos)
      << err;
  ASSERT_TRUE(fs::exists(ckpt)) << err;
  auto j = ReadJson(out / "summary.json");
  EXPECT_EQ(j["status"], "interrupted") << j.dump(1);
  EXPECT_NE(j["message"].get<std::string>().find("interrupted (SIGINT/SIGTERM) in "), std::string::npos)
      << j["message"];
  // without --resume the checkpoint is kept and the run refused
  auto refused = Burrow(cycle + " --out " + out.string());
  EXPECT_EQ(refused.status, 2);
  EXPECT_NE(refused.err.find("dem: " + ckpt.string() + " exists (an interrupted run): continue it with --resume"),
            std::string::npos)
      << refused.err;

  auto resumed = Burrow(cycle + " --resume --out " + out.string());
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("dem: resuming the cycle from " + ckpt.string()), std::string::npos) << resumed.err;
  EXPECT_FALSE(fs::exists(ckpt));
  const nlohmann::json a = WithoutWallTimes(ReadJson(whole / "summary.json")),
                       b = WithoutWallTimes(ReadJson(out / "summary.json"));
  EXPECT_TRUE(a == b) << "resumed against uninterrupted: " << nlohmann::json::diff(a, b).dump().substr(0, 2000);
  for (const char* f : {"timeseries.csv", "peak_test.csv", "stress_profile.csv"})
    EXPECT_EQ(FirstDifferentLine(ReadAll(whole / f), ReadAll(out / f)), "") << f;
  fs::remove_all(t.dir);
}

TEST(Interrupt, SweepWritesTheFinishedPointsAndExits130) {
  fs::path dir = TempDir("sweep");
  const fs::path out = dir / "out";
  // 2000 Sobol points: several seconds of work
  Background run("sweep scenes/sweep_design.toml --no-plots --out " + out.string(), dir);
  ASSERT_TRUE(run.WaitFor("to run")) << run.err();
  run.Signal(SIGINT);
  EXPECT_EQ(run.Wait(), kExitInterrupted) << run.err();
  auto j = ReadJson(out / "summary.json");
  EXPECT_EQ(j["status"], "interrupted") << j.dump(1);
  EXPECT_LT(j["done"].get<long>(), j["points"].get<long>());
  EXPECT_TRUE(fs::exists(out / "results.csv"));
  // and it resumes to the end
  auto resumed = Burrow("sweep scenes/sweep_design.toml --no-plots --resume --out " + out.string());
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(ReadJson(out / "summary.json")["status"], "ok");
  fs::remove_all(dir);
}

TEST(Interrupt, CalibrateWritesTheBestPointSoFarAndExits130) {
  fs::path dir = TempDir("calibrate");
  const fs::path out = dir / "out";
  Background run("calibrate calibration/paper.toml --no-plots --out " + out.string(), dir);
  ASSERT_TRUE(run.WaitFor("evaluations, best objective")) << run.err();
  // twice, as `timeout -s INT` sends it (to the process, then to its process group): one request
  run.Signal(SIGINT);
  run.Signal(SIGINT);
  EXPECT_EQ(run.Wait(), kExitInterrupted) << run.err();
  auto j = ReadJson(out / "calibration.json");
  EXPECT_EQ(j["status"], "interrupted") << j.dump(1);
  EXPECT_TRUE(j["interrupted"].get<bool>());
  EXPECT_LE(j["objective_after"].get<double>(), j["objective_before"].get<double>());
  // the best point so far is a parameter file the model runs with
  auto run_best = Burrow("run scenes/paper.toml --stage inputs --params " + (out / "parameters.toml").string());
  EXPECT_EQ(run_best.status, 0) << run_best.err;
  fs::remove_all(dir);
}

}  // namespace
