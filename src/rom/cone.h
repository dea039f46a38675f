// Cone resistance q_c from the spherical cavity limit pressure, and the CPT correlation it is
// cross-checked against.
//
// Symbols (paper / code / unit):
//   q_c        ConeResistance            [Pa]  cone tip resistance
//   p_lim,s    LimitPressure(sphere)     [Pa]  spherical cavity limit pressure (rom/cavity.h)
//   alpha_c    half cone angle           [rad] probe.cone_angle / 2
//   delta      interface friction angle  [rad] tan(delta) = mu_p (probe.friction)
//   I_r        rigidity index            [-]   I_r = G / (sigma_m tan phi) (c = 0)
// Methods:
//   "yu_mitchell":   q_c = p_lim,s (1 + tan(delta) cot(alpha_c))         Ladanyi & Johnston (1974),
//                     Yu & Mitchell (1998) eq. for a rough cone from a spherical cavity
//   "yasufuku_hyde": q_c = p_lim,s / (1 - sin phi)                       Yasufuku & Hyde (1995)
//   "vesic":         q_c = sigma_m N*_sigma, N*_sigma = 3/(3 - sin phi) exp[(pi/2 - phi) tan phi]
//                     tan^2(pi/4 + phi/2) I_r^(4 sin phi / (3 (1 + sin phi)))   Vesic (1977), with
//                     the reduced rigidity index I_rr = I_r (no volumetric strain: dense, dilatant sand)
//   Baldi et al. (1986), normally consolidated silica sand (cross-check only):
//                     q_c [kPa] = 157 sigma_v'[kPa]^0.55 exp(2.41 D_r)
#pragma once

#include <string>

#include "common/soil_state.h"

namespace burrow::rom {

enum class ConeMethod { YuMitchell, YasufukuHyde, Vesic };

/// "yu_mitchell", "yasufuku_hyde", "vesic" (the rom.cone_factor choices).
ConeMethod ParseConeMethod(const std::string& name);

struct ConeSpec {
  double half_angle = 0.0;       ///< [rad] alpha_c, half the apex angle
  double tan_delta = 0.0;        ///< [-] probe-soil friction mu_p = tan(delta)
  double poisson = 0.0;          ///< [-] soil Poisson's ratio (cavity solution)
  ConeMethod method = ConeMethod::YuMitchell;
};

/// [Pa] cone resistance in soil of state `st` (p0, G, phi, psi at the cone's depth).
double ConeResistance(const ConeSpec& cone, const SoilState& st);

/// [-] the bearing factor N_q = exp(pi tan phi) tan^2(pi/4 + phi/2) of a strip on a cohesionless
/// soil (Prandtl 1921, Reissner 1924) at friction angle phi [rad], the cone's bearing cap with
/// rom.cone_wedge_model = "prandtl" (docs/model.md sec. 3.4).
double PrandtlBearingFactor(double phi);

/// [Pa] spherical cavity limit pressure at the soil state (c = 0, initial pressure p0).
double SphericalLimitPressure(const SoilState& st, double poisson);

/// [Pa] Baldi et al. (1986) CPT correlation for NC silica sand.
double BaldiConeResistance(double sigma_v, double relative_density);

}  // namespace burrow::rom
