// Reading LIGGGHTS' output (dem_reference/liggghts_results.h): forces.txt rows, a cut-off last row
// dropped, malformed rows named; the log's notes, errors and loop times; the IP curve and the works
// from the samples (W = sum fz v N dt: exact for a constant force).
#include "dem_reference/liggghts_results.h"

#include <gtest/gtest.h>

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

}  // namespace
