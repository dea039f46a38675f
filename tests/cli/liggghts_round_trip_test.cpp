// The round trip to LIGGGHTS (docs/liggghts.md): burrow's DEM settles the tiny bed of
// scenes/liggghts_ip.toml and pushes the cone 25 mm into it; the same settled bed is exported as a
// LIGGGHTS deck, run with mpirun -np 2 (14,412 steps), imported, and the cone force compared with
// burrow's within the bands below. About 2 minutes on 2 cores; left out of the sanitizer stage
// (label asan_slow: the DEM settling under ASan alone takes minutes). Skipped, with a message, only
// when liggghts or mpirun is absent.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "burrow_process.h"
#include "liggghts_run.h"

namespace {

namespace fs = std::filesystem;
using burrow_test::Burrow;

struct Curve {
  std::vector<double> depth, Q_T;
};

// depth_m,Q_T_N,... as burrow dem and burrow import liggghts --csv write it
Curve ReadCurve(const fs::path& csv) {
  Curve c;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    double d, q;
    if (std::sscanf(line.c_str(), "%lf,%lf", &d, &q) == 2) c.depth.push_back(d), c.Q_T.push_back(q);
  }
  return c;
}

// [N] mean Q_T over the samples with depth in [a, b)
double MeanForce(const Curve& c, double a, double b) {
  double s = 0.0;
  int n = 0;
  for (size_t k = 0; k < c.depth.size(); ++k)
    if (c.depth[k] >= a && c.depth[k] < b) s += c.Q_T[k], ++n;
  return n > 0 ? s / n : NAN;
}

TEST(LiggghtsRoundTrip, ConeForceAgreesWithBurrowsDem) {
  if (!burrow_test::LiggghtsAvailable())
    GTEST_SKIP() << "liggghts or mpirun not found (Debian packages liggghts, openmpi-bin; scripts/install-deps.sh)";
  setenv("OMP_WAIT_POLICY", "passive", 1);  // one thread, no spinning on a shared machine (docs/dem.md)
  fs::path dir = burrow_test::LiggghtsTempDir("round_trip");
  fs::create_directories(dir);
  const fs::path cache = dir / "cache", own = dir / "burrow", deck = dir / "deck";

  // burrow's DEM: settle (cached in the test's folder) and push the cone in
  auto b = Burrow("dem scenes/liggghts_ip.toml --stage ip --threads 1 --no-plots --cache-dir " + cache.string() +
                  " --out " + own.string() + " --json " + (own / "summary.json").string());
  ASSERT_EQ(b.status, 0) << b.err;
  auto bj = nlohmann::json::parse(std::ifstream(own / "summary.json"));
  const std::string bed = bj["bed"]["cache_file"];

  // the same bed as a LIGGGHTS deck
  auto e = Burrow("export liggghts scenes/liggghts_ip.toml --bed " + bed + " --out " + deck.string());
  ASSERT_EQ(e.status, 0) << e.err;
  auto m = nlohmann::json::parse(std::ifstream(deck / "deck.json"));
  EXPECT_EQ(m["bed"], "burrow");
  EXPECT_EQ(m["particles"], bj["bed"]["particles"]);
  EXPECT_DOUBLE_EQ(m["surface"].get<double>(), bj["ip"]["surface_height"].get<double>());
  EXPECT_DOUBLE_EQ(m["dt"].get<double>(), bj["bed"]["dt"].get<double>());

  ASSERT_EQ(burrow_test::RunLiggghts(deck), 0) << "see " << (deck / "mpirun.out") << " and log.liggghts";
  auto i = Burrow("import liggghts " + deck.string() + " --json " + (deck / "summary.json").string() + " --csv " +
                  (deck / "ip.csv").string());
  ASSERT_EQ(i.status, 0) << i.err;
  auto lj = nlohmann::json::parse(std::ifstream(deck / "summary.json"));
  EXPECT_EQ(lj["engine"], "liggghts");
  EXPECT_EQ(lj["status"], "ok");
  EXPECT_EQ(lj["solver"]["ranks"], 2);
  EXPECT_EQ(lj["solver"]["particles"], bj["bed"]["particles"]);  // no grain lost
  const double depth = bj["ip"]["depth"];
  EXPECT_NEAR(lj["ip"]["depth"].get<double>(), depth, 2e-4);  // the last window ends within its travel

  // The comparison. The work of the push (the mean force over the 25 mm) is the least noisy measure:
  // three burrow beds of different seeds gave 0.0454-0.0457 J, small perturbations of one run (96
  // mesh sectors, the bed's tangential history kept) move it by 4-9 %. The mean Q_T over each half
  // of the depth fluctuates more (force chains through a few grains under a 12 mm cone): up to 15 %
  // between the seeds. Both engines start from the same grains without tangential history; faceted
  // meshes and LIGGGHTS' own tangential dashpot make them drift apart. Measured differences and the
  // bands' reasons: docs/liggghts.md.
  const double W_b = bj["ip"]["work"], W_l = lj["ip"]["work"];
  const Curve cb = ReadCurve(own / "ip.csv"), cl = ReadCurve(deck / "ip.csv");
  const double h = 0.5 * depth;
  const double b1 = MeanForce(cb, 0.0, h), l1 = MeanForce(cl, 0.0, h);
  const double b2 = MeanForce(cb, h, depth + 1e-9), l2 = MeanForce(cl, h, depth + 1e-9);
  std::printf("cone push into %s grains:       burrow | LIGGGHTS | LIGGGHTS / burrow\n",
              bj["bed"]["particles"].dump().c_str());
  std::printf("  work [J]                      %.5g | %.5g | %.3f\n", W_b, W_l, W_l / W_b);
  std::printf("  mean Q_T [N], %4.1f-%4.1f mm    %.4g | %.4g | %.3f\n", 0.0, 1e3 * h, b1, l1, l1 / b1);
  std::printf("  mean Q_T [N], %4.1f-%4.1f mm    %.4g | %.4g | %.3f\n", 1e3 * h, 1e3 * depth, b2, l2, l2 / b2);
  std::printf("  LIGGGHTS loop time %.1f s on 2 ranks\n", lj["solver"]["wall_time_s"].get<double>());
  ASSERT_GT(W_b, 0.0);
  EXPECT_NEAR(W_l / W_b, 1.0, 0.15);
  EXPECT_NEAR(l1 / b1, 1.0, 0.30);
  EXPECT_NEAR(l2 / b2, 1.0, 0.25);
  fs::remove_all(dir);
}

}  // namespace
