// Initial penetration (IP): the probe is pushed at constant velocity to ip.depth; the resisting
// forces grow with depth (Wang et al. 2024, sec. 3 and 4.1, Figs. 2, 5, 6).
//
//   Q_T = F_Tcone,z + F_Tcyl,z + F_N,z                                         [N]
//       F_Tcone,z = q_c A_cone,  q_c = smin(q_cav(z_c), N_c sigma_v(z_c)) at the cone centroid z_c:
//       the cavity-based resistance of rom/cone.h capped smoothly (exponent m = rom.wedge_sharpness)
//       by a shallow bearing failure to the surface, N_c = rom.cone_wedge_factor, or with
//       rom.cone_wedge_model = "prandtl" Prandtl's N_q(phi) (rom/cone.h PrandtlBearingFactor)
//       F_Tcyl,z + F_N,z = int tan(delta) sigma_r,T 2 pi R_c dz over tip cylinder and neck,
//       sigma_r,T = max(sigma_h, chi_T p_lim,sphere)   (the stress the cone leaves behind it;
//       sigma_h where no pushed cone has passed: a probe wished in place)
//   Q_S = F_S,z + F_S,bot,z                                                    [N]
//       F_S,z = int tan(delta) K_s sigma_h 2 pi R_S dz over the embedded shaft
//       F_S,bot,z = p_lim,sphere(z_shaft_bot) A_shoulder (the shoulder bears like a small base)
// Integrals by Gauss-Legendre over the embedded part of each segment.
#pragma once

#include <vector>

#include "common/scene.h"

namespace burrow::rom {

struct PenetrationForces {
  double z = 0.0;       ///< [m] cone-point depth
  double F_cone = 0.0;  ///< [N] F_Tcone,z
  double F_tip = 0.0;   ///< [N] F_Tcyl,z + F_N,z (friction on tip cylinder and neck)
  double F_shaft = 0.0; ///< [N] F_S,z (shaft friction)
  double F_bot = 0.0;   ///< [N] F_S,bot,z (shoulder bearing)
  double q_c = 0.0;     ///< [Pa] cone resistance
  double Q_T() const { return F_cone + F_tip; }    ///< [N] tip resistance
  double Q_S() const { return F_shaft + F_bot; }   ///< [N] shaft resistance
};

/// Forces with the closed probe's cone point at depth z [m] > 0. `pushed` false: no pushed cone
/// has passed the tip cylinder's soil (the first cycle of a probe wished in place), which is at
/// rest (sigma_r,T = sigma_h).
PenetrationForces PenetrationAt(const Scene& scene, double z, bool pushed = true);

/// [N/m] the shaft's resistance in SR per metre it has advanced, with rom.retraction_resistance =
/// "passive_entry" (docs/model.md sec. 4, "The shaft in SR"): the shaft's lower end enters the soil
/// around the neck, whose radius is the cone's, and pushes it outward by R_S - R_c; on that length the
/// lateral stress is the passive limit K_p sigma_v, K_p = (1 + sin phi) / (1 - sin phi) (Rankine), and
/// the shaft slides on it with tan delta = probe.friction. Above, the shaft slides in the cavity it
/// expanded and contracted (SC), whose soil has come off its wall: no resistance. So Q_S(s) = tan delta
/// K_p sigma_v(z) 2 pi R_S s after s of advance, z [m] the shaft bottom's depth.
double PassiveEntryRate(const Scene& scene, double z);

/// The IP curve at `points` + 1 depths from the surface to ip.depth.
std::vector<PenetrationForces> PenetrationCurve(const Scene& scene, int points);

}  // namespace burrow::rom
