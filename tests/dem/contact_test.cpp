// The contact kernel (dem_reference/contact.h) against closed-form Hertz-Mindlin: the normal force
// 4/3 E* sqrt(R*) delta^3/2, the dashpots -2 sqrt(5/6) beta sqrt(S m*), the Mindlin spring
// 8 G* sqrt(R* delta), the Coulomb cap mu F_n and the elastic energy; then single-contact
// verification in the style of Chung & Ooi (2011) test 1-2: a sphere hitting a rigid wall and two
// equal spheres colliding head-on, the kernel integrated here with a fine velocity-Verlet step;
// the tolerances reflect that step (dt = t_c/2000 gives ~1e-3 relative accuracy on duration and
// overlap) and the 2.868 prefactor rounding. The closed-form checks allow 1e-13 relative: the
// kernel evaluates the same expressions in another order (2/3 S_n delta for 4/3 E* sqrt(R*) delta^3/2),
// a few ulps apart.
#include "dem_reference/contact.h"

#include <gtest/gtest.h>
#include <cmath>
#include <vector>

#include "common/error.h"
#include "dem_reference/wall.h"

namespace burrow::dem {
namespace {

constexpr double kTol = 1e-13;  // [-] relative: the same closed form in another evaluation order

Material Sand(double e) { return MaterialFromShearModulus(32e9, 0.19, 2650.0, e, 0.275); }  // Table 1

double SphereMass(double R) { return 2650.0 * 4.0 / 3.0 * M_PI * R * R * R; }

// closed forms (contact.h's symbol table), written out independently of the kernel
double ClosedFormHertz(const ContactPair& c, double delta) {
  return 4.0 / 3.0 * c.E_eff * std::sqrt(c.R_eff) * std::pow(delta, 1.5);
}
double ClosedFormDashpot(const ContactPair& c, double stiffness) {
  return -2.0 * std::sqrt(5.0 / 6.0) * c.beta * std::sqrt(stiffness * c.m_eff);
}
double ClosedFormSn(const ContactPair& c, double delta) { return 2.0 * c.E_eff * std::sqrt(c.R_eff * delta); }
double ClosedFormSt(const ContactPair& c, double delta) { return 8.0 * c.G_eff * std::sqrt(c.R_eff * delta); }

// the kernel's normal force magnitude [N] along n = +z at overlap delta and overlap rate (> 0 approaching)
double KernelNormal(const ContactPair& c, double delta, double rate) {
  if (delta <= 0.0) return 0.0;
  ContactForce f = HertzMindlin<false>(MakeContactLaw(c), c.R_eff, c.m_eff, 0.0, 0.0, 1.0, delta, 0.0, 0.0, rate,
                                       0.0, nullptr, nullptr, nullptr);
  EXPECT_EQ(f.fx, 0.0);
  EXPECT_EQ(f.fy, 0.0);
  return -f.fz;  // the force on body 1 points against n
}

struct ImpactResult {
  double duration, peak_overlap, peak_force, rebound_speed;
};

// one-dimensional impact of effective mass m* at speed v onto the pair's contact
ImpactResult Impact(const ContactPair& c, double v) {
  double t_c = HertzContactDuration(c, v);
  double dt = t_c / 2000.0;
  double x = 0.0, u = v;  // overlap and overlap rate
  double t = 0.0;
  ImpactResult r{0, 0, 0, 0};
  double f = KernelNormal(c, x, u);
  while (true) {
    u -= 0.5 * dt * f / c.m_eff;
    x += dt * u;
    f = KernelNormal(c, x, u);
    u -= 0.5 * dt * f / c.m_eff;
    t += dt;
    r.peak_overlap = std::max(r.peak_overlap, x);
    r.peak_force = std::max(r.peak_force, f);
    if (x <= 0.0 || t > 10 * t_c) break;
  }
  r.duration = t;
  r.rebound_speed = -u;
  return r;
}

// a sphere-sphere pair and a sphere-wall pair of grains of radius 1 mm (e = 0.5)
std::vector<ContactPair> Pairs() {
  const double R = 1e-3, m = SphereMass(R);
  Material steel = MaterialFromShearModulus(74e9, 0.265, 8050.0, 0.5, 0.35);
  return {MakeContactPair(Sand(0.5), R, m, Sand(0.5), R, m), MakeWallPair(Sand(0.5), R, m, steel)};
}

TEST(ContactKernel, ElasticNormalForceIsHertz) {
  for (const ContactPair& c : Pairs())
    for (double delta : {1e-9, 1e-7, 1e-5}) {
      const double F = ClosedFormHertz(c, delta);
      EXPECT_NEAR(KernelNormal(c, delta, 0.0), F, kTol * F) << delta;
      const ContactLaw law = MakeContactLaw(c);
      EXPECT_NEAR(HertzStiffness(law, c.R_eff, delta), ClosedFormSn(c, delta), kTol * ClosedFormSn(c, delta));
      // the normal acts along -n on body 1, whatever n is
      const double n[3] = {0.48, -0.6, 0.64};
      ContactForce f = HertzMindlin<false>(law, c.R_eff, c.m_eff, n[0], n[1], n[2], delta, 0.0, 0.0, 0.0, 0.0,
                                           nullptr, nullptr, nullptr);
      EXPECT_NEAR(f.fx, -F * n[0], kTol * F);
      EXPECT_NEAR(f.fy, -F * n[1], kTol * F);
      EXPECT_NEAR(f.fz, -F * n[2], kTol * F);
    }
}

TEST(ContactKernel, NormalDampingIsLinearInTheRateAndNeverPulls) {
  for (const ContactPair& c : Pairs()) {
    ASSERT_LT(c.beta, 0.0);  // e = 0.5
    const double delta = 1e-6, S_n = ClosedFormSn(c, delta), g_n = ClosedFormDashpot(c, S_n);
    EXPECT_NEAR(NormalDamping(MakeContactLaw(c), S_n, c.m_eff), g_n, kTol * g_n);
    for (double rate : {0.3, -0.01}) {
      const double F = ClosedFormHertz(c, delta) + g_n * rate;
      ASSERT_GT(F, 0.0);
      EXPECT_NEAR(KernelNormal(c, delta, rate), F, kTol * std::abs(F)) << rate;
    }
    // separating fast: the dashpot would pull; a dry contact gives zero
    const double v_pull = -2.0 * ClosedFormHertz(c, delta) / g_n;
    EXPECT_EQ(KernelNormal(c, delta, v_pull), 0.0);
  }
  // e = 1: no damping at all
  const double R = 1e-3, m = SphereMass(R);
  ContactPair elastic = MakeContactPair(Sand(1.0), R, m, Sand(1.0), R, m);
  EXPECT_EQ(elastic.beta, 0.0);
  EXPECT_EQ(KernelNormal(elastic, 1e-6, 5.0), KernelNormal(elastic, 1e-6, 0.0));
}

// tangential part along a normal n = +z: the stored displacement xi and the sliding velocity v_t
struct Tangential {
  ContactForce f;   // total force on body 1
  double xi[3];     // displacement after the call
};
Tangential KernelTangential(const ContactPair& c, double delta, const double xi0[3], double vtx, double dt) {
  Tangential t{{0, 0, 0}, {xi0[0], xi0[1], xi0[2]}};
  t.f = HertzMindlin<true>(MakeContactLaw(c), c.R_eff, c.m_eff, 0.0, 0.0, 1.0, delta, vtx, 0.0, 0.0, dt, &t.xi[0],
                           &t.xi[1], &t.xi[2]);
  return t;
}

TEST(ContactKernel, MindlinSpringAndDashpotBelowTheCap) {
  for (const ContactPair& c : Pairs()) {
    const double delta = 1e-6, S_t = ClosedFormSt(c, delta), g_t = ClosedFormDashpot(c, S_t);
    const double mu_Fn = c.friction * ClosedFormHertz(c, delta);
    // the spring: F_t = -S_t xi, history read but not advanced (dt = 0)
    const double xi[3] = {0.2 * mu_Fn / S_t, -0.1 * mu_Fn / S_t, 0.0};
    Tangential t = KernelTangential(c, delta, xi, 0.0, 0.0);
    EXPECT_NEAR(t.f.fx, -S_t * xi[0], kTol * S_t * std::abs(xi[0]));
    EXPECT_NEAR(t.f.fy, -S_t * xi[1], kTol * S_t * std::abs(xi[0]));
    EXPECT_EQ(t.xi[0], xi[0]);
    EXPECT_EQ(t.xi[1], xi[1]);
    // the dashpot: F_t = -g_t v_t at xi = 0, dt = 0
    const double zero[3] = {0.0, 0.0, 0.0}, vt = 0.1 * mu_Fn / g_t;
    t = KernelTangential(c, delta, zero, vt, 0.0);
    EXPECT_NEAR(t.f.fx, -g_t * vt, kTol * g_t * vt);
    // one step of sliding: xi grows by v_t dt, F_t = -(S_t dt + g_t) v_t
    const double dt = 1e-6;
    t = KernelTangential(c, delta, zero, vt, dt);
    EXPECT_DOUBLE_EQ(t.xi[0], vt * dt);
    EXPECT_NEAR(t.f.fx, -(S_t * dt + g_t) * vt, kTol * (S_t * dt + g_t) * vt);
    EXPECT_LT(std::abs(t.f.fx), mu_Fn);
  }
}

TEST(ContactKernel, CoulombCapsTheTangentialForce) {
  for (const ContactPair& c : Pairs()) {
    const double delta = 1e-6, S_t = ClosedFormSt(c, delta), g_t = ClosedFormDashpot(c, S_t);
    const double Fn = ClosedFormHertz(c, delta), mu_Fn = c.friction * Fn;
    // a spring stretched to 3 mu F_n / S_t, sliding on: the force is mu F_n against the spring
    const double xi[3] = {3.0 * mu_Fn / S_t, 0.0, 0.0}, vt = 0.01;
    Tangential t = KernelTangential(c, delta, xi, vt, 0.0);
    EXPECT_NEAR(t.f.fx, -mu_Fn, 1e-12 * mu_Fn);
    EXPECT_NEAR(t.f.fz, -Fn, kTol * Fn);  // the normal force is not touched by the cap
    // the history is reset so that the spring and dashpot give the capped force
    EXPECT_NEAR(-S_t * t.xi[0] - g_t * vt, -mu_Fn, 1e-12 * mu_Fn);
    // in any direction of the tangent plane
    const double xy[3] = {2.0 * mu_Fn / S_t, -2.0 * mu_Fn / S_t, 0.0};
    t = KernelTangential(c, delta, xy, 0.0, 0.0);
    EXPECT_NEAR(std::hypot(t.f.fx, t.f.fy), mu_Fn, 1e-12 * mu_Fn);
    EXPECT_NEAR(t.f.fx, -t.f.fy, 1e-12 * mu_Fn);
    EXPECT_LT(t.f.fx, 0.0);
    // no friction: no tangential force at all
    ContactPair smooth = c;
    smooth.friction = 0.0;
    t = KernelTangential(smooth, delta, xi, vt, 0.0);
    EXPECT_EQ(t.f.fx, 0.0);
  }
}

TEST(ContactKernel, HistoryIsRotatedIntoTheTangentPlaneKeepingItsLength) {
  const ContactPair c = Pairs()[0];
  const double delta = 1e-6, S_t = ClosedFormSt(c, delta), mu_Fn = c.friction * ClosedFormHertz(c, delta);
  // a displacement tilted out of the plane normal to n = +z (the contact rolled since it was stored)
  const double a = 0.1 * mu_Fn / S_t, xi[3] = {0.6 * a, 0.0, 0.8 * a};
  Tangential t = KernelTangential(c, delta, xi, 0.0, 0.0);
  EXPECT_EQ(t.xi[2], 0.0);
  EXPECT_NEAR(t.xi[0], a, 1e-15 * a);
  EXPECT_NEAR(t.f.fx, -S_t * a, 1e-12 * S_t * a);
}

TEST(ContactKernel, StaticForceAndElasticEnergy) {
  for (const ContactPair& c : Pairs()) {
    const ContactLaw law = MakeContactLaw(c);
    const double delta = 2e-6, xi[3] = {1e-8, -2e-8, 0.0}, n[3] = {0.0, 0.6, 0.8};
    const double F = ClosedFormHertz(c, delta), S_t = ClosedFormSt(c, delta);
    ContactForce f = StaticContactForce(law, c.R_eff, n[0], n[1], n[2], delta, xi);
    EXPECT_NEAR(f.fx, -S_t * xi[0], kTol * F);
    EXPECT_NEAR(f.fy, -F * n[1] - S_t * xi[1], kTol * F);
    EXPECT_NEAR(f.fz, -F * n[2], kTol * F);
    f = StaticContactForce(law, c.R_eff, n[0], n[1], n[2], delta, nullptr);
    EXPECT_EQ(f.fx, 0.0);
    // U = 8/15 E* sqrt(R*) delta^5/2 + 1/2 S_t |xi|^2, and dU/d delta is the Hertz force
    const double U_n = 8.0 / 15.0 * c.E_eff * std::sqrt(c.R_eff) * std::pow(delta, 2.5);
    const double U = U_n + 0.5 * S_t * (xi[0] * xi[0] + xi[1] * xi[1]);
    EXPECT_NEAR(ContactElasticEnergy(law, c.R_eff, delta, xi), U, kTol * U);
    EXPECT_NEAR(ContactElasticEnergy(law, c.R_eff, delta, nullptr), U_n, kTol * U_n);
    const double h = 1e-4 * delta;
    const double dU = (ContactElasticEnergy(law, c.R_eff, delta + h, nullptr) -
                       ContactElasticEnergy(law, c.R_eff, delta - h, nullptr)) / (2.0 * h);
    EXPECT_NEAR(dU, F, 1e-7 * F);  // central difference: O(h^2) ~ 1e-9, round-off ~ 1e-12
  }
}

TEST(ContactKernel, SphereWallOverlapGeometry) {
  const double r = 1e-3;
  // plane through (0, 0, 1) facing +z: overlap r - distance, normal towards the wall (-z)
  const PlaneWall floor{{0.0, 0.0, 1.0}, {0.0, 0.0, 1.0}};
  WallOverlap o = PlaneOverlap(floor, 5.0, -3.0, 1.0 + 0.75 * r, r);
  EXPECT_NEAR(o.delta, 0.25 * r, 1e-15);
  EXPECT_EQ(o.nx, 0.0);
  EXPECT_EQ(o.nz, -1.0);
  EXPECT_LT(PlaneOverlap(floor, 0.0, 0.0, 1.0 + 2.0 * r, r).delta, 0.0);
  // cylinder of radius 0.01 about (1, 2): overlap r - (R - rho), normal outwards from the axis
  const CylinderWall chamber{1.0, 2.0, 0.01};
  o = CylinderOverlap(chamber, 1.0 + 0.6 * (0.01 - 0.5 * r), 2.0 + 0.8 * (0.01 - 0.5 * r), 7.0, r);
  EXPECT_NEAR(o.delta, 0.5 * r, 1e-15);
  EXPECT_NEAR(o.nx, 0.6, 1e-12);
  EXPECT_NEAR(o.ny, 0.8, 1e-12);
  EXPECT_EQ(o.nz, 0.0);
  EXPECT_LE(CylinderOverlap(chamber, 1.0, 2.0, 0.0, r).delta, 0.0);  // on the axis: apart
  // wall w of a scene: the planes first, then the cylinders
  const PlaneWall planes[1] = {floor};
  const CylinderWall cylinders[1] = {chamber};
  EXPECT_EQ(SphereWallOverlap(planes, 1, cylinders, 0, 5.0, -3.0, 1.0 + 0.75 * r, r).delta,
            PlaneOverlap(floor, 5.0, -3.0, 1.0 + 0.75 * r, r).delta);
  EXPECT_EQ(SphereWallOverlap(planes, 1, cylinders, 1, 1.009, 2.0, 0.0, r).delta,
            CylinderOverlap(chamber, 1.009, 2.0, 0.0, r).delta);
}

TEST(HertzContact, ElasticSphereOnWallMatchesTheory) {
  double R = 0.5e-3 * 35, m = SphereMass(R);  // an upscaled grain
  Material steel = MaterialFromShearModulus(74e9, 0.265, 8050.0, 1.0, 0.35);
  ContactPair c = MakeWallPair(Sand(1.0), R, m, steel);
  for (double v : {0.01, 0.4, 5.0}) {
    ImpactResult r = Impact(c, v);
    EXPECT_NEAR(r.duration / HertzContactDuration(c, v), 1.0, 2e-3) << v;
    EXPECT_NEAR(r.peak_overlap / HertzPeakOverlap(c, v), 1.0, 1e-3) << v;
    double peak_force = ClosedFormHertz(c, HertzPeakOverlap(c, v));
    EXPECT_NEAR(r.peak_force / peak_force, 1.0, 2e-3) << v;
    EXPECT_NEAR(r.rebound_speed / v, 1.0, 1e-3) << v;  // no damping: energy returns
  }
}

TEST(HertzContact, RestitutionFromDamping) {
  // the damping derived from e reproduces e for a Hertz contact only approximately: the
  // sqrt(5/6) form is exact for a linear spring; for Hertz the error is a few percent (Thornton et al. 2013)
  double R = 1e-3, m = SphereMass(R);
  for (double e : {0.5, 0.7, 0.9}) {
    ContactPair c = MakeContactPair(Sand(e), R, m, Sand(e), R, m);
    ImpactResult r = Impact(c, 1.0);
    EXPECT_NEAR(r.rebound_speed, e, 0.06) << e;
    EXPECT_LT(r.rebound_speed, 1.0);
  }
  // strong damping: the no-tension clip at the end of unloading returns more energy than the
  // target (measured 0.397 for e = 0.3); the DEM reports the effective restitution it reaches
  ContactPair c = MakeContactPair(Sand(0.3), R, m, Sand(0.3), R, m);
  double e_eff = Impact(c, 1.0).rebound_speed;
  EXPECT_GT(e_eff, 0.3);
  EXPECT_LT(e_eff, 0.45);
}

TEST(HertzContact, EffectiveProperties) {
  Material a = Sand(0.5);
  ContactPair c = MakeContactPair(a, 1e-3, 1e-6, a, 1e-3, 1e-6);
  EXPECT_DOUBLE_EQ(c.R_eff, 0.5e-3);
  EXPECT_DOUBLE_EQ(c.m_eff, 0.5e-6);
  EXPECT_NEAR(c.E_eff, a.youngs_modulus / (2 * (1 - a.poisson * a.poisson)), 1e-6 * c.E_eff);
  EXPECT_EQ(KernelNormal(c, 1e-9, -100.0), 0.0);  // never attractive
}

TEST(HertzContact, RayleighTime) {
  Material a = Sand(0.5);
  double R = 1e-3;
  double G = 32e9;
  EXPECT_NEAR(RayleighTime(a, R), M_PI * R * std::sqrt(2650.0 / G) / (0.1631 * 0.19 + 0.8766), 1e-18);
}

TEST(HertzContact, MaterialValidation) {
  Material bad = Sand(0.5);
  bad.poisson = 0.6;
  EXPECT_THROW(ValidateMaterial(bad, "soil.grain"), InputError);
  bad = Sand(0.0);
  EXPECT_THROW(ValidateMaterial(bad, "soil.grain"), InputError);
  EXPECT_NO_THROW(ValidateMaterial(Sand(0.5), "soil.grain"));
}

}  // namespace
}  // namespace burrow::dem
