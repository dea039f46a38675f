#include "rom/penetration.h"

#include "rom/smooth_min.h"

#include <algorithm>
#include <cmath>
#include <gsl/gsl_integration.h>

#include "common/error.h"
#include "common/soil_state.h"
#include "rom/cone.h"
#include "rom/probe_geometry.h"

namespace burrow::rom {
namespace {

// Gauss-Legendre integral of f over [a, b] with n points (0 when the segment is above ground)
template <class F>
double Integrate(double a, double b, int n, F f) {
  a = std::max(a, 0.0);
  if (b <= a) return 0.0;
  gsl_integration_glfixed_table* t = gsl_integration_glfixed_table_alloc(n);
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    double x, w;
    gsl_integration_glfixed_point(a, b, i, &x, &w, t);
    sum += w * f(x);
  }
  gsl_integration_glfixed_table_free(t);
  return sum;
}

}  // namespace

PenetrationForces PenetrationAt(const Scene& s, double z, bool pushed) {
  BURROW_ASSERT(z > 0.0, "the cone point must be below the surface");
  ProbeGeometry g = MakeProbeGeometry(s.probe);
  PartDepths d = DepthsClosed(g, z);
  ConeSpec cone{g.alpha_c, s.probe.friction, s.soil.poisson, ParseConeMethod(s.rom.cone_factor)};
  int n = s.rom.quadrature_points;
  double tan_delta = s.probe.friction;

  PenetrationForces f;
  f.z = z;
  // the cone: resistance at the depth of its centroid's soil, at least a small depth for z -> 0
  double z_cone = std::max(z - g.h_cone / 3.0, 0.25 * z);
  // the cavity-based cone resistance, capped smoothly by shallow bearing failure to the surface
  SoilState st_cone = SoilStateAt(s.soil, s.gravity, z_cone);
  double q_cav = ConeResistance(cone, st_cone);
  const double N_c =
      s.rom.cone_wedge_model == "prandtl" ? PrandtlBearingFactor(st_cone.strength.phi) : s.rom.cone_wedge_factor;
  double q_w = N_c * st_cone.sigma_v;
  double m = s.rom.wedge_sharpness;
  f.q_c = SmoothMin(q_cav, q_w, m);
  f.F_cone = f.q_c * g.A_cone;
  // friction on tip cylinder and neck (same radius), under the stress the cone leaves
  f.F_tip = Integrate(d.shaft_bot, d.tip_bot, n, [&](double zz) {
    SoilState st = SoilStateAt(s.soil, s.gravity, zz);
    double sigma_r = pushed ? std::max(st.sigma_h, s.rom.tip_stress_fraction * SphericalLimitPressure(st, s.soil.poisson))
                            : st.sigma_h;
    return tan_delta * sigma_r * 2.0 * M_PI * g.R_c;
  });
  // shaft friction and shoulder bearing
  f.F_shaft = Integrate(d.shaft_top, d.shaft_bot, n, [&](double zz) {
    SoilState st = SoilStateAt(s.soil, s.gravity, zz);
    return tan_delta * s.rom.shaft_stress_factor * st.sigma_h * 2.0 * M_PI * g.R_S;
  });
  if (d.shaft_bot > 0.0)
    f.F_bot = SphericalLimitPressure(SoilStateAt(s.soil, s.gravity, d.shaft_bot), s.soil.poisson) * g.A_shoulder;
  return f;
}

double PassiveEntryRate(const Scene& s, double z) {
  BURROW_ASSERT(z > 0.0, "the shaft bottom must be below the surface");
  const SoilState st = SoilStateAt(s.soil, s.gravity, z);
  const double sin_phi = std::sin(st.strength.phi);
  const double K_p = (1.0 + sin_phi) / (1.0 - sin_phi);
  return s.probe.friction * K_p * st.sigma_v * M_PI * s.probe.shaft_diameter;
}

std::vector<PenetrationForces> PenetrationCurve(const Scene& s, int points) {
  BURROW_ASSERT(points >= 1, "need at least one interval");
  std::vector<PenetrationForces> out;
  for (int i = 1; i <= points; ++i) out.push_back(PenetrationAt(s, s.ip.depth * i / points));
  return out;
}

}  // namespace burrow::rom
