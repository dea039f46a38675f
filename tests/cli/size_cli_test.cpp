// burrow size as a user runs it: the design it writes is rerun with burrow run and every limit holds
// on every stage of every cycle; NO DESIGN exits 3 with the reason; bad flags exit 2 with one line.
// Small depths and budgets keep each test to a few seconds.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "burrow_process.h"

namespace {

using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;
using burrow_test::Burrow;
using burrow_test::Result;

fs::path TempDir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("burrow_size_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  return d;
}

nlohmann::json ReadJson(const fs::path& p) {
  std::ifstream f(p);
  return nlohmann::json::parse(f);
}

const char* kFast = " --evaluations 120 --local-evaluations 40";

// sizes, reruns DIR/design.toml with burrow run, checks every limit on every stage of every cycle
void SizeAndRerun(const std::string& gravity, double depth, double max_force, const std::string& more,
                  const std::string& expect_read) {
  fs::path dir = TempDir(gravity.substr(0, 4) == "3.71" ? "mars" : gravity);
  char args[512];
  std::snprintf(args, sizeof args, "size --gravity %s --depth %g --max-force %g%s%s --out %s", gravity.c_str(), depth,
                max_force, more.c_str(), kFast, dir.string().c_str());
  Result r = Burrow(args);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr(expect_read));
  EXPECT_THAT(r.out, HasSubstr("search box: shaft_diameter"));
  EXPECT_THAT(r.out, HasSubstr("starts"));  // the convergence line: agree, or NOT converged with both values
  ASSERT_TRUE(fs::exists(dir / "design.toml"));
  ASSERT_TRUE(fs::exists(dir / "verification.json"));
  ASSERT_TRUE(fs::exists(dir / "sizing.json"));
  nlohmann::json sizing = ReadJson(dir / "sizing.json");
  EXPECT_TRUE(sizing["feasible"].get<bool>());
  EXPECT_EQ(sizing["box"].size(), 4u);
  EXPECT_EQ(sizing["convergence"]["starts"].size(), 2u);
  EXPECT_FALSE(sizing["limited_by"].get<std::string>().empty());

  Result run = Burrow("run " + (dir / "design.toml").string() + " --json -");
  ASSERT_EQ(run.status, 0) << run.err;
  nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_GE(j["depth_reached"].get<double>(), depth);
  double F = 0;
  for (const auto& st : j["stages"]) {
    EXPECT_LE(st["F_S_r_end"].get<double>(), max_force) << st["name"] << " of cycle " << st["cycle"];
    EXPECT_LE(st["F_Tcyl_r_end"].get<double>(), max_force) << st["name"] << " of cycle " << st["cycle"];
    F = std::max({F, st["F_S_r_end"].get<double>(), st["F_Tcyl_r_end"].get<double>()});
  }
  // the rerun is the verification run: the same forces, energy and cycles
  EXPECT_DOUBLE_EQ(F, std::max(sizing["run"]["F_shaft_max"].get<double>(), sizing["run"]["F_tip_max"].get<double>()));
  EXPECT_DOUBLE_EQ(j["work"]["W_tot"].get<double>(), sizing["run"]["energy"].get<double>());
  EXPECT_EQ(j["cycles_completed"].get<int>(), sizing["run"]["cycles"].get<int>());
  nlohmann::json v = ReadJson(dir / "verification.json");
  EXPECT_DOUBLE_EQ(v["work"]["W_tot"].get<double>(), j["work"]["W_tot"].get<double>());
  for (const auto& c : sizing["constraints"]) EXPECT_GE(c["margin"].get<double>(), 0.0) << c["name"];
  fs::remove_all(dir);
}

TEST(SizeCli, MoonDesignRerunHoldsEveryLimitOnEveryCycle) {
  SizeAndRerun("moon", 0.5, 400, " --max-diameter 0.06 --objective cycles", "read as body moon");
}

TEST(SizeCli, MarsDesignRerunHoldsEveryLimitOnEveryCycle) {
  SizeAndRerun("3.71m/s2", 0.45, 900, " --energy 400", "g = 3.71 m/s2");
}

TEST(SizeCli, NoDesignExits3WithTheReason) {
  fs::path dir = TempDir("nodesign");
  Result r = Burrow("size --gravity mars --depth 0.45 --max-force 1 --evaluations 60 --local-evaluations 10 --out " +
                    dir.string());
  EXPECT_EQ(r.status, 3) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("NO DESIGN: max_force cannot be met"));
  EXPECT_THAT(r.out, HasSubstr("over the limit of 1 N by"));
  EXPECT_THAT(r.out, Not(HasSubstr("-100")));
  EXPECT_FALSE(fs::exists(dir / "design.toml"));
  ASSERT_TRUE(fs::exists(dir / "sizing.json"));
  EXPECT_FALSE(ReadJson(dir / "sizing.json")["feasible"].get<bool>());
  // JSON on stdout: the reason on stderr, the same exit status
  Result j = Burrow("size --gravity mars --depth 0.45 --max-force 1 --evaluations 60 --local-evaluations 10 --json -");
  EXPECT_EQ(j.status, 3);
  EXPECT_FALSE(nlohmann::json::parse(j.out)["feasible"].get<bool>());
  EXPECT_THAT(j.err, HasSubstr("NO DESIGN: max_force"));
  fs::remove_all(dir);
}

TEST(SizeCli, ConfidenceChecksTheLimitsAtTheUpperBounds) {
  fs::path dir = TempDir("confidence");
  Result r = Burrow(std::string("size --gravity moon --depth 0.5 --max-force 400 --max-diameter 0.06 --objective cycles") +
                    kFast + " --confidence 0.95 --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("checked at the upper bounds of the one-sided 95 % prediction intervals"));
  EXPECT_THAT(r.out, HasSubstr("+/-"));
  EXPECT_THAT(r.out, HasSubstr("margin at the upper bound"));
  EXPECT_THAT(r.out, HasSubstr("assumes: linearised"));
  EXPECT_THAT(r.out, HasSubstr("assumes: the calibration's residual spread stands for the model error"));
  nlohmann::json j = ReadJson(dir / "sizing.json");
  ASSERT_TRUE(j["uncertainty"].is_object());
  EXPECT_TRUE(j["uncertainty"]["used_for_limits"].get<bool>());
  EXPECT_DOUBLE_EQ(j["uncertainty"]["confidence"].get<double>(), 0.95);
  EXPECT_EQ(j["uncertainty"]["quantities"].size(), 5u);
  for (const auto& c : j["constraints"]) {
    if (c["name"] == "depth") continue;
    ASSERT_TRUE(c.contains("upper")) << c["name"];
    EXPECT_LE(c["upper"].get<double>(), c["limit"].get<double>()) << c["name"];
    EXPECT_GE(c["margin_upper"].get<double>(), 0.0) << c["name"];
  }
  fs::remove_all(dir);
  // without --confidence the shipped set's intervals are reported, not used
  Result plain = Burrow(std::string("size --gravity moon --depth 0.5 --max-force 400 --objective cycles") + kFast +
                        " --json -");
  ASSERT_EQ(plain.status, 0) << plain.err;
  nlohmann::json p = nlohmann::json::parse(plain.out);
  ASSERT_TRUE(p["uncertainty"].is_object());
  EXPECT_FALSE(p["uncertainty"]["used_for_limits"].get<bool>());
}

TEST(SizeCli, BadConfidenceIsRefusedWithOneLine) {
  fs::path dir = TempDir("badconf");
  for (const char* text : {"0", "1", "1.5", "-0.2", "abc", "0.9x"}) {
    const std::string P = text;
    Result r = Burrow("size --gravity moon --depth 0.5 --max-force 400 --confidence " + P + " --out " + dir.string());
    EXPECT_EQ(r.status, 2) << P << r.err;
    EXPECT_TRUE(r.out.empty()) << P;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr("--confidence")) << P;
    EXPECT_THAT(r.err, HasSubstr("(0, 1)")) << P;
    EXPECT_FALSE(fs::exists(dir)) << P;
  }
  // parameters without a known calibration: a confidence cannot be used
  Result none = Burrow("size --gravity moon --depth 0.5 --params data/calibrated/dem_cycle.toml --confidence 0.9");
  EXPECT_EQ(none.status, 2);
  EXPECT_THAT(none.err, HasSubstr("--calibration FILE"));
}

TEST(SizeCli, BadBoxIsRefusedWithOneLine) {
  fs::path dir = TempDir("badbox");
  for (const char* text : {"shaft_diamter=0.01:0.1", "shaft_length=0.3:0.2", "target_fraction=0.5:1.5",
                           "ER_S_max=x:0.3"}) {
    const std::string box = text;
    Result r = Burrow("size --gravity moon --depth 0.5 --box " + box + " --out " + dir.string());
    EXPECT_EQ(r.status, 2) << box;
    EXPECT_TRUE(r.out.empty()) << box;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr("--box")) << box;
    EXPECT_FALSE(fs::exists(dir)) << box;
  }
  Result r = Burrow("size --gravity moon --depth 0.5 --box shaft_diamter=0.01:0.1");
  EXPECT_THAT(r.err, HasSubstr("allowed: shaft_diameter, shaft_length, target_fraction, ER_S_max"));
}

TEST(SizeCli, GravityIsRequiredAndReadInEveryForm) {
  Result none = Burrow("size --depth 0.5");
  EXPECT_EQ(none.status, 2);
  EXPECT_THAT(none.err, HasSubstr("--gravity is missing"));
  Result bad = Burrow("size --gravity jupyter --depth 0.5");
  EXPECT_EQ(bad.status, 2);
  EXPECT_THAT(bad.err, HasSubstr("unknown body"));
  Result depth = Burrow("size --gravity mars --depth 0.1");
  EXPECT_EQ(depth.status, 2);
  EXPECT_THAT(depth.err, HasSubstr("--depth = 0.1 m: must exceed"));
  // 1/6 as a multiple of g, read back in the report (tiny budget: only the parsing is checked)
  Result frac = Burrow("size --gravity 1/6 --depth 0.4 --max-force 2000 --evaluations 10 --local-evaluations 0 --starts 1");
  EXPECT_THAT(frac.out, HasSubstr("--gravity 1/6 read as a number: g = 1.635 m/s2, N = 0.1667"));
}

}  // namespace
