// Verification of the DEM engine (dem_reference/engine.h) on closed-form problems, run through
// DemAdvance (not a hand integration): Hertz impacts, restitution, oblique impacts in the style of
// Chung & Ooi (2011), free fall, energy and momentum bookkeeping, determinism across thread counts.
// Each tolerance states its reason.
#include "dem_reference/engine.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/error.h"

namespace burrow::dem {
namespace {

constexpr double kR = 1e-3;  // [m] grain radius of the single-contact tests

DemSpec ImpactSpec(double e, double mu, bool rotation, double safety) {
  DemSpec s;
  s.grain.restitution = e;
  s.wall.restitution = e;
  s.grain.friction = mu;
  s.wall.friction = mu;
  s.gravity[0] = s.gravity[1] = s.gravity[2] = 0.0;
  s.rotation_free = rotation;
  s.time_step_safety = safety;
  s.r_min = s.r_max = kR;
  return s;
}

struct ImpactRecord {
  double duration = 0, peak_overlap = 0, peak_force = 0;
  double vx = 0, vz = 0, wy = 0;  // final velocity of particle 0 and its spin
};

// steps until the contact has opened again; overlap(state) gives the current overlap [m];
// the duration interpolates the zero crossings of the overlap (linear in t near both ends)
template <class Overlap>
ImpactRecord Record(const DemModel& model, DemState& s, Overlap overlap) {
  DemWorkspace ws;
  DemRunOptions one;
  ImpactRecord r;
  double prev = overlap(s), t_start = -1, t_end = -1;
  for (int n = 0; n < 200000 && t_end < 0; ++n) {
    DemSummary sum = DemAdvance(model, s, ws, one);
    EXPECT_EQ(sum.status, DemStatus::kOk) << sum.message;
    double d = overlap(s);
    if (prev <= 0 && d > 0) t_start = s.time - model.dt * d / (d - prev);
    if (prev > 0 && d <= 0 && t_start >= 0) t_end = s.time - model.dt * d / (d - prev);
    if (d > 0) {
      r.peak_overlap = std::max(r.peak_overlap, d);
      r.peak_force = std::max(r.peak_force, std::sqrt(s.fx[0] * s.fx[0] + s.fy[0] * s.fy[0] + s.fz[0] * s.fz[0]));
    }
    prev = d;
  }
  EXPECT_GT(t_end, 0) << "contact did not end";
  r.duration = t_end - t_start;
  r.vx = s.vx[0];
  r.vz = s.vz[0];
  r.wy = s.wy.empty() ? 0.0 : s.wy[0];
  return r;
}

// two equal spheres approaching head-on along z at relative speed v
ImpactRecord SphereSphere(const DemModel& m, double v) {
  DemState s;
  AddParticle(m, s, 0, 0, 0, kR, 0, 0, 0.5 * v);
  AddParticle(m, s, 0, 0, 2 * kR + 0.6 * v * m.dt, kR, 0, 0, -0.5 * v);  // contact after ~1 step
  return Record(m, s, [](const DemState& s) { return 2 * kR - std::fabs(s.z[1] - s.z[0]); });
}

// a sphere falling onto the plane z = 0 at normal speed v_n with tangential speed v_t along x
ImpactRecord SphereWall(const DemModel& m, double v_n, double v_t) {
  DemState s;
  AddParticle(m, s, 0, 0, kR + 0.6 * v_n * m.dt, kR, v_t, 0, -v_n);
  return Record(m, s, [](const DemState& s) { return kR - s.z[0]; });
}

DemSpec WithFloor(DemSpec s) {
  s.planes.push_back(PlaneWall{{0, 0, 0}, {0, 0, 1}});
  return s;
}

// closed-form Hertz-Mindlin (contact.h's symbol table), independent of the engine's kernel:
// normal force k_n delta + g_n delta_dot, tangential stiffness S_t and damping g_t
double HertzForce(const ContactPair& c, double delta, double rate) {
  double S_n = 2.0 * c.E_eff * std::sqrt(c.R_eff * delta);
  return 4.0 / 3.0 * c.E_eff * std::sqrt(c.R_eff) * std::pow(delta, 1.5) -
         2.0 * std::sqrt(5.0 / 6.0) * c.beta * std::sqrt(S_n * c.m_eff) * rate;
}
double MindlinStiffness(const ContactPair& c, double delta) { return 8.0 * c.G_eff * std::sqrt(c.R_eff * delta); }
double MindlinDamping(const ContactPair& c, double delta) {
  return -2.0 * std::sqrt(5.0 / 6.0) * c.beta * std::sqrt(MindlinStiffness(c, delta) * c.m_eff);
}

double PeakForce(const ContactPair& c, double v) { return HertzForce(c, HertzPeakOverlap(c, v), 0.0); }

TEST(DemSpec, DefaultsAreValidAndErrorsNameTheField) {
  EXPECT_NO_THROW(BuildDemModel(DemSpec{}));
  DemSpec s;
  s.r_max = 0.5 * s.r_min;
  try {
    BuildDemModel(s);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "dem.r_max = 0.0005 m: must be >= r_min");
  }
  s = DemSpec{};
  s.time_step_safety = 2.0;
  EXPECT_THROW(BuildDemModel(s), InputError);
  DemModel m = BuildDemModel(DemSpec{});
  EXPECT_DOUBLE_EQ(m.dt, 0.2 * RayleighTime(m.spec.grain, m.spec.r_min));  // documented default
  DemState st;
  EXPECT_THROW(AddParticle(m, st, 0, 0, 0, 2 * m.spec.r_max), InputError);
  // restricted rotation: no rotational arrays at all
  DemSpec fixed;
  fixed.rotation_free = false;
  DemModel mf = BuildDemModel(fixed);
  AddParticle(mf, st, 0, 0, 0, mf.spec.r_min);
  DemWorkspace ws;
  EXPECT_EQ(DemAdvance(mf, st, ws, DemRunOptions{}).status, DemStatus::kOk);
  EXPECT_TRUE(st.wx.empty() && st.tx.empty() && ws.pcx.empty());
  // no friction: no tangential history
  EXPECT_TRUE(st.contacts.sx.empty());
}

// the engine applies the Hertz-Mindlin law (closed form above): initial force of an overlapping approaching pair
// (n_steps = 0 evaluates the forces only, without advancing the history) and the tangential force
// of a sliding pair: the dashpot g_t v_t at set-up, then S_t v_t dt + g_t v_t after one step at
// the new overlap with the half-step v_t. The contact normal has tilted by n_x = -v_t dt / d, so the
// normal force contributes F_n n_x to f_x (1.2e-7 N here, 1.3e-4 of F_t); with it the step agrees
// with the hand estimate to 2e-6 (the separating normal velocity also leaks into v_t through the
// tilt, v_n n_x / v_t ~ 2e-6); tolerance 1e-5
TEST(DemEngine, KernelMatchesContactLaw) {
  DemModel m = BuildDemModel(ImpactSpec(0.7, 0.5, false, 0.2));
  double mass = m.spec.grain.density * 4.0 / 3.0 * M_PI * kR * kR * kR;
  ContactPair c = MakeContactPair(m.spec.grain, kR, mass, m.spec.grain, kR, mass);
  const double delta = 1e-6, v = 0.3;
  DemState s;
  AddParticle(m, s, 0, 0, 0, kR, 0, 0, 0.5 * v);
  AddParticle(m, s, 0, 0, 2 * kR - delta, kR, 0, 0, -0.5 * v);
  DemWorkspace ws;
  DemRunOptions o;
  o.n_steps = 0;
  ASSERT_EQ(DemAdvance(m, s, ws, o).status, DemStatus::kOk);
  double F = HertzForce(c, delta, v);
  EXPECT_NEAR(-s.fz[0], F, 1e-12 * F);
  EXPECT_NEAR(s.fz[1], F, 1e-12 * F);
  // tangential: x velocities +-v_t/2
  DemState t;
  const double vt = 1e-3;
  AddParticle(m, t, 0, 0, 0, kR, 0.5 * vt, 0, 0);
  AddParticle(m, t, 0, 0, 2 * kR - delta, kR, -0.5 * vt, 0, 0);
  DemWorkspace wt;
  ASSERT_EQ(DemAdvance(m, t, wt, o).status, DemStatus::kOk);
  double F0 = MindlinDamping(c, delta) * vt;
  EXPECT_NEAR(-t.fx[0], F0, 1e-12 * F0);
  o.n_steps = 1;
  ASSERT_EQ(DemAdvance(m, t, wt, o).status, DemStatus::kOk);
  double v_half = vt - m.dt * F0 / mass;  // relative velocity after the opening half kicks
  double d1 = 2 * kR - std::hypot(t.x[1] - t.x[0], t.z[1] - t.z[0]);  // the normal force opened it a bit
  double Ft = (MindlinStiffness(c, d1) * m.dt + MindlinDamping(c, d1)) * v_half;
  ASSERT_LT(Ft, 0.5 * HertzForce(c, delta, 0.0));  // below the Coulomb cap
  double n_x = (t.x[1] - t.x[0]) / (2 * kR - d1);
  double fn_x = -t.fz[0] * n_x;  // -F_n n_x on particle 0, with F_n ~ -f_z
  EXPECT_NEAR(-t.fx[0], Ft + fn_x, 1e-5 * Ft);
}

// Hertz theory for two spheres. At safety 0.02 (about 350 steps per contact) the Verlet error is
// ~1e-5; measured deviations are <= 1e-4, which is the rounding of the 2.868 prefactor of t_c
// (2.8683 exactly); tolerance 1e-3. At the default safety 0.2 (~35 steps) the sampled peak and the
// interpolated ends deviate by <= 7e-4 (measured); tolerance 5e-3.
TEST(DemEngine, SphereSphereElasticImpactMatchesHertz) {
  for (double safety : {0.02, 0.2}) {
    DemModel m = BuildDemModel(ImpactSpec(1.0, 0.0, false, safety));
    double mass = m.spec.grain.density * 4.0 / 3.0 * M_PI * kR * kR * kR;
    ContactPair c = MakeContactPair(m.spec.grain, kR, mass, m.spec.grain, kR, mass);
    double tol = safety < 0.1 ? 1e-3 : 5e-3;
    for (double v : {0.05, 1.0}) {
      ImpactRecord r = SphereSphere(m, v);
      std::printf("sphere-sphere safety %.2f v %.2f: t_c %.5f, delta %.5f, F %.5f (ratios to Hertz)\n", safety, v,
                  r.duration / HertzContactDuration(c, v), r.peak_overlap / HertzPeakOverlap(c, v),
                  r.peak_force / PeakForce(c, v));
      EXPECT_NEAR(r.duration / HertzContactDuration(c, v), 1.0, tol) << safety << " " << v;
      EXPECT_NEAR(r.peak_overlap / HertzPeakOverlap(c, v), 1.0, tol) << safety << " " << v;
      EXPECT_NEAR(r.peak_force / PeakForce(c, v), 1.0, tol) << safety << " " << v;
      EXPECT_NEAR(-r.vz / (0.5 * v), 1.0, 1e-3);  // elastic: symmetric Verlet returns the energy
    }
  }
}

TEST(DemEngine, SphereWallElasticImpactMatchesHertz) {
  DemModel m = BuildDemModel(WithFloor(ImpactSpec(1.0, 0.0, false, 0.02)));
  double mass = m.spec.grain.density * 4.0 / 3.0 * M_PI * kR * kR * kR;
  ContactPair c = MakeWallPair(m.spec.grain, kR, mass, m.spec.wall);
  for (double v : {0.05, 1.0}) {
    ImpactRecord r = SphereWall(m, v, 0.0);
    std::printf("sphere-wall v %.2f: t_c %.5f, delta %.5f, F %.5f (ratios to Hertz)\n", v,
                r.duration / HertzContactDuration(c, v), r.peak_overlap / HertzPeakOverlap(c, v),
                r.peak_force / PeakForce(c, v));
    // same reasons as the sphere-sphere test (safety 0.02)
    EXPECT_NEAR(r.duration / HertzContactDuration(c, v), 1.0, 1e-3) << v;
    EXPECT_NEAR(r.peak_overlap / HertzPeakOverlap(c, v), 1.0, 1e-3) << v;
    EXPECT_NEAR(r.peak_force / PeakForce(c, v), 1.0, 1e-3) << v;
    EXPECT_NEAR(r.vz / v, 1.0, 1e-3) << v;
  }
}

// the damping from e (contact.h) reproduces e for Hertz only approximately (exact for a linear
// spring); contact_test measures a few percent, hence 0.06; the restitution is velocity independent
// for this damping form (g_n ~ delta^1/4), checked to 1%
TEST(DemEngine, RestitutionFromDamping) {
  for (double e : {0.5, 0.7, 0.9}) {
    DemModel m = BuildDemModel(WithFloor(ImpactSpec(e, 0.0, false, 0.02)));
    double e_slow = SphereWall(m, 0.1, 0.0).vz / 0.1;
    double e_fast = SphereWall(m, 2.0, 0.0).vz / 2.0;
    std::printf("restitution target %.1f: measured %.4f at 0.1 m/s, %.4f at 2 m/s\n", e, e_slow, e_fast);
    EXPECT_NEAR(e_slow, e, 0.06) << e;
    EXPECT_NEAR(e_fast / e_slow, 1.0, 1e-2) << e;
    DemModel pp = BuildDemModel(ImpactSpec(e, 0.0, false, 0.02));
    EXPECT_NEAR(-SphereSphere(pp, 1.0).vz / 0.5, e, 0.06) << e;
  }
}

// Chung & Ooi (2011) tests 3-4 style: oblique impact on a wall. In gross sliding (v_t/v_n above
// 7/2 mu (1+e) with free rotation) the Coulomb cap holds at every step, so the tangential impulse is
// mu times the normal impulse, Delta v_t = mu (1+e) v_n, and the spin is 5 Delta v_t / (2 R).
// - e = 1 (no damping): the identity holds step by step in the discrete scheme -> round-off, 1e-9.
// - e < 1: as in LIGGGHTS hertz/history and LAMMPS mindlin, the tangential dashpot g_t v_t enters
//   before the Coulomb check and the spring is reset to match the cap; late in unloading the
//   dashpot term leaves the spring pre-stressed backwards and some steps fall below the cap, so the
//   impulse is smaller: measured 0.999 of the bound at e = 0.9 and 0.895 at e = 0.5. The band below
//   (bound - 12%, bound] records that model property.
// - spin: the lever arm is r - delta/2 (not r), so omega R / (5/2 dv_t) is below 1 by ~delta/2R;
//   2e-3 covers the peak overlap delta/R ~ 3e-3 at 1 m/s.
TEST(DemEngine, ObliqueImpactSlidingGivesCoulombImpulse) {
  const double mu = 0.3, v_n = 1.0, v_t = 4.0;
  for (bool rotation : {true, false}) {
    for (double e : {1.0, 0.9, 0.5}) {
      DemModel m = BuildDemModel(WithFloor(ImpactSpec(e, mu, rotation, 0.05)));
      ImpactRecord r = SphereWall(m, v_n, v_t);
      double e_n = r.vz / v_n;  // the normal restitution this contact reaches
      double dvt = v_t - r.vx;
      double ratio = dvt / (mu * (1 + e_n) * v_n);
      std::printf("oblique: rotation %d e %.1f: e_n %.4f, dv_t / (mu (1+e_n) v_n) = %.6f\n", rotation, e, e_n, ratio);
      if (e == 1.0) {
        EXPECT_NEAR(ratio, 1.0, 1e-9) << rotation;
      }
      EXPECT_LE(ratio, 1.0 + 1e-9) << rotation << " " << e;
      EXPECT_GT(ratio, e > 0.8 ? 0.99 : 0.88) << rotation << " " << e;
      if (rotation) {
        EXPECT_NEAR(r.wy * kR / (2.5 * dvt), 1.0, 2e-3);
      } else {
        EXPECT_EQ(r.wy, 0.0);
      }
    }
  }
}

// low incidence (v_t/v_n below the sliding bound): sticking limits the impulse below the Coulomb
// bound; with free rotation the contact-point slip speed is v_t + omega R and Delta v_t = 2/7 of its
// change, and an elastic (Mindlin) recoil can at most reverse the slip (tangential restitution
// <= 1), so 0 < Delta v_t <= 4/7 v_t (Maw, Barber & Fawcett 1976; Chung & Ooi test 4 regime)
TEST(DemEngine, ObliqueImpactStickingStaysBelowCoulomb) {
  const double mu = 0.3, v_n = 1.0;
  DemModel m = BuildDemModel(WithFloor(ImpactSpec(0.9, mu, true, 0.05)));
  for (double v_t : {0.1, 0.3, 0.6}) {
    ImpactRecord r = SphereWall(m, v_n, v_t);
    double dvt = v_t - r.vx;
    EXPECT_GT(dvt, 0.0) << v_t;
    EXPECT_LT(dvt, mu * (1 + r.vz / v_n) * v_n * (1 + 1e-9)) << v_t;
    double beta = 3.5 * dvt / v_t - 1.0;  // tangential restitution of the contact point (Maw et al.)
    std::printf("sticking: v_t/v_n %.1f: dv_t / v_t %.4f, tangential restitution %.3f\n", v_t, dvt / v_t, beta);
    EXPECT_LE(dvt, 4.0 / 7.0 * v_t * (1 + 1e-9)) << v_t;
    if (v_t == 0.1) {
      // sticking throughout: the contact point is a tangential oscillator; with S_t / S_n = 4 G*/E*
      // (both ~ sqrt(delta)) and the effective tangential mass m/(1 + m R^2/I) = 2/7 m, the
      // linear-spring estimate is beta = -cos(pi sqrt(3.5 S_t/S_n)); Hertz and the e = 0.9 damping
      // make it approximate: measured -0.744 vs -0.747; tolerance 0.05
      double kappa_w = 4.0 * m.wall.G_eff / m.wall.E_eff;
      EXPECT_NEAR(beta, -std::cos(M_PI * std::sqrt(3.5 * kappa_w)), 0.05);
    }
  }
}

// the tangential history is carried across contact-list rebuilds: an oblique sphere-sphere impact
// with a skin so small that the list is rebuilt every few steps gives bit-identical results to one
// with no rebuild during the contact
TEST(DemEngine, TangentialHistorySurvivesRebuilds) {
  double out[2][4];
  std::int64_t rebuilds[2] = {0, 0};
  for (int pass = 0; pass < 2; ++pass) {
    DemSpec spec = ImpactSpec(0.7, 0.3, true, 0.05);
    spec.skin_ratio = pass == 0 ? 0.3 : 0.002;
    DemModel m = BuildDemModel(spec);
    DemState s;
    AddParticle(m, s, 0, 0, 0, kR, 0.1, 0, 0.5);
    AddParticle(m, s, 0, 0, 2 * kR + 0.6 * m.dt, kR, -0.1, 0, -0.5);
    DemWorkspace ws;
    DemRunOptions o;
    o.n_steps = 400;
    DemSummary sum = DemAdvance(m, s, ws, o);
    ASSERT_EQ(sum.status, DemStatus::kOk);
    rebuilds[pass] = sum.rebuilds;
    out[pass][0] = s.vx[0];
    out[pass][1] = s.vz[0];
    out[pass][2] = s.wy[0];
    out[pass][3] = s.x[1];
  }
  EXPECT_GE(rebuilds[1], 5);  // ~3 of them while the contact is closed (~140 steps)
  EXPECT_LE(rebuilds[0], 2);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(out[0][k], out[1][k]) << k;
  EXPECT_LT(out[0][0], 0.1);  // friction slowed the tangential motion
}

// spatial sorting keeps the tangential history: the two spheres are swapped by the sort in the middle
// of an oblique contact (particle 0 sits in the higher cell), so the pair's history changes sign;
// the result equals the unsorted run (one contact: the same arithmetic, so to round-off 1e-12)
TEST(DemEngine, SortingKeepsHistory) {
  double out[2][3];
  for (int pass = 0; pass < 2; ++pass) {
    DemModel m = BuildDemModel(ImpactSpec(0.7, 0.3, true, 0.05));
    DemState s;
    AddParticle(m, s, 0, 0, 2 * kR + 0.6 * m.dt + 0.01, kR, -0.1, 0, -0.5);
    AddParticle(m, s, 0, 0, 0.01, kR, 0.1, 0, 0.5);
    AddParticle(m, s, 0.005, 0, 0.0085, kR);  // a bystander that sets the lowest cell
    DemWorkspace ws;
    DemRunOptions o;
    o.n_steps = 70;  // mid contact
    ASSERT_EQ(DemAdvance(m, s, ws, o).status, DemStatus::kOk);
    ASSERT_GT(s.contacts.sx.size(), 0u);
    if (pass == 1) {
      SortParticles(m, s, ws);
      ASSERT_EQ(s.id[2], 0);  // the pair's order is swapped
    }
    o.n_steps = 330;
    ASSERT_EQ(DemAdvance(m, s, ws, o).status, DemStatus::kOk);
    int top = s.id[0] == 0 ? 0 : (s.id[1] == 0 ? 1 : 2);
    out[pass][0] = s.vx[top];
    out[pass][1] = s.vz[top];
    out[pass][2] = s.wy[top];
  }
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(out[0][k], out[1][k], 1e-12 * (std::fabs(out[0][k]) + 1)) << k;
  EXPECT_GT(out[0][0], -0.1);  // friction acted
}

// velocity Verlet is exact for constant acceleration; the deviation is round-off, ~n eps |z|
TEST(DemEngine, FreeFallIsExact) {
  for (double g : {-9.81, -1.62, -147.15}) {
    DemSpec spec;
    spec.gravity[2] = g;
    spec.gravity[0] = 0.1 * g;
    DemModel m = BuildDemModel(spec);
    DemState s;
    AddParticle(m, s, 0.01, 0.02, 1.0, spec.r_min, 0.3, 0.0, 2.0);
    DemWorkspace ws;
    DemRunOptions o;
    o.n_steps = 20000;
    ASSERT_EQ(DemAdvance(m, s, ws, o).status, DemStatus::kOk);
    double t = s.time;
    double z = 1.0 + 2.0 * t + 0.5 * g * t * t, x = 0.01 + 0.3 * t + 0.05 * g * t * t;
    EXPECT_NEAR(s.z[0], z, 1e-11 * (1 + std::fabs(z)));
    EXPECT_NEAR(s.x[0], x, 1e-11 * (1 + std::fabs(x)));
    EXPECT_NEAR(s.vz[0], 2.0 + g * t, 1e-11 * (2.0 + std::fabs(g * t)));
  }
}

// a closed box of N spheres with random velocities: returns the scene
DemState RandomBox(const DemModel& m, int per_side, double L, double speed, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), r(m.spec.r_min, m.spec.r_max);
  DemState s;
  double h = L / per_side;
  for (int i = 0; i < per_side; ++i)
    for (int j = 0; j < per_side; ++j)
      for (int k = 0; k < per_side; ++k)
        AddParticle(m, s, (i + 0.5) * h + 0.1 * h * u(rng), (j + 0.5) * h + 0.1 * h * u(rng),
                    (k + 0.5) * h + 0.1 * h * u(rng), r(rng), speed * u(rng), speed * u(rng), speed * u(rng));
  return s;
}

DemSpec BoxSpec(double L, double e, double mu, bool rotation) {
  DemSpec s;
  s.grain.restitution = s.wall.restitution = e;
  s.grain.friction = s.wall.friction = mu;
  s.rotation_free = rotation;
  s.r_min = 0.8e-3;
  s.r_max = 1.2e-3;
  for (int k = 0; k < 3; ++k) {
    PlaneWall lo, hi;
    for (int q = 0; q < 3; ++q) lo.normal[q] = hi.normal[q] = 0.0, hi.point[q] = L;
    lo.normal[k] = 1.0;
    hi.normal[k] = -1.0;
    s.planes.push_back(lo);
    s.planes.push_back(hi);
  }
  return s;
}

// elastic, frictionless closed box under gravity: kinetic + gravitational + elastic is conserved;
// velocity Verlet conserves a shadow energy, so the deviation is bounded and O(dt^2) during
// contacts: measured max |dE| / E_kin0 = 1.2e-5 at the default step (10000 steps, 8 rebuilds);
// 1e-3 is the band (it leaves room for denser scenes and other seeds)
TEST(DemEngine, EnergyIsConservedInClosedElasticBox) {
  const double L = 0.012;
  DemModel m = BuildDemModel(BoxSpec(L, 1.0, 0.0, false));
  DemState s = RandomBox(m, 4, L, 0.5, 7);
  DemWorkspace ws;
  DemRunOptions o;
  o.n_steps = 100;
  DemEnergy e0 = ComputeEnergy(m, s);
  double E0 = e0.kinetic + e0.gravitational + e0.elastic, worst = 0.0;
  std::int64_t rebuilds = 0;
  for (int n = 0; n < 100; ++n) {
    DemSummary sum = DemAdvance(m, s, ws, o);
    ASSERT_EQ(sum.status, DemStatus::kOk) << sum.message;
    rebuilds += sum.rebuilds;
    DemEnergy e = ComputeEnergy(m, s);
    worst = std::max(worst, std::fabs(e.kinetic + e.gravitational + e.elastic - E0) / e0.kinetic);
  }
  RecordProperty("energy_max_rel_dev", std::to_string(worst));
  std::printf("energy: max |dE|/Ek0 = %.3g over %lld steps, %lld rebuilds\n", worst, (long long)s.step,
              (long long)rebuilds);
  EXPECT_LT(worst, 1e-3);
  EXPECT_GT(rebuilds, 1);  // the skin logic was exercised
}

// with damping and friction the total energy only decreases (up to the same shadow-energy noise)
TEST(DemEngine, DissipativeBoxLosesEnergy) {
  const double L = 0.012;
  DemSpec spec = BoxSpec(L, 0.5, 0.5, true);
  spec.gravity[2] = 0.0;  // no potential energy: the kinetic energy must decay
  DemModel m = BuildDemModel(spec);
  DemState s = RandomBox(m, 4, L, 0.5, 8);
  DemWorkspace ws;
  DemRunOptions o;
  o.n_steps = 2000;
  DemEnergy e0 = ComputeEnergy(m, s);
  double prev = e0.kinetic + e0.gravitational + e0.elastic;
  for (int n = 0; n < 10; ++n) {
    ASSERT_EQ(DemAdvance(m, s, ws, o).status, DemStatus::kOk);
    DemEnergy e = ComputeEnergy(m, s);
    double E = e.kinetic + e.gravitational + e.elastic;
    EXPECT_LT(E, prev + 1e-2 * e0.kinetic);
    prev = E;
  }
  DemEnergy e1 = ComputeEnergy(m, s);
  EXPECT_LT(e1.kinetic, 0.8 * e0.kinetic);
}

// no walls, no gravity: pair forces are stored once and applied as +F/-F, and the torque lever
// arms r - delta/2 sum to the centre distance, so linear and angular momentum are conserved to
// round-off; 1e-12 of the momentum scale sum m |v| (|x| |m v| for the angular one)
TEST(DemEngine, MomentumIsConservedWithoutWalls) {
  DemSpec spec = BoxSpec(0.0, 0.5, 0.5, true);
  spec.planes.clear();
  spec.gravity[2] = 0.0;
  DemModel m = BuildDemModel(spec);
  DemState s = RandomBox(m, 4, 0.016, 0.5, 9);
  // converge on the centre so that there are many collisions
  for (int i = 0; i < s.size(); ++i) {
    s.vx[i] += 0.5 * (0.008 - s.x[i]) / 0.008;
    s.vy[i] += 0.5 * (0.008 - s.y[i]) / 0.008;
    s.vz[i] += 0.5 * (0.008 - s.z[i]) / 0.008;
  }
  DemEnergy e0 = ComputeEnergy(m, s);
  double scale = 0.0;
  for (int i = 0; i < s.size(); ++i) scale += s.mass[i] * std::sqrt(s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]);
  DemWorkspace ws;
  DemRunOptions o;
  o.n_steps = 30000;
  DemSummary sum = DemAdvance(m, s, ws, o);
  ASSERT_EQ(sum.status, DemStatus::kOk) << sum.message;
  DemEnergy e1 = ComputeEnergy(m, s);
  EXPECT_LT(e1.kinetic, 0.95 * e0.kinetic);  // collisions happened
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(e1.momentum[k], e0.momentum[k], 1e-12 * scale) << k;
    EXPECT_NEAR(e1.angular_momentum[k], e0.angular_momentum[k], 1e-12 * scale * 0.02) << k;
  }
}

// same scene on 1 and 2 threads: bit-identical (every particle sums its pair slots in a fixed order)
TEST(DemEngine, DeterministicAcrossThreadCounts) {
  const double L = 0.03;
  DemModel m = BuildDemModel(BoxSpec(L, 0.5, 0.5, true));
  std::uint64_t hash[3];
  for (int t : {1, 2, 3}) {
    DemState s = RandomBox(m, 10, L, 0.3, 11);  // 1000 particles: 3 threads really run
    DemWorkspace ws;
    DemRunOptions o;
    o.n_steps = 1500;
    o.threads = t;
    o.min_particles_per_thread = 1;
    ASSERT_EQ(DemAdvance(m, s, ws, o).status, DemStatus::kOk);
    hash[t - 1] = StateHash(s);
  }
  EXPECT_EQ(hash[0], hash[1]);
  EXPECT_EQ(hash[0], hash[2]);
}

// instability: an overlap beyond 5% of the radius or a non-finite value stops with a status
TEST(DemEngine, InstabilityStopsWithStatus) {
  DemModel m = BuildDemModel(ImpactSpec(0.5, 0.3, true, 0.2));
  DemState s;
  AddParticle(m, s, 0, 0, 0, kR);
  AddParticle(m, s, 0, 0, 1.8 * kR, kR);  // 10% overlap
  DemWorkspace ws;
  DemRunOptions o;
  o.n_steps = 10;
  DemSummary sum = DemAdvance(m, s, ws, o);
  EXPECT_EQ(sum.status, DemStatus::kExcessiveOverlap);
  EXPECT_EQ(sum.steps, 0);  // caught by the set-up evaluation, before the first step
  EXPECT_NE(sum.message.find("overlap"), std::string::npos) << sum.message;
  DemState t;
  AddParticle(m, t, 0, 0, 0, kR, NAN, 0, 0);
  DemWorkspace ws2;
  EXPECT_EQ(DemAdvance(m, t, ws2, o).status, DemStatus::kNonFinite);
}

// after the first call the loop does not allocate (capacity reserved up front)
TEST(DemEngine, NoAllocationInTheStepLoop) {
  const double L = 0.02;
  DemModel m = BuildDemModel(BoxSpec(L, 0.5, 0.5, true));
  DemState s = RandomBox(m, 7, L, 0.3, 12);
  DemWorkspace ws;
  DemRunOptions o;
  o.n_steps = 2000;
  DemSummary sum = DemAdvance(m, s, ws, o);
  EXPECT_GT(sum.rebuilds, 1);
  EXPECT_EQ(sum.growth, 0);
}

// a sorted scene evolves as the unsorted one (per-particle sums change order: round-off only,
// amplified by a few collisions in 1000 steps; 1e-9 of a radius)
TEST(DemEngine, SortingPreservesTheScene) {
  const double L = 0.03;
  DemModel m = BuildDemModel(BoxSpec(L, 0.5, 0.5, true));
  DemState a = RandomBox(m, 8, L, 0.3, 13);
  DemState b = a;
  DemWorkspace wa, wb;
  DemRunOptions o;
  o.n_steps = 500;
  ASSERT_EQ(DemAdvance(m, a, wa, o).status, DemStatus::kOk);
  ASSERT_EQ(DemAdvance(m, b, wb, o).status, DemStatus::kOk);
  SortParticles(m, b, wb);
  ASSERT_EQ(DemAdvance(m, a, wa, o).status, DemStatus::kOk);
  ASSERT_EQ(DemAdvance(m, b, wb, o).status, DemStatus::kOk);
  int moved = 0;
  for (int i = 0; i < b.size(); ++i) {
    int k = b.id[i];
    moved += k != i;
    EXPECT_NEAR(b.x[i], a.x[k], 1e-9 * kR);
    EXPECT_NEAR(b.vz[i], a.vz[k], 1e-9);
    EXPECT_NEAR(b.wx[i], a.wx[k], 1e-6 * (1 + std::fabs(a.wx[k])));
  }
  EXPECT_GT(moved, 0);
}

}  // namespace
}  // namespace burrow::dem
