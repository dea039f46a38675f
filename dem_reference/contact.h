// Hertz-Mindlin contact between spheres (and a sphere and a rigid wall), as in LIGGGHTS
// `pair gran model hertz tangential history` and LAMMPS `pair granular hertz/material ... mindlin`.
// Material inputs are physical; the constants of a contact kind are derived once (MakeContactPair,
// MakeWallPair -> PairConstants -> ContactLaw) and the force is a stateless kernel over them, split
// as in LAMMPS GRANULAR into a normal (Hertz), a damping and a tangential (Mindlin) sub-model. The
// kernel is the one contact law of the DEM: the engine's step loop, the energy bookkeeping and the
// static measurements of a bed all call it.
//
// Symbols (code name, unit):
//   E*   effective Young's modulus   ContactPair::E_eff  [Pa]   1/E* = sum (1 - nu_i^2) / E_i
//   G*   effective shear modulus     ContactPair::G_eff  [Pa]   1/G* = sum 2 (2 - nu_i)(1 + nu_i) / E_i
//   R*   effective radius            ContactPair::R_eff  [m]    1/R* = 1/R_1 + 1/R_2 (wall: R_2 = inf)
//   m*   effective mass              ContactPair::m_eff  [kg]   1/m* = 1/m_1 + 1/m_2 (wall: m_2 = inf)
//   beta damping ratio from e        ContactPair::beta   [-]    beta = ln e / sqrt(ln^2 e + pi^2)
//   S_n  normal contact stiffness    HertzStiffness      [N/m]  2 E* sqrt(R* delta)
//   k_n  Hertz normal coefficient                        [N/m]  4/3 E* sqrt(R* delta) = 2/3 S_n
//   S_t  tangential stiffness        MindlinStiffness    [N/m]  8 G* sqrt(R* delta) = (4 G* / E*) S_n
//   g_n  normal damping              NormalDamping       [N s/m] -2 sqrt(5/6) beta sqrt(S_n m*)
//   g_t  tangential damping          MindlinDamping      [N s/m] -2 sqrt(5/6) beta sqrt(S_t m*) = g_n sqrt(S_t / S_n)
//   xi   tangential displacement     (sx, sy, sz)        [m]
// Normal force F_n = max(0, k_n delta + g_n delta_dot); tangential force F_t = -S_t xi - g_t v_t with
// |F_t| <= mu F_n (Coulomb). Elastic energy: 8/15 E* sqrt(R*) delta^5/2 = 2/5 k_n delta^2, and
// 1/2 S_t |xi|^2.
// Analytic elastic impact (Hertz; Johnson 1985, ch. 11): peak overlap
//   delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5), duration t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5).
// Rayleigh time step for a sphere: T_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766).
#pragma once

#include <algorithm>
#include <cmath>

namespace burrow::dem {

struct Material {
  double youngs_modulus = 0.0;  ///< [Pa] Young's modulus E (> 0)
  double poisson = 0.0;         ///< [-] Poisson's ratio nu in [0, 0.5)
  double density = 0.0;         ///< [kg/m3] material density (> 0)
  double restitution = 0.0;     ///< [-] normal coefficient of restitution e in (0, 1]
  double friction = 0.0;        ///< [-] Coulomb friction coefficient mu >= 0
};

/// Builds a material from the shear modulus, as the study's Table 1 gives it (E = 2 G (1 + nu)).
Material MaterialFromShearModulus(double G, double nu, double density, double restitution, double friction);

/// Derived constants of one contact pair, computed once.
struct ContactPair {
  double E_eff = 0.0;   ///< [Pa] effective Young's modulus E*
  double G_eff = 0.0;   ///< [Pa] effective shear modulus G*
  double R_eff = 0.0;   ///< [m] effective radius R*
  double m_eff = 0.0;   ///< [kg] effective mass m*
  double beta = 0.0;    ///< [-] damping ratio from restitution (<= 0)
  double friction = 0.0;  ///< [-] pair friction (the smaller of the two, as LIGGGHTS' default mixing)
};

/// Sphere-sphere pair (radii [m], masses [kg]).
ContactPair MakeContactPair(const Material& a, double R_a, double m_a, const Material& b, double R_b, double m_b);
/// Sphere against a rigid wall of material `wall` (infinite radius and mass).
ContactPair MakeWallPair(const Material& sphere, double R, double m, const Material& wall);

/// Constants shared by all contacts of one kind (particle-particle, particle-wall, particle-probe);
/// R* and m* are per pair and go into the kernel with each contact.
struct PairConstants {
  double E_eff = 0.0;     ///< [Pa] E*
  double G_eff = 0.0;     ///< [Pa] G*
  double beta = 0.0;      ///< [-] damping ratio from restitution (<= 0)
  double friction = 0.0;  ///< [-] Coulomb friction mu
};

/// The material constants of a pair without its R* and m*.
PairConstants ConstantsOf(const ContactPair& c);

/// The kernel's parameters: the constants of one contact kind in the form the kernel uses them.
struct ContactLaw {
  double two_E = 0.0;     ///< [Pa] 2 E*: S_n = 2 E* sqrt(R* delta)
  double damp = 0.0;      ///< [-] -2 sqrt(5/6) beta (>= 0): g_n = damp sqrt(S_n m*)
  double st_sn = 0.0;     ///< [-] S_t / S_n = 4 G* / E*
  double gt_gn = 0.0;     ///< [-] g_t / g_n = sqrt(S_t / S_n): saves a third square root per contact
  double friction = 0.0;  ///< [-] mu
};

/// The kernel's parameters for a contact kind (once per kind, not per contact).
ContactLaw MakeContactLaw(const PairConstants& c);
/// The same for one pair (its R* and m* are passed to the kernel separately).
inline ContactLaw MakeContactLaw(const ContactPair& c) { return MakeContactLaw(ConstantsOf(c)); }

// ---- normal sub-model (Hertz) ----

/// [N/m] normal contact stiffness S_n = 2 E* sqrt(R* delta) at overlap delta [m] > 0.
inline double HertzStiffness(const ContactLaw& law, double R_eff, double delta) {
  return law.two_E * std::sqrt(R_eff * delta);
}
/// [N] elastic normal force k_n delta = 2/3 S_n delta.
inline double HertzElasticForce(double S_n, double delta) { return (2.0 / 3.0) * S_n * delta; }
/// [J] elastic energy of the normal spring, 8/15 E* sqrt(R*) delta^5/2 = 2/5 k_n delta^2.
inline double HertzElasticEnergy(double S_n, double delta) { return 0.4 * HertzElasticForce(S_n, delta) * delta; }

// ---- damping sub-model ----

/// [N s/m] normal damping g_n = -2 sqrt(5/6) beta sqrt(S_n m*) (>= 0 as beta <= 0).
inline double NormalDamping(const ContactLaw& law, double S_n, double m_eff) {
  return law.damp * std::sqrt(S_n * m_eff);
}

/// [N] normal force (positive = repulsive) at overlap delta [m] > 0 and overlap rate delta_dot
/// [m/s] (positive when approaching): k_n delta + g_n delta_dot, never attractive.
inline double HertzNormalForce(double S_n, double g_n, double delta, double delta_dot) {
  // a damped Hertz contact may pull at the end of unloading; a dry contact cannot
  return std::max(0.0, HertzElasticForce(S_n, delta) + g_n * delta_dot);
}

// ---- tangential sub-model (Mindlin, with history) ----

/// [N/m] tangential stiffness S_t = 8 G* sqrt(R* delta).
inline double MindlinStiffness(const ContactLaw& law, double S_n) { return law.st_sn * S_n; }
/// [N s/m] tangential damping g_t = -2 sqrt(5/6) beta sqrt(S_t m*).
inline double MindlinDamping(const ContactLaw& law, double g_n) { return law.gt_gn * g_n; }
/// [J] elastic energy of the tangential spring, 1/2 S_t |xi|^2.
inline double MindlinElasticEnergy(double S_t, double sx, double sy, double sz) {
  return 0.5 * S_t * (sx * sx + sy * sy + sz * sz);
}

/// A contact force [N] on the first body of a contact.
struct ContactForce {
  double fx, fy, fz;
};

/// Mindlin tangential force [N] on body 1 (LIGGGHTS hertz/history): the displacement xi (*sx, *sy,
/// *sz) [m] is rotated into the tangent plane of the unit normal n, keeping its length, incremented
/// by v_t dt (v_t [m/s]: tangential velocity of body 1's contact point relative to body 2's; dt = 0
/// reads the history without advancing it); F_t = -S_t xi - g_t v_t, capped at mu F_n, and then
/// xi is set so that the spring gives the capped force. Updates xi.
[[gnu::always_inline]] inline ContactForce MindlinForce(const ContactLaw& law, double S_t, double g_t, double Fn,
                                                        double nx, double ny, double nz, double vtx, double vty,
                                                        double vtz, double dt, double* sx, double* sy, double* sz) {
  // rotate the stored displacement into the current tangent plane, keeping its length
  double s0x = *sx, s0y = *sy, s0z = *sz;
  double len2 = s0x * s0x + s0y * s0y + s0z * s0z;
  double sn = s0x * nx + s0y * ny + s0z * nz;
  s0x -= sn * nx;
  s0y -= sn * ny;
  s0z -= sn * nz;
  double plen2 = s0x * s0x + s0y * s0y + s0z * s0z;
  if (plen2 > 0.0 && sn != 0.0) {
    double k = std::sqrt(len2 / plen2);
    s0x *= k;
    s0y *= k;
    s0z *= k;
  }
  s0x += vtx * dt;
  s0y += vty * dt;
  s0z += vtz * dt;
  double ftx = -S_t * s0x - g_t * vtx, fty = -S_t * s0y - g_t * vty, ftz = -S_t * s0z - g_t * vtz;
  double ft2 = ftx * ftx + fty * fty + ftz * ftz;
  double limit = law.friction * Fn;
  if (ft2 > limit * limit) {
    // Coulomb: cap the force and set xi so that the spring gives the capped force
    double k = ft2 > 0.0 ? limit / std::sqrt(ft2) : 0.0;
    ftx *= k;
    fty *= k;
    ftz *= k;
    s0x = -(ftx + g_t * vtx) / S_t;
    s0y = -(fty + g_t * vty) / S_t;
    s0z = -(ftz + g_t * vtz) / S_t;
  }
  *sx = s0x;
  *sy = s0y;
  *sz = s0z;
  return ContactForce{ftx, fty, ftz};
}

// ---- the whole contact ----

/// Hertz-Mindlin force [N] on body 1 of a contact with overlap delta [m] > 0: n (unit) points from
/// body 1 to body 2, (vrx, vry, vrz) [m/s] is the velocity of body 1's contact point relative to
/// body 2's, R_eff [m] and m_eff [kg] the pair's R* and m* (a wall: the sphere's R and m). With
/// kTangential the Mindlin force is added and the displacement (*sx, *sy, *sz) updated (MindlinForce);
/// without, the s pointers are not touched (may be null).
template <bool kTangential>
[[gnu::always_inline]] inline ContactForce HertzMindlin(const ContactLaw& law, double R_eff, double m_eff, double nx,
                                                        double ny, double nz, double delta, double vrx, double vry,
                                                        double vrz, double dt, double* sx, double* sy, double* sz) {
  double vn = vrx * nx + vry * ny + vrz * nz;  // overlap rate, > 0 approaching
  double S_n = HertzStiffness(law, R_eff, delta);
  double g_n = NormalDamping(law, S_n, m_eff);
  double Fn = HertzNormalForce(S_n, g_n, delta, vn);
  ContactForce out{-Fn * nx, -Fn * ny, -Fn * nz};
  if constexpr (kTangential) {
    double vtx = vrx - vn * nx, vty = vry - vn * ny, vtz = vrz - vn * nz;
    ContactForce ft = MindlinForce(law, MindlinStiffness(law, S_n), MindlinDamping(law, g_n), Fn, nx, ny, nz, vtx,
                                   vty, vtz, dt, sx, sy, sz);
    out.fx += ft.fx;
    out.fy += ft.fy;
    out.fz += ft.fz;
  }
  return out;
}

/// The static force [N] of a resting contact (dashpots left out): the elastic Hertz normal force
/// along -n plus the Mindlin spring -S_t xi, on body 1; n as in HertzMindlin, xi [m] (null: no
/// tangential spring).
inline ContactForce StaticContactForce(const ContactLaw& law, double R_eff, double nx, double ny, double nz,
                                       double delta, const double* xi) {
  const double S_n = HertzStiffness(law, R_eff, delta), Fn = HertzElasticForce(S_n, delta);
  const double S_t = xi ? MindlinStiffness(law, S_n) : 0.0;
  const double x0 = xi ? xi[0] : 0.0, x1 = xi ? xi[1] : 0.0, x2 = xi ? xi[2] : 0.0;
  return ContactForce{-Fn * nx - S_t * x0, -Fn * ny - S_t * x1, -Fn * nz - S_t * x2};
}

/// [J] elastic energy stored in a contact: Hertz 8/15 E* sqrt(R*) delta^5/2 + Mindlin 1/2 S_t |xi|^2
/// (xi [m] null: no tangential spring).
inline double ContactElasticEnergy(const ContactLaw& law, double R_eff, double delta, const double* xi) {
  const double S_n = HertzStiffness(law, R_eff, delta);
  double U = HertzElasticEnergy(S_n, delta);
  if (xi) U += MindlinElasticEnergy(MindlinStiffness(law, S_n), xi[0], xi[1], xi[2]);
  return U;
}

// ---- analytic results ----

/// [m] analytic peak overlap of an elastic impact at approach speed v [m/s].
double HertzPeakOverlap(const ContactPair& c, double v);
/// [m/s] the approach speed of an elastic impact whose peak overlap is delta [m] (the inverse of
/// HertzPeakOverlap).
double HertzImpactSpeed(const ContactPair& c, double delta);
/// [s] analytic duration of an elastic impact at approach speed v [m/s].
double HertzContactDuration(const ContactPair& c, double v);
/// [s] Rayleigh wave time of a sphere of radius R of material m.
double RayleighTime(const Material& m, double R);

/// Checks a material; throws InputError naming `field`.
void ValidateMaterial(const Material& m, const char* field);

}  // namespace burrow::dem
