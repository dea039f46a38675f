// Anchor force-expansion curves: the radial force on the shaft anchor or the tip anchor against
// its expansion ratio ER = a / a0 - 1, at its depth and gravity.
//
//   F(ER) = sum_i w_i 2 pi a0 (1 + ER) p_i(ER)                [N]   Gauss-Legendre over the length
//   p_i(ER) = smin(p_cav(1 + ER; soil at z_i, p_i0), p_w,i)   [Pa]  smooth minimum of exponent m:
//             smin(p, q) = (p^-m + q^-m)^(-1/m)
//   p_cav   Yu & Houlsby (1991) cylindrical cavity (rom/cavity.h), c = 0, phi, psi, G at z_i
//   p_w,i = the shallow wedge's bound for the shaft (rom/wedge.h: N_w sigma_v, or Brinch
//           Hansen's K_q(phi, K0, z_i/D) sigma_v), +inf for the tip   [Pa]
//   p_i0 = K_s sigma_h(z_i)                      (shaft: stress left by the installation)
//   p_i0 = max(sigma_h, chi_T p_lim,sphere(z_i)) (tip: the stress the cone leaves behind it)
// The curve is tabulated once per anchor position on geometric ER nodes and interpolated with a
// monotone (Steffen) spline, so that the cycle's right-hand side costs no cavity solution.
// docs/model.md, sec. 3.
#pragma once

#include <memory>
#include <vector>

#include "common/scene.h"


namespace burrow::rom {

enum class AnchorKind { Shaft, Tip };

/// [-] how far an anchor's curve is tabulated for a device limit ER_max: a margin beyond it so that
/// the C2 / C6 roots are found inside the table.
inline double AnchorTableMax(double ER_max) { return 1.2 * ER_max + 0.05; }

/// Soil state, cavity and cap at one quadrature point of an anchor (for reports and tests).
struct AnchorPoint {
  double z = 0.0;       ///< [m] depth
  double weight = 0.0;  ///< [m] quadrature weight (length share)
  double p0 = 0.0;      ///< [Pa] initial cavity pressure p_i0
  double p_w = 0.0;     ///< [Pa] wedge cap
  double p_lim = 0.0;   ///< [Pa] cylindrical cavity limit pressure
  double G = 0.0;       ///< [Pa] shear modulus
};

class AnchorCurve {
 public:
  /// The anchor of radius a0 [m] spanning depths z_top..z_bot [m] (z_bot > z_top >= 0), with the
  /// curve tabulated up to ER_table_max [-]. `pushed` false: the tip anchor's soil was not passed
  /// by a pushed cone (the first cycle of a probe wished in place) and starts at rest, p0 = sigma_h.
  AnchorCurve(const Scene& scene, AnchorKind kind, double z_top, double z_bot, double a0, double ER_table_max,
              bool pushed = true);
  ~AnchorCurve();
  AnchorCurve(AnchorCurve&&) noexcept;
  AnchorCurve& operator=(AnchorCurve&&) noexcept;

  /// [N] radial force at expansion ratio ER in [0, ER_table_max] (clamped outside).
  double Force(double ER) const;
  /// [N] dF/dER.
  double Stiffness(double ER) const;
  /// [-] ER at which the force is F [N] (clamped to the tabulated range).
  double Expansion(double F) const;
  /// [N] F evaluated without the table (all cavity solutions), for checks.
  double ForceExact(double ER) const;

  double ER_table_max() const { return ER_max_; }
  double a0() const { return a0_; }
  double length() const { return z_bot_ - z_top_; }
  /// [Pa] the shear modulus averaged over the anchor's length (its quadrature points)
  double MeanShearModulus() const;
  /// [N] the limit of F as ER grows for the original area 2 pi a0 h (sum of capped limit pressures).
  double LimitForceOriginalArea() const;
  const std::vector<AnchorPoint>& points() const { return points_; }

 private:
  // [N] F at a / a0 = ratio from the quadrature points' pressures p[i * stride] [Pa]
  double ForceFromPressures(double ratio, const double* p, size_t stride) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double a0_, z_top_, z_bot_, ER_max_;
  std::vector<AnchorPoint> points_;
};

/// [N] F_S,r,peak: the shaft anchor's steady force of the constant-velocity expansion, its curve at
/// The shaft anchor of the scene's probe closed with its cone point at ip.depth (the cycle's
/// start), tabulated to AnchorTableMax(cycle.ER_S_max).
AnchorCurve ShaftAnchorAtInstallDepth(const Scene& scene);

/// The first cycle's tip anchor after the tip advanced `tip_advance` [m] in TPO from ip.depth,
/// tabulated to AnchorTableMax(cycle.ER_T_max): the curve the first TAE expands against (its soil
/// at rest when the probe was wished in place).
AnchorCurve TipAnchorAfterAdvance(const Scene& scene, double tip_advance);

/// [N/m] How much a held shaft anchor's radial force falls per metre of the tip anchor's radial
/// expansion below it (rom.tip_shaft_interaction = "elastic"): the source method (Sagaseta 1987;
/// Sagaseta, Whittle & Santagata 1997) takes the expanding tip anchor (radius a, length h_T) as a
/// line of dilatation centres on the axis, u_T a / 2 per unit length, which gives the plane-strain
/// cavity field u = u_T a / r beside it. At the held shaft wall (radius r, heights s above the tip
/// anchor's top) the soil's pressure changes by the field's radial stress less what the wall's
/// fixity takes back (2 G u_r / r, the elastic cavity's stiffness):
///   dp(s) = -G u_T a [m(s) - m(s + h_T)],  m(s) = s / (r^2 + s^2)^(3/2),
/// a relief that peaks at s = r / sqrt(2). Over the shaft, s from `gap` to gap + h_S, with the
/// shaft's mean shear modulus G [Pa]:
///   k = 2 pi G a r [1/rho(s0) - 1/rho(s1) - 1/rho(s0 + h_T) + 1/rho(s1 + h_T)],  rho(s) = sqrt(r^2 + s^2).
double TipShaftUnloadingStiffness(double G, double a, double h_T, double r, double h_S, double gap);

/// rom.peak_expansion (the SE target is ShaftAnchorTarget of common/cycle_rules.h on it).
inline double ShaftPeakForce(const AnchorCurve& shaft, const RomSpec& rom) { return shaft.Force(rom.peak_expansion); }

}  // namespace burrow::rom
