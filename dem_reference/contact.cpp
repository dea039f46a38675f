#include "contact.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.h"

namespace burrow::dem {
namespace {

constexpr double kDampFactor = 1.8257418583505538;  // 2 sqrt(5/6): g_n, g_t

double DampingRatio(double e) {
  double l = std::log(e);
  return l / std::sqrt(l * l + M_PI * M_PI);  // 0 for e = 1
}

double InvE(const Material& m) { return (1.0 - m.poisson * m.poisson) / m.youngs_modulus; }
double InvG(const Material& m) { return 2.0 * (2.0 - m.poisson) * (1.0 + m.poisson) / m.youngs_modulus; }

}  // namespace

Material MaterialFromShearModulus(double G, double nu, double density, double restitution, double friction) {
  return Material{2.0 * G * (1.0 + nu), nu, density, restitution, friction};
}

void ValidateMaterial(const Material& m, const char* field) {
  auto bad = [&](const char* name, double v, const char* rule) {
    throw InputError(std::string(field) + "." + name + " = " + FormatValue(v) + ": " + rule);
  };
  if (!(m.youngs_modulus > 0.0) || !std::isfinite(m.youngs_modulus)) bad("youngs_modulus", m.youngs_modulus, "must be > 0 Pa");
  if (!(m.poisson >= 0.0 && m.poisson < 0.5)) bad("poisson", m.poisson, "must be in [0, 0.5)");
  if (!(m.density > 0.0) || !std::isfinite(m.density)) bad("density", m.density, "must be > 0 kg/m3");
  if (!(m.restitution > 0.0 && m.restitution <= 1.0)) bad("restitution", m.restitution, "must be in (0, 1]");
  if (!(m.friction >= 0.0) || !std::isfinite(m.friction)) bad("friction", m.friction, "must be >= 0");
}

ContactPair MakeContactPair(const Material& a, double R_a, double m_a, const Material& b, double R_b, double m_b) {
  BURROW_ASSERT(R_a > 0 && R_b > 0 && m_a > 0 && m_b > 0, "radii and masses must be positive");
  ContactPair c;
  c.E_eff = 1.0 / (InvE(a) + InvE(b));
  c.G_eff = 1.0 / (InvG(a) + InvG(b));
  c.R_eff = R_a * R_b / (R_a + R_b);
  c.m_eff = m_a * m_b / (m_a + m_b);
  // one restitution per pair: the geometric mean (LIGGGHTS takes a pair matrix; equal for one material)
  c.beta = DampingRatio(std::sqrt(a.restitution * b.restitution));
  c.friction = std::min(a.friction, b.friction);
  return c;
}

ContactPair MakeWallPair(const Material& sphere, double R, double m, const Material& wall) {
  BURROW_ASSERT(R > 0 && m > 0, "radius and mass must be positive");
  ContactPair c;
  c.E_eff = 1.0 / (InvE(sphere) + InvE(wall));
  c.G_eff = 1.0 / (InvG(sphere) + InvG(wall));
  c.R_eff = R;
  c.m_eff = m;
  c.beta = DampingRatio(std::sqrt(sphere.restitution * wall.restitution));
  c.friction = std::min(sphere.friction, wall.friction);
  return c;
}

PairConstants ConstantsOf(const ContactPair& c) { return PairConstants{c.E_eff, c.G_eff, c.beta, c.friction}; }

ContactLaw MakeContactLaw(const PairConstants& c) {
  const double st_sn = 4.0 * (c.G_eff / c.E_eff);
  return ContactLaw{2.0 * c.E_eff, -kDampFactor * c.beta, st_sn, std::sqrt(st_sn), c.friction};
}

double HertzPeakOverlap(const ContactPair& c, double v) {
  return std::pow(15.0 * c.m_eff * v * v / (16.0 * c.E_eff * std::sqrt(c.R_eff)), 0.4);
}

double HertzImpactSpeed(const ContactPair& c, double delta) {
  // delta_max^(5/2) = 15 m* v^2 / (16 E* sqrt(R*))  ->  v = sqrt(16 E* sqrt(R*) delta^(5/2) / (15 m*))
  return std::sqrt(16.0 * c.E_eff * std::sqrt(c.R_eff) * std::pow(delta, 2.5) / (15.0 * c.m_eff));
}

double HertzContactDuration(const ContactPair& c, double v) {
  return 2.868 * std::pow(c.m_eff * c.m_eff / (c.R_eff * c.E_eff * c.E_eff * v), 0.2);
}

double RayleighTime(const Material& m, double R) {
  double G = m.youngs_modulus / (2.0 * (1.0 + m.poisson));
  return M_PI * R * std::sqrt(m.density / G) / (0.1631 * m.poisson + 0.8766);
}

}  // namespace burrow::dem
