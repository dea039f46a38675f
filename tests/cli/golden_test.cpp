// Golden summaries (golden.h): what users see from `burrow paper`, `burrow run` at 1/6, 1 and
// 15 g, and a three-cycle run must not change when the code is restructured.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <unistd.h>

#include "burrow_process.h"
#include "golden.h"

namespace {

namespace fs = std::filesystem;
using burrow_test::Burrow;
using burrow_test::ExpectGolden;

fs::path TempDir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("burrow_golden_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

nlohmann::json RunJson(const std::string& args) {
  auto r = Burrow(args + " --json -");
  EXPECT_EQ(r.status, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

TEST(Golden, RunAtThreeGravitiesWithTheShippedParameters) {
  for (const char* N : {"1/6", "1", "15"}) {
    auto j = RunJson(std::string("run scenes/paper.toml --params data/calibrated/wang2024.toml --set gravity.N=") + N);
    std::string name = std::string("run_N") + (std::string(N) == "1/6" ? "1_6" : N) + ".json";
    ExpectGolden(j, name);
  }
}

TEST(Golden, ThreeCycleRun) {
  auto j = RunJson("run scenes/paper.toml --params data/calibrated/wang2024.toml --set gravity.body=mars --set cycle.cycles=3");
  ExpectGolden(j, "run_mars_3cycles.json");
}

TEST(Golden, PaperSummary) {
  const fs::path out = TempDir("paper");
  auto r = Burrow("paper --no-plots --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(out / "summary.json");
  ExpectGolden(nlohmann::json::parse(in), "paper_summary.json");
  fs::remove_all(out);
}

}  // namespace
