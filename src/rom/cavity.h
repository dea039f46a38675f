// Quasi-static expansion of a cylindrical or spherical cavity in a dilatant, cohesive-frictional
// Mohr-Coulomb soil: the large-strain closed form of Yu & Houlsby (1991), Geotechnique 41(2),
// 173-183 (also Yu 2000, "Cavity expansion methods in geomechanics", ch. 5), and its small-strain
// counterpart. Compression positive; the cavity expands from radius a0 under the isotropic
// initial pressure p0. docs/cavity.md has the derivation, the numerical method and its accuracy.
//
// Symbols (paper -> code name, unit):
//   k        CavityModel::k          [-]   1 cylinder (plane strain), 2 sphere
//   phi      CavitySoil::phi         [rad] friction angle
//   psi      CavitySoil::psi         [rad] dilation angle
//   C        CavitySoil::c           [Pa]  cohesion
//   G        CavitySoil::G           [Pa]  shear modulus
//   nu       CavitySoil::nu          [-]   Poisson's ratio
//   p0       CavitySoil::p0          [Pa]  initial isotropic pressure
//   E        CavityModel::E          [Pa]  Young's modulus 2 G (1 + nu)
//   alpha    CavityModel::alpha      [-]   (1 + sin phi) / (1 - sin phi); yield sigma_r = alpha sigma_t + Y
//   beta     CavityModel::beta       [-]   (1 + sin psi) / (1 - sin psi); flow beta de_r^p + k de_t^p = 0
//   Y        CavityModel::Y          [Pa]  2 C cos phi / (1 - sin phi)
//   -        CavityModel::T0         [Pa]  Y + (alpha - 1) p0
//   p1y      CavityModel::p1y        [Pa]  first-yield pressure p0 + k T0 / (k + alpha)
//   delta    CavityModel::delta      [-]   T0 / (2 (k + alpha) G): hoop strain at first yield
//   gamma    CavityModel::gamma      [-]   alpha (beta + k) / (k (alpha - 1) beta)
//   eta      CavityModel::eta        [-]   exp{(beta + k)(1 - 2 nu)[1 + (2 - k) nu] T0 / (E (alpha - 1) beta)}
//   xi       CavityModel::xi         [-]   elastic-strain coefficient of the series (docs/cavity.md)
//   R        -                       [-]   (Y + (alpha - 1) p) / (Y + (alpha - 1) p1y), 1 at first yield
//   R_lim    CavityModel::R_lim      [-]   R at the limit (a / a0 -> infinity)
//   Lambda1  -                       [-]   series sum_n xi^n / n! (R^(n - gamma) - 1) / (n - gamma)
//   a / a0   a_over_a0               [-]   expansion ratio of the cavity radius
//   c / a0   PlasticRadius           [-]   radius of the elastic-plastic boundary over a0
// The large-strain pressure-expansion relation (Yu & Houlsby 1991, their closed-form solution;
// equation numbers are not quoted here because they were not checked against the paper; the
// formula was re-derived and verified numerically, docs/cavity.md):
//   (a / a0)^((beta + k) / beta) = R^(-gamma) / [(1 - delta)^((beta + k) / beta) - (gamma / eta) Lambda1(R)]
// and in the plastic zone (c / a)^(k (alpha - 1) / alpha) = R (equilibrium + yield).
#pragma once

#include <memory>

namespace burrow {

enum class CavityGeometry { Cylinder = 1, Sphere = 2 };

/// Soil parameters of the cavity model. SI units; angles in radians.
struct CavitySoil {
  double phi = 0.0;  ///< [rad] friction angle, in (0, 50 deg]
  double psi = 0.0;  ///< [rad] dilation angle, in [0, phi]
  double c = 0.0;    ///< [Pa] cohesion, >= 0
  double G = 0.0;    ///< [Pa] shear modulus, > 0 (and stiff enough, see MakeCavityModel)
  double nu = 0.0;   ///< [-] Poisson's ratio, in [0, 0.5)
  double p0 = 0.0;   ///< [Pa] initial isotropic pressure, > 0
};

struct CavityTable;  // interpolation table of the inverse p(a/a0); defined in cavity.cpp

/// Whether MakeCavityModel builds the inverse table that CavityPressure needs.
enum class CavityInverse { Table, None };

/// Constants of the Yu-Houlsby solution, built once by MakeCavityModel; immutable afterwards
/// (copies share the table; safe to use from several threads).
struct CavityModel {
  CavityGeometry geometry = CavityGeometry::Cylinder;
  CavitySoil soil;
  double k = 1.0;          ///< [-] 1 cylinder, 2 sphere
  double alpha = 1.0;      ///< [-] (1 + sin phi) / (1 - sin phi)
  double beta = 1.0;       ///< [-] (1 + sin psi) / (1 - sin psi)
  double Y = 0.0;          ///< [Pa] 2 c cos phi / (1 - sin phi)
  double E = 0.0;          ///< [Pa] Young's modulus 2 G (1 + nu)
  double T0 = 0.0;         ///< [Pa] Y + (alpha - 1) p0
  double p1y = 0.0;        ///< [Pa] cavity pressure at first yield
  double delta = 0.0;      ///< [-] T0 / (2 (k + alpha) G)
  double gamma = 0.0;      ///< [-] alpha (beta + k) / (k (alpha - 1) beta)
  double eta = 1.0;        ///< [-] see the symbol table
  double xi = 0.0;         ///< [-] see the symbol table
  double q = 1.0;          ///< [-] (beta + k) / beta, exponent of a / a0
  double m = 1.0;          ///< [-] k (alpha - 1) / alpha = q / gamma, exponent of c / a in R
  double eps0 = 0.0;       ///< [-] eta (1 - delta)^q - 1 (kept apart: it is O(delta) and cancels)
  double x_yield = 1.0;    ///< [-] a / a0 at first yield, 1 / (1 - delta)
  double dp_dR = 0.0;      ///< [Pa] dp / dR = (Y + (alpha - 1) p1y) / (alpha - 1)
  double R_lim = 1.0;      ///< [-] R at the limit pressure
  double p_lim = 0.0;      ///< [Pa] limit pressure (a / a0 -> infinity)
  std::shared_ptr<const CavityTable> table;  ///< inverse table (internal)
};

/// Validates the soil and builds the model (root of the limit, inverse table; ~0.1 ms).
/// Throws InputError naming the field, its value and the allowed range; also for soils outside
/// the model's validity: delta >= 0.1 (G too small for the small-strain elastic zone) and
/// xi > 100 (nearly frictionless cohesive soils with soft elasticity, where the series diverges
/// in cost). docs/cavity.md, sec. 4.
/// With CavityInverse::None the inverse table is not built (a few us instead of ~15 us): enough
/// for LimitPressure, FirstYieldPressure, CavityExpansion and PlasticRadius, not CavityPressure.
CavityModel MakeCavityModel(CavityGeometry geometry, const CavitySoil& soil,
                            CavityInverse inverse = CavityInverse::Table);

/// [Pa] cavity pressure at expansion ratio a_over_a0 >= 1 (may be +inf: gives p_lim): elastic
/// below first yield, (a - a0) / a = (p - p0) / (2 k G) (the displacement measured at the current
/// radius, as in the closed form, so p is continuous at first yield), Yu-Houlsby large strain
/// beyond. Cheap (spline + one Newton polish, ~0.2 us); relative error vs the exact root ~1e-15
/// in ordinary soils (docs/cavity.md, sec. 4). Throws NumericalError for a_over_a0 < 1 or NaN.
double CavityPressure(const CavityModel& model, double a_over_a0);

/// [Pa] cavity pressures p[i] at expansion ratios x[i] >= 1 (i < n): the values of CavityPressure
/// (to ~1e-15 relative), also for a model built with CavityInverse::None. Without the table each
/// plastic root is found by Newton from the previous one, so ascending x cost ~3 evaluations of
/// the closed form each: cheaper than building the table (77) when only a few dozen pressures of
/// one model are needed (the anchor curves, rom/anchor.h). Throws NumericalError for x < 1 or NaN.
void CavityPressures(const CavityModel& model, const double* x, int n, double* p);

/// [-] expansion ratio a / a0 at cavity pressure p [Pa] in [p0, p_lim] (closed form; +inf at
/// p_lim). Throws NumericalError for p outside [p0, p_lim] or NaN.
double CavityExpansion(const CavityModel& model, double p);

/// [Pa] limit pressure p_lim (a / a0 -> infinity).
double LimitPressure(const CavityModel& model);

/// [Pa] cavity pressure at first yield p1y.
double FirstYieldPressure(const CavityModel& model);

/// [-] c / a0, radius of the elastic-plastic boundary over a0 at expansion ratio a_over_a0
/// (equals a_over_a0 before first yield; +inf at a_over_a0 = +inf).
double PlasticRadius(const CavityModel& model, double a_over_a0);

/// [-] small-strain a / a0 at cavity pressure p [Pa] >= p0: the same elastic zone, yield and
/// flow rule with infinitesimal strains (Carter, Booker & Yeung 1986 type solution; no limit
/// pressure: a / a0 grows without bound as p grows). docs/cavity.md, sec. 3.
double SmallStrainCavityExpansion(const CavityModel& model, double p);

/// [Pa] small-strain cavity pressure at a_over_a0 >= 1 (root of SmallStrainCavityExpansion).
double SmallStrainCavityPressure(const CavityModel& model, double a_over_a0);

/// [Pa] reference inverse of CavityExpansion by a bracketed Brent root (no table; ~3 us):
/// the ground truth the tests and docs measure CavityPressure against.
double CavityPressureExact(const CavityModel& model, double a_over_a0);

}  // namespace burrow
