#include "rom/cone.h"

#include <cmath>

#include "common/error.h"
#include "common/text.h"
#include "rom/cavity.h"

namespace burrow::rom {

ConeMethod ParseConeMethod(const std::string& name) {
  if (name == "yu_mitchell") return ConeMethod::YuMitchell;
  if (name == "yasufuku_hyde") return ConeMethod::YasufukuHyde;
  if (name == "vesic") return ConeMethod::Vesic;
  throw InputError("rom.cone_factor = \"" + name + "\": must be one of yu_mitchell, yasufuku_hyde, vesic");
}

double SphericalLimitPressure(const SoilState& st, double poisson) {
  CavitySoil soil{st.strength.phi, st.strength.psi, 0.0, st.G, poisson, st.p0};
  return LimitPressure(MakeCavityModel(CavityGeometry::Sphere, soil, CavityInverse::None));
}

double ConeResistance(const ConeSpec& cone, const SoilState& st) {
  BURROW_ASSERT(st.p0 > 0.0, "cone resistance needs a positive mean stress");
  double phi = st.strength.phi;
  switch (cone.method) {
    case ConeMethod::YuMitchell:
      return SphericalLimitPressure(st, cone.poisson) * (1.0 + cone.tan_delta / std::tan(cone.half_angle));
    case ConeMethod::YasufukuHyde:
      return SphericalLimitPressure(st, cone.poisson) / (1.0 - std::sin(phi));
    case ConeMethod::Vesic: {
      double s = std::sin(phi);
      double I_r = st.G / (st.p0 * std::tan(phi));
      double t = std::tan(M_PI / 4.0 + phi / 2.0);
      double N_sigma = 3.0 / (3.0 - s) * std::exp((M_PI / 2.0 - phi) * std::tan(phi)) * t * t *
                       std::pow(I_r, 4.0 * s / (3.0 * (1.0 + s)));
      return st.p0 * N_sigma;
    }
  }
  BURROW_ASSERT(false, "unhandled cone method");
}

double BaldiConeResistance(double sigma_v, double relative_density) {
  return 1e3 * 157.0 * std::pow(sigma_v / 1e3, 0.55) * std::exp(2.41 * relative_density);
}

double PrandtlBearingFactor(double phi) {
  BURROW_ASSERT(phi > 0.0 && phi < M_PI / 2.0, "phi must be in (0, 90) degrees");
  const double t = std::tan(M_PI / 4.0 + phi / 2.0);
  return std::exp(M_PI * std::tan(phi)) * t * t;
}

}  // namespace burrow::rom
