// Tests of the Yu-Houlsby cavity expansion model (src/rom/cavity.h, docs/cavity.md).
#include "rom/cavity.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_roots.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "common/error.h"

namespace burrow {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

CavitySoil Soil(double phi_deg, double psi_deg, double G_over_p0, double nu, double c_over_p0 = 0.0,
                double p0 = 1.0) {
  return {phi_deg * kDeg, psi_deg * kDeg, c_over_p0 * p0, G_over_p0 * p0, nu, p0};
}

// ---------------------------------------------------------------------------------------------
// Independent check: the quasi-static expansion integrated numerically in Eulerian form.
//
// Nothing below uses the closed form or the model's constants (gamma, eta, xi, R_lim, the
// series): only the assumptions of Yu & Houlsby (1991) written from first principles:
//  * elastic zone r > c: small-strain Lame solution, sigma_r - p0 = B (c/r)^(1+k),
//    sigma_t - p0 = -(B/k) (c/r)^(1+k), displacement u = B c^(1+k) / (2 k G r^k);
//  * plastic zone a < r < c: equilibrium d sigma_r/dr + k (sigma_r - sigma_t)/r = 0 with the
//    Mohr-Coulomb yield sigma_r = alpha sigma_t + Y; Hooke's law for the elastic part of the
//    Eulerian strain rate (plane strain in z for the cylinder: sigma_z is intermediate and elastic,
//    so its rate is nu (rate sigma_r + rate sigma_t)); non-associated flow beta D^p_r + k D^p_t = 0.
// The plastic zone only knows r / c (its stresses are fixed by the boundary values at r = c), so
// with c as the time variable and rho = r / c the velocity v = dr/dc = w(rho) obeys an ODE in rho,
// and the cavity wall follows d ln c / d rho = 1 / (w - rho) (from a = rho c, da/dc = w(rho)).
// The limit (a/a0 -> inf) is the self-similar state w(rho*) = rho*, where p_lim = sigma_r(rho*).
// Integrated with GSL odeiv2 (rk8pd) in t = -ln rho.
struct OdeCase {
  double k, alpha, beta, Y, E, nu, p0;
  double B;       // [Pa] p1y - p0
  double delta;   // [-] u(c)/c = B / (2 k G)
  double w1;      // [-] w at rho = 1 (plastic side, see below)
};

// Hooke's law: strain increments (compression positive) from stress increments (r, t, third).
void Hooke(const OdeCase& o, double dsr, double dst, double* er, double* et) {
  const double ds3 = o.k == 1.0 ? o.nu * (dsr + dst) : dst;  // cylinder: plane strain; sphere: sigma_phi = sigma_t
  *er = (dsr - o.nu * (dst + ds3)) / o.E;
  *et = (dst - o.nu * (dsr + ds3)) / o.E;
}

OdeCase MakeOdeCase(CavityGeometry g, const CavitySoil& s) {
  OdeCase o{};
  o.k = g == CavityGeometry::Cylinder ? 1.0 : 2.0;
  o.alpha = (1 + std::sin(s.phi)) / (1 - std::sin(s.phi));
  o.beta = (1 + std::sin(s.psi)) / (1 - std::sin(s.psi));
  o.Y = 2 * s.c * std::cos(s.phi) / (1 - std::sin(s.phi));
  o.E = 2 * s.G * (1 + s.nu);
  o.nu = s.nu;
  o.p0 = s.p0;
  // yield at r = c: (p0 + B) - alpha (p0 - B/k) = Y
  o.B = (o.Y + (o.alpha - 1) * s.p0) / (1 + o.alpha / o.k);
  o.delta = o.B / (2 * o.k * s.G);
  // Boundary velocity from the plastic side. The particle now at r = c started at r0 = c - u(c) =
  // (1 - delta) c. Integrating the flow rule along a particle path with logarithmic strains gives
  // (dr/dr0)^beta (r/r0)^k = exp(-(beta e_r + k e_t)) with e the elastic strains from Hooke's law;
  // at the boundary (stresses at first yield) dr/dr0 = exp(-G1) (1 - delta)^(k/beta), G1 =
  // (beta e_r + k e_t)/beta. Differentiating c = r(r0 = (1 - delta) c) gives
  // w1 = 1 - (1 - delta)^((beta + k)/beta) exp(-G1).
  double er, et;
  Hooke(o, o.B, -o.B / o.k, &er, &et);
  const double G1 = (o.beta * er + o.k * et) / o.beta;
  o.w1 = -std::expm1((o.beta + o.k) / o.beta * std::log1p(-o.delta) - G1);  // O(delta): no 1 - (1 - ...)
  return o;
}

struct OdeParams {
  const OdeCase* o;
  bool with_c;
};

// y = {sigma_r, w, ln(c/a0)} (the last only if with_c) as functions of t = -ln(rho)
int OdeRhs(double t, const double y[], double dydt[], void* params) {
  const OdeParams& P = *static_cast<const OdeParams*>(params);
  const OdeCase& o = *P.o;
  const double rho = std::exp(-t);
  const double sr = y[0], w = y[1];
  const double st = (sr - o.Y) / o.alpha;
  const double dsr = -o.k * (sr - st) / rho;  // d sigma_r / d rho
  const double dst = dsr / o.alpha;
  double er, et;
  Hooke(o, dsr, dst, &er, &et);  // d(elastic strain)/d rho; rate = that * (w - rho) / c
  const double dw = -(o.k * w / rho + (o.beta * er + o.k * et) * (w - rho)) / o.beta;
  dydt[0] = -rho * dsr;
  dydt[1] = -rho * dw;
  if (P.with_c) dydt[2] = -rho / (w - rho);
  return GSL_SUCCESS;
}

struct OdeState {
  double sigma_r, w, ln_c, rho;
};

// Integrates from the first-yield state (rho = 1) to t; with_c = false skips ln c (singular at
// the limit). Relative error control only: w and ln c are O(delta), down to 1e-13 in stiff soils.
OdeState Integrate(const OdeCase& o, double t_end, bool with_c) {
  OdeParams params{&o, with_c};
  gsl_odeiv2_system sys{OdeRhs, nullptr, static_cast<size_t>(with_c ? 3 : 2), &params};
  gsl_odeiv2_driver* d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-4, 1e-300, 1e-13);
  double y[3] = {o.p0 + o.B, o.w1, -std::log1p(-o.delta)};  // c = a at yield, a0 = (1 - delta) a
  double t = 0;
  const int status = gsl_odeiv2_driver_apply(d, &t, t_end, y);
  gsl_odeiv2_driver_free(d);
  EXPECT_EQ(status, GSL_SUCCESS) << "odeiv2 failed at t = " << t;
  return {y[0], y[1], y[2], std::exp(-t_end)};
}

// t* = -ln(rho*) where w = rho (the self-similar limit), by GSL Brent over the ODE.
double LimitT(const OdeCase& o) {
  auto h = [&o](double t) {
    const OdeState s = Integrate(o, t, false);
    return s.w - s.rho;
  };
  double lo = 0, hi = 0.5;
  while (h(hi) < 0) {
    lo = hi;
    hi += 0.5;
    if (hi > 60) ADD_FAILURE() << "no limit state found";
    if (hi > 60) return hi;
  }
  gsl_function f{[](double t, void* p) { return (*static_cast<decltype(h)*>(p))(t); }, &h};
  gsl_root_fsolver* s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  gsl_root_fsolver_set(s, &f, lo, hi);
  double t = hi;
  for (int i = 0; i < 100; ++i) {
    gsl_root_fsolver_iterate(s);
    t = gsl_root_fsolver_root(s);
    if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 1e-13, 0) == GSL_SUCCESS)
      break;
  }
  gsl_root_fsolver_free(s);
  return t;
}

// ---------------------------------------------------------------------------------------------

TEST(Cavity, ReferenceLimitPressures) {
  // computed independently (c = 0, p0 = 1); within 0.1 %
  struct Ref {
    CavityGeometry g;
    double phi, psi, G, nu, plim;
  } refs[] = {{CavityGeometry::Cylinder, 40, 10, 500, 0.3, 28.69},
              {CavityGeometry::Sphere, 40, 10, 500, 0.3, 87.22},
              {CavityGeometry::Cylinder, 30, 0, 100, 0.2, 7.60}};  // gamma = 3: the n = gamma term
  for (const Ref& r : refs) {
    const CavityModel M = MakeCavityModel(r.g, Soil(r.phi, r.psi, r.G, r.nu));
    EXPECT_NEAR(LimitPressure(M) / r.plim, 1.0, 1e-3) << "phi " << r.phi << " k " << M.k;
  }
  // our values to 10 digits, confirmed with a 30-digit mpmath evaluation of the same series
  EXPECT_NEAR(LimitPressure(MakeCavityModel(CavityGeometry::Cylinder, Soil(40, 10, 500, 0.3))), 28.69266201, 1e-8);
  EXPECT_NEAR(LimitPressure(MakeCavityModel(CavityGeometry::Sphere, Soil(40, 10, 500, 0.3))), 87.22469048, 1e-8);
  EXPECT_NEAR(LimitPressure(MakeCavityModel(CavityGeometry::Cylinder, Soil(30, 0, 100, 0.2))), 7.596695106, 1e-8);
}

TEST(Cavity, ClosedFormConstants) {
  const CavityModel M = MakeCavityModel(CavityGeometry::Cylinder, Soil(30, 0, 100, 0.2));
  EXPECT_NEAR(M.alpha, 3.0, 1e-14);
  EXPECT_NEAR(M.beta, 1.0, 0.0);
  EXPECT_NEAR(M.gamma, 3.0, 1e-14);
  EXPECT_NEAR(M.p1y, 1.5, 1e-14);  // p0 + k (alpha - 1) p0 / (k + alpha)
  EXPECT_NEAR(FirstYieldPressure(M), 1.5, 1e-14);
  EXPECT_NEAR(M.delta, 2.0 / (2 * 4 * 100), 1e-16);
  // c = 0: p_lim / p0 = (1 + k) alpha R_lim / (k + alpha)
  EXPECT_NEAR(M.p_lim, 2 * 3 * M.R_lim / 4, 1e-13 * M.p_lim);
}

TEST(Cavity, LimitPressureMatchesIndependentOde) {
  // Grid of the brief: phi {20,30,40,50}, psi {0, phi/3, 2 phi/3, phi}, G/p0 {50, 500, 5000},
  // nu {0.1, 0.3, 0.45}, both geometries (288 soils).
  // Tolerance 1e-11 relative: the ODE runs at rk8pd relative tolerance 1e-13 per step and its
  // limit is located to 1e-13 in t, so it is good to ~1e-12; the closed form sums its series to
  // 1e-17 and solves R_lim to 1e-15. Observed max deviation 1.7e-14 (printed below).
  double worst = 0;
  std::string worst_case;
  for (CavityGeometry g : {CavityGeometry::Cylinder, CavityGeometry::Sphere})
    for (double phi : {20.0, 30.0, 40.0, 50.0})
      for (double psi_frac : {0.0, 1.0 / 3, 2.0 / 3, 1.0})
        for (double G : {50.0, 500.0, 5000.0})
          for (double nu : {0.1, 0.3, 0.45}) {
            const CavitySoil s = Soil(phi, psi_frac * phi, G, nu);
            const CavityModel M = MakeCavityModel(g, s);
            const OdeCase o = MakeOdeCase(g, s);
            const double p_ode = Integrate(o, LimitT(o), false).sigma_r;
            const double dev = std::fabs(LimitPressure(M) / p_ode - 1);
            EXPECT_LT(dev, 1e-11) << "k " << M.k << " phi " << phi << " psi " << psi_frac * phi << " G/p0 " << G
                                 << " nu " << nu << ": closed form " << LimitPressure(M) << ", ODE " << p_ode;
            if (dev > worst) {
              worst = dev;
              worst_case = "k=" + std::to_string(static_cast<int>(M.k)) + " phi=" + std::to_string(phi) +
                           " psi=" + std::to_string(psi_frac * phi) + " G/p0=" + std::to_string(G) +
                           " nu=" + std::to_string(nu);
            }
          }
  std::printf("[ limit vs ODE ] max relative deviation %.3g (%s)\n", worst, worst_case.c_str());
}

TEST(Cavity, ElasticSideBoundaryVelocityChangesLimitAtOrderDelta) {
  // Yu & Houlsby join a small-strain elastic zone to a log-strain plastic zone; the boundary
  // velocity seen from the elastic side, (1 + k) delta / (1 + k delta), differs from the plastic
  // side's w1 at O(delta^2), i.e. by O(delta) relative to w1 itself. Using it instead moves p_lim
  // by O(delta) relative: a measure of how far the closed form can be trusted beyond its own
  // assumptions (docs/cavity.md, sec. 5), not a defect of the implementation.
  double worst = 0;
  for (CavityGeometry g : {CavityGeometry::Cylinder, CavityGeometry::Sphere})
    for (double phi : {20.0, 50.0})
      for (double G : {50.0, 5000.0}) {
        const CavitySoil s = Soil(phi, phi / 3, G, 0.3);
        OdeCase o = MakeOdeCase(g, s);
        o.w1 = (1 + o.k) * o.delta / (1 + o.k * o.delta);
        const double p_ode = Integrate(o, LimitT(o), false).sigma_r;
        const double dev = std::fabs(LimitPressure(MakeCavityModel(g, s)) / p_ode - 1);
        EXPECT_LT(dev, o.delta);
        worst = std::max(worst, dev / o.delta);
      }
  std::printf("[ elastic-side BC ] max |p_lim change| / delta = %.3g\n", worst);
}

TEST(Cavity, PressureExpansionCurveMatchesIndependentOde) {
  // Along the ODE path (with cohesion too): CavityExpansion(sigma_r) against the integrated a/a0
  // and CavityPressure(a/a0) against sigma_r, both to 1e-10 (the ODE's ln c carries ~1e-12;
  // observed 2e-12, printed below).
  double worst_x = 0, worst_p = 0;
  for (CavityGeometry g : {CavityGeometry::Cylinder, CavityGeometry::Sphere})
    for (double phi : {20.0, 35.0, 50.0})
      for (double G : {50.0, 500.0, 5000.0})
        for (double c : {0.0, 0.5}) {
          const CavitySoil s = Soil(phi, phi / 2, G, 0.25, c);
          const CavityModel M = MakeCavityModel(g, s);
          const OdeCase o = MakeOdeCase(g, s);
          const double t_lim = LimitT(o);
          for (double f : {1e-4, 1e-2, 0.1, 0.3, 0.5, 0.7, 0.9, 0.97, 0.99, 0.999}) {
            const OdeState st = Integrate(o, f * t_lim, true);
            const double x = st.rho * std::exp(st.ln_c);
            const double ex = std::fabs(CavityExpansion(M, st.sigma_r) / x - 1);
            const double ep = std::fabs(CavityPressure(M, x) / st.sigma_r - 1);
            EXPECT_LT(ex, 1e-10) << "k " << M.k << " phi " << phi << " G " << G << " c " << c << " f " << f;
            EXPECT_LT(ep, 1e-10) << "k " << M.k << " phi " << phi << " G " << G << " c " << c << " f " << f;
            worst_x = std::max(worst_x, ex);
            worst_p = std::max(worst_p, ep);
          }
        }
  std::printf("[ curve vs ODE ] max rel. dev. a/a0 %.3g, p %.3g\n", worst_x, worst_p);
}

TEST(Cavity, ElasticBranchAndFirstYield) {
  for (CavityGeometry g : {CavityGeometry::Cylinder, CavityGeometry::Sphere}) {
    const CavityModel M = MakeCavityModel(g, Soil(35, 5, 300, 0.3, 0.2, 50e3));
    const double kG2 = 2 * M.k * M.soil.G;
    EXPECT_EQ(CavityPressure(M, 1.0), M.soil.p0);
    EXPECT_EQ(CavityExpansion(M, M.soil.p0), 1.0);
    for (double f : {1e-9, 1e-3, 0.5, 0.999}) {  // elastic: (a - a0)/a = (p - p0)/(2kG)
      const double x = 1 + f * (M.x_yield - 1);
      EXPECT_NEAR(CavityPressure(M, x), M.soil.p0 + kG2 * (1 - 1 / x), 1e-13 * M.p1y);
    }
    EXPECT_NEAR(CavityPressure(M, 1 + 1e-9) - M.soil.p0, kG2 * 1e-9, 1e-6 * kG2 * 1e-9);
    // continuous at first yield, from both sides
    EXPECT_NEAR(CavityPressure(M, M.x_yield * (1 - 1e-13)), M.p1y, 1e-9 * M.p1y);
    EXPECT_NEAR(CavityPressure(M, M.x_yield * (1 + 1e-13)), M.p1y, 1e-9 * M.p1y);
    EXPECT_NEAR(CavityExpansion(M, M.p1y), M.x_yield, 1e-15);
    EXPECT_NEAR(CavityExpansion(M, M.p1y * (1 + 1e-12)), M.x_yield, 1e-12);
    // yielding softens: the plastic secant stiffness just past yield is below the elastic one
    const double x1 = M.x_yield * (1 + 1e-6);
    const double plastic_slope = (CavityPressure(M, x1) - M.p1y) / (x1 - M.x_yield);
    const double elastic_slope = kG2 / (M.x_yield * M.x_yield);
    EXPECT_LT(plastic_slope, elastic_slope);
    EXPECT_GT(plastic_slope, 0.0);
    EXPECT_EQ(PlasticRadius(M, 0.5 * (1 + M.x_yield)), 0.5 * (1 + M.x_yield));
  }
}

TEST(Cavity, SmallStrainAgreesAtSmallExpansion) {
  // Large and small strain differ at second order in the strain: |x_LS - x_SS| / (x - 1) = O(x - 1).
  for (CavityGeometry g : {CavityGeometry::Cylinder, CavityGeometry::Sphere})
    for (double G : {100.0, 1000.0}) {
      const CavityModel M = MakeCavityModel(g, Soil(40, 10, G, 0.3));
      for (double strain : {1e-4, 1e-3, 1e-2}) {
        if (strain < 2 * M.delta) continue;  // want the plastic range
        const double p = CavityPressure(M, 1 + strain);
        const double x_ss = SmallStrainCavityExpansion(M, p);
        EXPECT_LT(std::fabs(x_ss - (1 + strain)) / strain, 3 * strain) << "G " << G << " strain " << strain;
        EXPECT_NEAR(SmallStrainCavityPressure(M, x_ss), p, 1e-12 * p);
      }
      // elastic range: small strain (a - a0)/a0 = (p - p0)/(2kG)
      const double p = M.soil.p0 + 0.5 * (M.p1y - M.soil.p0);
      EXPECT_NEAR(SmallStrainCavityExpansion(M, p), 1 + (p - M.soil.p0) / (2 * M.k * M.soil.G), 1e-15);
      // no limit pressure in small strain: pressures beyond p_lim still expand finitely
      EXPECT_TRUE(std::isfinite(SmallStrainCavityExpansion(M, 2 * M.p_lim)));
      EXPECT_GT(SmallStrainCavityPressure(M, 1e3), M.p_lim);
    }
}

TEST(Cavity, PressureIncreasingAndLimits) {
  for (CavityGeometry g : {CavityGeometry::Cylinder, CavityGeometry::Sphere})
    for (double phi : {10.0, 30.0, 50.0})
      for (double G : {50.0, 5000.0}) {
        const CavityModel M = MakeCavityModel(g, Soil(phi, phi / 2, G, 0.3, 0.1, 2e5));
        double prev = CavityPressure(M, 1.0);
        // strictly increasing while p_lim - p is resolvable (up to ~1e4 at these q)
        for (double lx = 1e-9; lx < std::log(1e4); lx *= 1.05) {
          const double p = CavityPressure(M, std::exp(lx));
          ASSERT_GT(p, prev) << "a/a0 = " << std::exp(lx);
          prev = p;
        }
        for (double lx = std::log(1e4); lx < std::log(1e12); lx += 0.5) {  // then non-decreasing to p_lim
          const double p = CavityPressure(M, std::exp(lx));
          ASSERT_GE(p, prev);
          ASSERT_LE(p, M.p_lim);
          prev = p;
        }
        // p_lim - p ~ x^-q as x -> inf (the denominator vanishes linearly in R_lim - R)
        const double d2 = M.p_lim - CavityPressure(M, 1e2), d3 = M.p_lim - CavityPressure(M, 1e3);
        EXPECT_NEAR(d3 / d2, std::pow(10.0, -M.q), 2e-2 * std::pow(10.0, -M.q)) << "phi " << phi << " G " << G;
        EXPECT_LT(M.p_lim - CavityPressure(M, 1e6), 1e-8 * M.p_lim);
        EXPECT_EQ(CavityPressure(M, std::numeric_limits<double>::infinity()), M.p_lim);
        EXPECT_EQ(CavityExpansion(M, M.p_lim), std::numeric_limits<double>::infinity());
        EXPECT_NEAR(CavityPressure(M, 1 + 1e-12) - M.soil.p0, 2 * M.k * M.soil.G * 1e-12, 1e-3 * M.soil.G * 1e-12);
        // plastic radius: increasing, c/a -> R_lim^(1/m)
        EXPECT_GT(PlasticRadius(M, 2.0), 2.0);
        EXPECT_GT(PlasticRadius(M, 3.0), PlasticRadius(M, 2.0));
        EXPECT_NEAR(PlasticRadius(M, 1e8) / 1e8, std::pow(M.R_lim, 1 / M.m), 1e-6 * std::pow(M.R_lim, 1 / M.m));
      }
}

TEST(Cavity, PlasticRadiusFromYieldAndEquilibrium) {
  // (c/a)^(k (alpha - 1)/alpha) = (Y + (alpha - 1) p) / (Y + (alpha - 1) p1y), against the ODE's c
  const CavitySoil s = Soil(38, 12, 400, 0.3, 0.2);
  for (CavityGeometry g : {CavityGeometry::Cylinder, CavityGeometry::Sphere}) {
    const CavityModel M = MakeCavityModel(g, s);
    const OdeCase o = MakeOdeCase(g, s);
    const double t_lim = LimitT(o);
    for (double f : {0.1, 0.5, 0.9}) {
      const OdeState st = Integrate(o, f * t_lim, true);
      const double x = st.rho * std::exp(st.ln_c);
      EXPECT_NEAR(PlasticRadius(M, x) / std::exp(st.ln_c), 1.0, 1e-10) << "k " << M.k << " f " << f;
    }
  }
}

TEST(Cavity, RoundTrips) {
  for (CavityGeometry g : {CavityGeometry::Cylinder, CavityGeometry::Sphere})
    for (double phi : {5.0, 25.0, 45.0})
      for (double G : {20.0, 1000.0, 1e5}) {
        const CavityModel M = MakeCavityModel(g, Soil(phi, phi / 4, G, 0.2, 0.05, 1e5));
        // x -> p -> x is as good as p(x) is conditioned: |dln x / dln p| ~ p / (q (p_lim - p)) near
        // the limit; the tolerance is 4e-16 times that condition number (+ 1e-14).
        for (double lx = 1e-9; lx < std::log(1e6); lx *= 1.3) {
          const double x = std::exp(lx);
          const double p = CavityPressure(M, x);
          if (p >= M.p_lim) continue;
          const double cond = p / (M.q * (M.p_lim - p)) + 1e3;
          EXPECT_NEAR(CavityExpansion(M, p) / x, 1.0, 4e-16 * cond + 1e-14) << "x " << x << " phi " << phi << " G " << G;
          EXPECT_NEAR(p / CavityPressureExact(M, x), 1.0, 1e-13) << "x " << x << " phi " << phi << " G " << G;
        }
        // p -> x -> p over [p0, p_lim): conditioned by |dln p / dln x| <= 2kG / p (the elastic
        // stiffness bounds the plastic one), i.e. by rounding a/a0 to a double
        for (double f : {1e-12, 1e-6, 0.01, 0.3, 0.7, 0.99, 1 - 1e-6, 1 - 1e-10}) {
          const double p = M.soil.p0 + f * (M.p_lim - M.soil.p0);
          const double cond = 2 * M.k * M.soil.G / p;
          EXPECT_NEAR(CavityPressure(M, CavityExpansion(M, p)) / p, 1.0, 4e-16 * cond + 1e-14) << "f " << f;
        }
      }
}

TEST(Cavity, GammaIntegerIsContinuous) {
  // phi = 30, psi = 0, k = 1: gamma = 3, the n = gamma series term is (xi^3/3!) ln R
  auto model = [](double phi) { return MakeCavityModel(CavityGeometry::Cylinder, Soil(phi, 0, 100, 0.2)); };
  const CavityModel M = model(30), Mlo = model(29.99), Mhi = model(30.01);
  EXPECT_NEAR(M.gamma, 3.0, 1e-14);
  EXPECT_GT(Mlo.gamma, 3.0);  // the neighbours straddle gamma = 3
  EXPECT_LT(Mhi.gamma, 3.0);
  // Smoothness through gamma = 3: the second difference p(30 - h) - 2 p(30) + p(30 + h) of a smooth
  // p(phi) scales as h^2 (ratio 4 from h = 0.01 to 0.005 deg), while a jump J at gamma = 3 would
  // leave -2 J at every h (ratio 1).
  const CavityModel Mlo2 = model(29.995), Mhi2 = model(30.005);
  auto check = [&](auto p, const char* what) {
    EXPECT_LT(p(Mlo), p(M));
    EXPECT_LT(p(M), p(Mhi));
    const double s1 = p(Mlo) - 2 * p(M) + p(Mhi), s2 = p(Mlo2) - 2 * p(M) + p(Mhi2);
    EXPECT_LT(std::fabs(s1), 1e-7 * p(M)) << what;
    EXPECT_NEAR(s1 / s2, 4.0, 0.2) << what;
  };
  check([](const CavityModel& m) { return LimitPressure(m); }, "p_lim");
  for (double x : {1.01, 1.1, 2.0, 10.0})
    check([x](const CavityModel& m) { return CavityPressure(m, x); }, ("p at a/a0 = " + std::to_string(x)).c_str());
  // and the exactly integer gamma evaluates like its floating neighbour 1e-12 away
  EXPECT_NEAR(LimitPressure(model(30 * (1 + 1e-12))) / LimitPressure(M), 1.0, 1e-10);
}

TEST(Cavity, SiUnitsScale) {
  // the solution is homogeneous in (c, G, p0): p scales with p0, a/a0 does not
  const CavityModel a = MakeCavityModel(CavityGeometry::Sphere, Soil(36, 6, 800, 0.25, 0.3, 1.0));
  const CavityModel b = MakeCavityModel(CavityGeometry::Sphere, Soil(36, 6, 800, 0.25, 0.3, 150e3));
  EXPECT_NEAR(LimitPressure(b) / (150e3 * LimitPressure(a)), 1.0, 1e-13);
  EXPECT_NEAR(CavityPressure(b, 1.7) / (150e3 * CavityPressure(a, 1.7)), 1.0, 1e-13);
}

// dln p / dln(a/a0) at a/a0 = x, by a central difference through the closed-form CavityExpansion
double LogSlope(const CavityModel& M, double x) {
  const double p = CavityPressure(M, x), h = 1e-6;
  const double pa = std::max(M.soil.p0, p * (1 - h)), pb = std::min(p * (1 + h), p + 0.5 * (M.p_lim - p));
  return std::log(pb / pa) / std::log(CavityExpansion(M, pb) / CavityExpansion(M, pa));
}

TEST(Cavity, RandomSoilsAreConsistent) {
  // 400 soils drawn over the whole admissible range (phi down to 0.01 deg, c/p0 up to 100,
  // G/p0 up to 1e9, nu up to 0.499): the model builds (or rejects a too soft G), the fast inverse
  // matches the reference root, p is increasing, and p_lim matches the independent ODE.
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> U(0, 1);
  int built = 0;
  double worst_p = 0, worst_lim = 0;
  for (int i = 0; i < 400; ++i) {
    const double phi = std::exp(std::log(0.01) + U(rng) * std::log(50 / 0.01));
    const CavitySoil s = Soil(phi, U(rng) * phi, std::exp(U(rng) * std::log(1e9)), 0.499 * U(rng),
                              U(rng) < 0.3 ? 0.0 : std::exp(std::log(1e-3) + U(rng) * std::log(1e5)));
    const CavityGeometry g = U(rng) < 0.5 ? CavityGeometry::Cylinder : CavityGeometry::Sphere;
    CavityModel M;
    try {
      M = MakeCavityModel(g, s);
    } catch (const InputError& e) {
      const std::string what = e.what();  // too soft (delta) or near-Tresca (xi)
      EXPECT_TRUE(what.find("cavity G = ") == 0 || what.find("cavity phi = ") == 0) << what;
      continue;
    }
    ++built;
    double prev = M.soil.p0;
    for (double lx = 1e-10; lx < std::log(1e3); lx *= 1.6) {
      const double x = std::exp(lx), p = CavityPressure(M, x);
      ASSERT_GT(p, prev) << "soil " << i << " x " << x;
      prev = p;
      // Both roots see the same rounding in ln(a/a0), amplified by dln p / dln(a/a0); in nearly
      // frictionless soils the O(delta) cancellation of the closed form adds up to ~10x (2e-13 seen
      // at phi = 0.01 deg; 1e-15 in ordinary soils, test RoundTrips).
      const double e = std::fabs(p / CavityPressureExact(M, x) - 1);
      EXPECT_LT(e, 4e-16 * LogSlope(M, x) + 3e-13) << "soil " << i << " x " << x << " phi " << phi;
      worst_p = std::max(worst_p, e);
    }
    const OdeCase o = MakeOdeCase(g, s);
    const double e = std::fabs(LimitPressure(M) / Integrate(o, LimitT(o), false).sigma_r - 1);
    EXPECT_LT(e, 1e-8) << "soil " << i << " phi " << phi << " G/p0 " << s.G << " nu " << s.nu << " c " << s.c;
    worst_lim = std::max(worst_lim, e);
  }
  EXPECT_GT(built, 300);
  std::printf("[ random soils ] %d built; max rel. dev. fast vs exact p %.3g, p_lim vs ODE %.3g\n", built, worst_p,
              worst_lim);
}

TEST(Cavity, PressuresWithoutTableMatchTheTableInverse) {
  // CavityPressures (Newton continued along ascending nodes, no table) against CavityPressure
  // (table + Newton polish) on random admissible soils, ascending and in random order
  std::mt19937 rng(20261214);
  std::uniform_real_distribution<double> U(0, 1);
  double worst = 0;
  int built = 0;
  for (int i = 0; i < 200; ++i) {
    const double phi = std::exp(std::log(0.01) + U(rng) * std::log(50 / 0.01));
    const CavitySoil s = Soil(phi, U(rng) * phi, std::exp(U(rng) * std::log(1e9)), 0.499 * U(rng),
                              U(rng) < 0.3 ? 0.0 : std::exp(std::log(1e-3) + U(rng) * std::log(1e5)));
    const CavityGeometry g = U(rng) < 0.5 ? CavityGeometry::Cylinder : CavityGeometry::Sphere;
    CavityModel M, bare;
    try {
      M = MakeCavityModel(g, s);
      bare = MakeCavityModel(g, s, CavityInverse::None);
    } catch (const InputError&) {
      continue;
    }
    ++built;
    std::vector<double> x;
    for (double lx = 1e-10; lx < std::log(1e3); lx *= 1.3) x.push_back(std::exp(lx));
    x.insert(x.begin(), 1.0);
    x.push_back(std::numeric_limits<double>::infinity());
    for (int order = 0; order < 2; ++order) {
      if (order == 1) std::shuffle(x.begin(), x.end(), rng);
      std::vector<double> p(x.size());
      CavityPressures(bare, x.data(), int(x.size()), p.data());
      for (size_t j = 0; j < x.size(); ++j) {
        const double e = std::fabs(p[j] / CavityPressure(M, x[j]) - 1);
        EXPECT_LT(e, 4e-16 * (std::isinf(x[j]) ? 1.0 : LogSlope(M, x[j])) + 3e-13) << "soil " << i << " x " << x[j];
        worst = std::max(worst, e);
      }
    }
  }
  EXPECT_GT(built, 150);
  std::printf("[ no table ] %d soils; max rel. dev. from CavityPressure %.3g\n", built, worst);
  const CavityModel M = MakeCavityModel(CavityGeometry::Cylinder, Soil(35, 5, 300, 0.3), CavityInverse::None);
  double x = 0.5, p;
  EXPECT_THROW(CavityPressures(M, &x, 1, &p), NumericalError);
}

void ExpectInputError(CavityGeometry g, const CavitySoil& s, const std::string& needle) {
  try {
    MakeCavityModel(g, s);
    ADD_FAILURE() << "no InputError for " << needle;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Cavity, InputValidation) {
  const CavitySoil ok = Soil(35, 5, 300, 0.3, 0.1, 1e5);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto with = [&ok](auto set) {
    CavitySoil s = ok;
    set(s);
    return s;
  };
  const auto cyl = CavityGeometry::Cylinder;
  ExpectInputError(cyl, with([](CavitySoil& s) { s.phi = 60 * kDeg; }), "cavity phi = 60 deg");
  ExpectInputError(cyl, with([](CavitySoil& s) { s.phi = 0; }), "(0, 50] deg");
  ExpectInputError(cyl, with([&](CavitySoil& s) { s.phi = nan; }), "cavity phi = nan");
  ExpectInputError(cyl, with([](CavitySoil& s) { s.psi = 40 * kDeg; }), "cavity psi = 40 deg");
  ExpectInputError(cyl, with([](CavitySoil& s) { s.psi = -1 * kDeg; }), "[0, phi]");
  ExpectInputError(cyl, with([](CavitySoil& s) { s.G = -5; }), "cavity G = -5 Pa");
  ExpectInputError(cyl, with([&](CavitySoil& s) { s.G = nan; }), "cavity G = nan");
  ExpectInputError(cyl, with([](CavitySoil& s) { s.G = 1e5; }), "cavity G = 100000 Pa: too soft");
  ExpectInputError(cyl, with([](CavitySoil& s) { s.nu = 0.5; }), "cavity nu = 0.5: must be in [0, 0.5)");
  ExpectInputError(cyl, with([&](CavitySoil& s) { s.nu = nan; }), "cavity nu = nan");
  ExpectInputError(cyl, with([](CavitySoil& s) { s.c = -1; }), "cavity c = -1 Pa");
  ExpectInputError(cyl, with([](CavitySoil& s) { s.p0 = 0; }), "cavity p0 = 0 Pa");
  ExpectInputError(cyl, with([](CavitySoil& s) { s.p0 = std::numeric_limits<double>::infinity(); }), "cavity p0 = inf");
  ExpectInputError(static_cast<CavityGeometry>(3), ok, "cavity geometry = 3");
  EXPECT_NO_THROW(MakeCavityModel(cyl, with([](CavitySoil& s) { s.phi = 50 * kDeg, s.psi = 50 * kDeg; })));
}

TEST(Cavity, DomainErrorsAreNumericalErrors) {
  const CavityModel M = MakeCavityModel(CavityGeometry::Cylinder, Soil(35, 5, 300, 0.3));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(CavityPressure(M, 0.999), NumericalError);
  EXPECT_THROW(CavityPressure(M, nan), NumericalError);
  EXPECT_THROW(PlasticRadius(M, nan), NumericalError);
  EXPECT_THROW(CavityExpansion(M, 0.5 * M.soil.p0), NumericalError);
  EXPECT_THROW(CavityExpansion(M, 1.01 * M.p_lim), NumericalError);
  EXPECT_THROW(CavityExpansion(M, nan), NumericalError);
  EXPECT_THROW(SmallStrainCavityExpansion(M, nan), NumericalError);
  try {
    CavityExpansion(M, 2 * M.p_lim);
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("CavityExpansion: p = "), std::string::npos) << e.what();
  }
}

TEST(Cavity, ExtremeStiffnessAndSmallFriction) {
  // stiff (G/p0 = 1e8: R_lim ~ 5e7) and nearly frictionless (phi = 0.1 deg: gamma ~ 570) soils
  for (const CavitySoil& s : {Soil(50, 50, 1e8, 0.3), Soil(0.1, 0, 100, 0.3), Soil(50, 0, 10, 0.49)})
    for (CavityGeometry g : {CavityGeometry::Cylinder, CavityGeometry::Sphere}) {
      const CavityModel M = MakeCavityModel(g, s);
      const OdeCase o = MakeOdeCase(g, s);
      EXPECT_NEAR(LimitPressure(M) / Integrate(o, LimitT(o), false).sigma_r, 1.0, 1e-8);
      for (double x : {1.0 + 1e-9, 1.001, 1.5, 10.0, 1e6})
        EXPECT_NEAR(CavityPressure(M, x) / CavityPressureExact(M, x), 1.0, 1e-13) << "x " << x;
    }
}

}  // namespace
}  // namespace burrow
