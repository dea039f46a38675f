#include "rom/cone.h"

#include <gtest/gtest.h>
#include <cmath>

#include "common/scene.h"
#include "common/soil_state.h"

namespace burrow::rom {
namespace {

constexpr double kDeg = M_PI / 180.0;

SoilState State(double p0, double G, double phi_deg, double psi_deg) {
  SoilState s;
  s.p0 = p0;
  s.G = G;
  s.sigma_v = p0;
  s.sigma_h = p0;
  s.K0 = 1.0;
  s.strength.phi = phi_deg * kDeg;
  s.strength.psi = psi_deg * kDeg;
  return s;
}

TEST(Cone, PrandtlBearingFactorIsTheTabulatedNq) {
  // Prandtl-Reissner N_q as tabulated (e.g. Vesic 1973, Das, Principles of Foundation Engineering)
  EXPECT_NEAR(PrandtlBearingFactor(30.0 * kDeg), 18.40, 0.01);
  EXPECT_NEAR(PrandtlBearingFactor(35.0 * kDeg), 33.30, 0.01);
  EXPECT_NEAR(PrandtlBearingFactor(40.0 * kDeg), 64.20, 0.01);
}

TEST(Cone, MethodsFromTheSphericalLimitPressure) {
  SoilState st = State(50e3, 50e6, 40, 10);
  double plim = SphericalLimitPressure(st, 0.25);
  ConeSpec yu{30 * kDeg, 0.35, 0.25, ConeMethod::YuMitchell};
  EXPECT_NEAR(ConeResistance(yu, st), plim * (1 + 0.35 / std::tan(30 * kDeg)), 1e-9 * plim);
  ConeSpec yh{30 * kDeg, 0.35, 0.25, ConeMethod::YasufukuHyde};
  EXPECT_NEAR(ConeResistance(yh, st), plim / (1 - std::sin(40 * kDeg)), 1e-9 * plim);
  EXPECT_EQ(ParseConeMethod("vesic"), ConeMethod::Vesic);
}

TEST(Cone, VesicAndCavityMethodsAgreeInMagnitude) {
  // two independent routes from cavity expansion to the cone: Vesic's closed form and the
  // Yu & Houlsby spherical limit pressure; they differ in detail, not in order of magnitude
  for (double phi : {30.0, 35.0, 40.0, 45.0}) {
    for (double Ir : {50.0, 200.0, 500.0}) {
      double p0 = 100e3;
      SoilState st = State(p0, Ir * p0 * std::tan(phi * kDeg), phi, phi - 30.0 > 0 ? (phi - 30.0) / 0.8 : 0.0);
      double v = ConeResistance({30 * kDeg, 0.35, 0.25, ConeMethod::Vesic}, st);
      double y = ConeResistance({30 * kDeg, 0.35, 0.25, ConeMethod::YuMitchell}, st);
      EXPECT_GT(y / v, 0.33) << phi << " " << Ir;
      EXPECT_LT(y / v, 3.0) << phi << " " << Ir;
    }
  }
}

TEST(Cone, CrossCheckAgainstBaldiCorrelation) {
  // Baldi et al. (1986) calibration-chamber correlation for NC silica sand at D_r = 0.6 .. 0.9
  // against the Yu-Mitchell cone with Bolton strength and a sand-like G (G_ref 100 MPa at
  // 100 kPa, n_G = 0.5): agreement within a factor of 2 over sigma_v = 50 .. 400 kPa, the
  // correlation's range. The correlation's own scatter is about +-30 %.
  Scene s = DefaultScene();
  s.soil.strength = "bolton";
  s.soil.phi_cv = 33.0 * kDeg;
  s.soil.G_ref = 100e6;
  s.soil.n_G = 0.5;
  s.soil.K0_model = "given";
  s.soil.K0 = 0.45;
  for (double Dr : {0.6, 0.75, 0.9}) {
    s.soil.relative_density = Dr;
    for (double sv : {50e3, 100e3, 200e3, 400e3}) {
      double rho_g = 1600.0 * 9.81;
      SoilState st = SoilStateAt(s.soil, GravityFromN(1.0), sv / rho_g);
      double qc = ConeResistance({30 * kDeg, 0.35, s.soil.poisson, ConeMethod::YuMitchell}, st);
      double baldi = BaldiConeResistance(st.sigma_v, Dr);
      EXPECT_GT(qc / baldi, 0.5) << Dr << " " << sv;
      EXPECT_LT(qc / baldi, 2.0) << Dr << " " << sv;
    }
  }
}

}  // namespace
}  // namespace burrow::rom
