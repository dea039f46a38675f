#include "rom/anchor.h"

#include <gtest/gtest.h>
#include <cmath>
#include <random>

#include "common/scene.h"
#include "common/soil_state.h"
#include "rom/probe_geometry.h"

namespace burrow::rom {
namespace {

AnchorCurve ShaftAt(const Scene& s) {
  ProbeGeometry g = MakeProbeGeometry(s.probe);
  PartDepths d = DepthsClosed(g, s.ip.depth);
  return AnchorCurve(s, AnchorKind::Shaft, d.shaft_top, d.shaft_bot, g.R_S, 0.65);
}

TEST(AnchorCurve, StartsAtTheInSituForceAndIncreases) {
  Scene s = DefaultScene();
  AnchorCurve a = ShaftAt(s);
  double F0 = 0.0;
  for (const auto& pt : a.points()) F0 += pt.weight * 2 * M_PI * a.a0() * pt.p0 * 1.0;
  // at ER = 0 the smooth minimum with the (much larger) wedge cap is within 0.1 % of p0
  EXPECT_NEAR(a.Force(0.0) / F0, 1.0, 1e-3);
  double prev = a.Force(0.0);
  for (double er = 1e-6; er < 0.65; er *= 1.3) {
    double f = a.Force(er);
    EXPECT_GT(f, prev) << er;
    prev = f;
  }
}

TEST(AnchorCurve, TableMatchesExactEvaluation) {
  // the Steffen table against the full cavity solution at random expansions
  for (double N : {1.0 / 6.0, 1.0, 15.0}) {
    Scene s = DefaultScene();
    s.gravity = GravityFromN(N);
    AnchorCurve a = ShaftAt(s);
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> logER(std::log(1e-6), std::log(0.65));
    double worst = 0.0;
    for (int i = 0; i < 200; ++i) {
      double er = std::exp(logER(rng));
      worst = std::max(worst, std::abs(a.Force(er) / a.ForceExact(er) - 1.0));
    }
    EXPECT_LT(worst, 2e-3) << "N = " << N;
    for (double er : {1e-4, 0.01, 0.18, 0.5}) EXPECT_NEAR(a.Expansion(a.Force(er)) / er, 1.0, 1e-3);
  }
}

TEST(AnchorCurve, WedgeCapBindsAtLowGravity) {
  // the cavity response relative to the wedge cap: low gravity (stiffer soil relative to its
  // stress) is capped more strongly than high gravity (docs/model.md, sec. 3)
  auto capped_share = [](double N) {
    Scene s = DefaultScene();
    s.gravity = GravityFromN(N);
    AnchorCurve a = ShaftAt(s);
    Scene nocap = s;
    nocap.rom.wedge_factor = 1000.0;
    AnchorCurve b = ShaftAt(nocap);
    return a.Force(0.3) / b.Force(0.3);
  };
  double low = capped_share(1.0 / 6.0), high = capped_share(15.0);
  EXPECT_LT(low, high);
  EXPECT_LE(high, 1.0);
  // a hard cap: with m large, p never exceeds N_w sigma_v
  Scene s = DefaultScene();
  s.rom.wedge_factor = 2.0;
  s.rom.wedge_sharpness = 50.0;
  AnchorCurve a = ShaftAt(s);
  double cap = 0.0;
  for (const auto& pt : a.points()) cap += pt.weight * 2 * M_PI * a.a0() * 1.5 * pt.p_w;
  EXPECT_LE(a.Force(0.5), cap * 1.0001);
}

TEST(AnchorCurve, ExactScalingWithGravityWhenStiffnessIsProportionalToStress) {
  // n_G = 1: G / p0 is the same at every gravity, so F(ER) scales exactly with N (Table 2)
  Scene a = DefaultScene(), b = DefaultScene();
  a.soil.n_G = b.soil.n_G = 1.0;
  b.gravity = GravityFromN(7.0);
  AnchorCurve ca = ShaftAt(a), cb = ShaftAt(b);
  for (double er : {0.0, 1e-3, 0.1, 0.4}) EXPECT_NEAR(cb.Force(er) / ca.Force(er), 7.0, 7.0 * 1e-9) << er;
}

// the closed form against the superposition it stands for, summed numerically: point dilatation
// centres (u = C x / rho^3, sigma = 2 G C (I / rho^3 - 3 x x / rho^5)) along the tip anchor's axis,
// the wall's pressure change -sigma_rr - 2 G u_r / r at each height of the held shaft
TEST(TipShaftUnloading, ClosedFormIsTheSumOfTheSourcesOverTheShaft) {
  const double G = 2e6, a = 0.0178, h_T = 0.0356, r = 0.0187, h_S = 0.178;
  for (double gap : {0.0, 0.0356, 0.0712, 0.2}) {
    const int n_src = 400, n_s = 2000;
    const double q = a / 2.0;  // per unit u_T and length
    double F = 0.0;            // [N per m of u_T] the force lost
    for (int j = 0; j < n_s; ++j) {
      const double s = gap + (j + 0.5) * h_S / n_s;  // height above the tip anchor's top
      double sigma_rr = 0.0, u_r = 0.0;
      for (int i = 0; i < n_src; ++i) {
        const double dz = (i + 0.5) * h_T / n_src;  // source depth below the top
        const double C = q * h_T / n_src, v = s + dz, rho2 = r * r + v * v, rho = std::sqrt(rho2);
        u_r += C * r / (rho2 * rho);
        sigma_rr += 2.0 * G * C * (1.0 / (rho2 * rho) - 3.0 * r * r / (rho2 * rho2 * rho));
      }
      const double dp = -sigma_rr - 2.0 * G * u_r / r;  // compression positive
      F -= 2.0 * M_PI * r * dp * h_S / n_s;
    }
    const double k = TipShaftUnloadingStiffness(G, a, h_T, r, h_S, gap);
    EXPECT_NEAR(k, F, 1e-4 * F) << "gap " << gap;
    EXPECT_GT(k, 0.0);
  }
  // farther from the tip anchor, less relief; proportional to G
  EXPECT_LT(TipShaftUnloadingStiffness(G, a, h_T, r, h_S, 0.1), TipShaftUnloadingStiffness(G, a, h_T, r, h_S, 0.05));
  EXPECT_NEAR(TipShaftUnloadingStiffness(2 * G, a, h_T, r, h_S, 0.05), 2 * TipShaftUnloadingStiffness(G, a, h_T, r, h_S, 0.05),
              1e-12 * TipShaftUnloadingStiffness(G, a, h_T, r, h_S, 0.05));
}

}  // namespace
TEST(AnchorCurve, WedgeMobilisesWithTheWallMovement) {
  // delta_w > 0: the response above p0 grows as tanh(2 u / (delta_w h)); the curve starts where
  // the instant one starts, stays below it, and joins it once the wall has moved a few u_w; the
  // table still matches the exact evaluation
  for (double N : {1.0, 15.0}) {
    Scene s = DefaultScene();
    s.gravity = GravityFromN(N);
    s.rom.wedge_model = "brinch_hansen";
    const AnchorCurve instant = ShaftAt(s);
    s.rom.wedge_mobilisation = 0.02;
    const AnchorCurve mob = ShaftAt(s);
    EXPECT_NEAR(mob.Force(0.0), instant.Force(0.0), 1e-3 * instant.Force(0.0));  // p0 (the smooth minimum's 0.1 %)
    const double u_w = 0.02 * (mob.points().back().z - mob.points().front().z);  // < the anchor's length
    double prev = mob.Force(0.0);
    for (double er = 1e-4; er < 0.65; er *= 1.2) {
      EXPECT_LE(mob.Force(er), instant.Force(er) * (1 + 1e-3)) << er;  // (the tables' interpolation)
      EXPECT_GT(mob.Force(er), prev) << er;
      prev = mob.Force(er);
      EXPECT_NEAR(mob.Force(er) / mob.ForceExact(er), 1.0, 3e-3) << er;
    }
    EXPECT_LT(mob.Force(0.3 * u_w / mob.a0()), 0.9 * instant.Force(0.3 * u_w / mob.a0())) << N;
    EXPECT_NEAR(mob.Force(0.6) / instant.Force(0.6), 1.0, 1e-3) << N;  // tanh(2 u / u_w) = 1 there
  }
}

}  // namespace burrow::rom
