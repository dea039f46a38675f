#include "rom/penetration.h"

#include <gtest/gtest.h>
#include <cmath>

#include "common/scene.h"
#include "rom/cone.h"

namespace burrow::rom {
namespace {

TEST(Penetration, ForcesGrowWithDepth) {
  Scene s = DefaultScene();
  auto curve = PenetrationCurve(s, 34);
  ASSERT_EQ(curve.size(), 34u);
  for (size_t i = 1; i < curve.size(); ++i) {
    EXPECT_GT(curve[i].Q_T(), curve[i - 1].Q_T()) << curve[i].z;
    EXPECT_GE(curve[i].Q_S(), curve[i - 1].Q_S()) << curve[i].z;
  }
  EXPECT_GT(curve.back().Q_S(), 0.0);
  // the shaft is above ground until the cone is one probe-tail length deep
  EXPECT_EQ(curve.front().F_shaft, 0.0);
  EXPECT_EQ(curve.front().F_bot, 0.0);
}

TEST(Penetration, PrandtlCapIsTheBearingFactorOfTheConesPhi) {
  // cone_wedge_model = prandtl caps q_c as cone_wedge_factor = N_q(phi) does, phi at the cone's depth
  Scene s = DefaultScene();
  s.soil.strength = "constant";
  s.soil.phi = 39.3 * M_PI / 180.0;
  s.rom.cone_wedge_model = "prandtl";
  const PenetrationForces prandtl = PenetrationAt(s, 0.3);
  s.rom.cone_wedge_model = "factor";
  s.rom.cone_wedge_factor = PrandtlBearingFactor(s.soil.phi);
  const PenetrationForces factor = PenetrationAt(s, 0.3);
  EXPECT_EQ(prandtl.q_c, factor.q_c);
  s.rom.cone_wedge_factor = 5000.0;  // uncapped: the cavity's q_c is above the cap
  EXPECT_GT(PenetrationAt(s, 0.3).q_c, prandtl.q_c);
}

TEST(Penetration, ExactGravityScalingWhenStiffnessIsProportionalToStress) {
  Scene a = DefaultScene();
  a.soil.n_G = 1.0;
  for (double N : {1.0 / 6.0, 1.0 / 3.0, 5.0, 10.0, 15.0}) {
    Scene b = a;
    b.gravity = GravityFromN(N);
    PenetrationForces fa = PenetrationAt(a, 0.34), fb = PenetrationAt(b, 0.34);
    EXPECT_NEAR(fb.Q_T() / fa.Q_T(), N, 1e-9 * N);
    EXPECT_NEAR(fb.Q_S() / fa.Q_S(), N, 1e-9 * N);
  }
}

TEST(Penetration, RigidityMakesNormalisedResistanceFallWithGravity) {
  // n_G < 1: G / p0 ~ N^(n_G - 1) falls with gravity, and so does Q_T / N
  Scene s = DefaultScene();
  double prev = INFINITY;
  for (double N : {1.0 / 6.0, 1.0, 15.0}) {
    s.gravity = GravityFromN(N);
    double q = PenetrationAt(s, 0.34).Q_T() / N;
    EXPECT_LT(q, prev) << N;
    prev = q;
  }
}

}  // namespace
}  // namespace burrow::rom
