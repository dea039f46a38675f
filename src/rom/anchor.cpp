#include "rom/anchor.h"

#include <algorithm>
#include <cmath>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_spline.h>

#include "common/error.h"
#include "common/soil_state.h"
#include "rom/cavity.h"
#include "rom/cone.h"
#include "rom/smooth_min.h"

namespace burrow::rom {
namespace {

constexpr int kNodes = 56;           // tabulation nodes (error vs ForceExact < 1e-3, tested)
constexpr double kFirstNode = 1e-7;  // [-] smallest non-zero ER node: inside the elastic range

struct SplineDeleter {
  void operator()(gsl_spline* s) const { gsl_spline_free(s); }
};
using Spline = std::unique_ptr<gsl_spline, SplineDeleter>;

Spline MakeSpline(const std::vector<double>& x, const std::vector<double>& y) {
  Spline s(gsl_spline_alloc(gsl_interp_steffen, x.size()));
  if (!s || gsl_spline_init(s.get(), x.data(), y.data(), x.size()) != 0)
    throw NumericalError("anchor curve: spline set-up failed (force not strictly increasing in ER)");
  return s;
}


}  // namespace

struct AnchorCurve::Impl {
  std::vector<CavityModel> cavities;
  double m = 4.0;
  Spline force;    // F(ER)
  Spline inverse;  // ER(F)
  double F_lo = 0, F_hi = 0;
};

AnchorCurve::AnchorCurve(const Scene& scene, AnchorKind kind, double z_top, double z_bot, double a0,
                         double ER_table_max)
    : impl_(std::make_unique<Impl>()), a0_(a0), z_top_(std::max(0.0, z_top)), z_bot_(z_bot), ER_max_(ER_table_max) {
  BURROW_ASSERT(z_bot_ > z_top_ && a0 > 0.0 && ER_table_max > 0.0, "anchor geometry must be positive");
  const SoilSpec& soil = scene.soil;
  impl_->m = scene.rom.wedge_sharpness;

  // quadrature points along the anchor (Gauss-Legendre, GSL)
  int n = scene.rom.quadrature_points;
  gsl_integration_glfixed_table* table = gsl_integration_glfixed_table_alloc(n);
  BURROW_ASSERT(table, "Gauss-Legendre table allocation failed");
  for (int i = 0; i < n; ++i) {
    double z, w;
    gsl_integration_glfixed_point(z_top_, z_bot_, i, &z, &w, table);
    SoilState st = SoilStateAt(soil, scene.gravity, z);
    AnchorPoint pt;
    pt.z = z, pt.weight = w, pt.G = st.G;
    if (kind == AnchorKind::Shaft) {
      pt.p0 = scene.rom.shaft_stress_factor * st.sigma_h;
    } else {
      pt.p0 = std::max(st.sigma_h, scene.rom.tip_stress_fraction * SphericalLimitPressure(st, soil.poisson));
    }
    // the shallow wedge to the surface is the shaft's mechanism (the study's SE); the tip anchor
    // sits deeper, in soil the cone has just compressed, and is not capped
    pt.p_w = kind == AnchorKind::Shaft ? scene.rom.wedge_factor * st.sigma_v : INFINITY;
    CavitySoil cs{st.strength.phi, st.strength.psi, 0.0, st.G, soil.poisson, pt.p0};
    impl_->cavities.push_back(MakeCavityModel(CavityGeometry::Cylinder, cs));
    pt.p_lim = LimitPressure(impl_->cavities.back());
    points_.push_back(pt);
  }
  gsl_integration_glfixed_table_free(table);

  // tabulate F on 0 and geometric nodes kFirstNode..ER_table_max
  std::vector<double> er(kNodes), f(kNodes);
  er[0] = 0.0;
  double ratio = std::pow(ER_table_max / kFirstNode, 1.0 / (kNodes - 2));
  for (int k = 1; k < kNodes; ++k) er[k] = kFirstNode * std::pow(ratio, k - 1);
  er[kNodes - 1] = ER_table_max;
  for (int k = 0; k < kNodes; ++k) f[k] = ForceExact(er[k]);
  impl_->force = MakeSpline(er, f);
  impl_->inverse = MakeSpline(f, er);
  impl_->F_lo = f.front(), impl_->F_hi = f.back();
}

AnchorCurve::~AnchorCurve() = default;
AnchorCurve::AnchorCurve(AnchorCurve&&) noexcept = default;
AnchorCurve& AnchorCurve::operator=(AnchorCurve&&) noexcept = default;

double AnchorCurve::ForceExact(double ER) const {
  double ratio = 1.0 + std::max(0.0, ER);
  double F = 0.0;
  for (size_t i = 0; i < points_.size(); ++i) {
    double p = CavityPressure(impl_->cavities[i], ratio);
    F += points_[i].weight * 2.0 * M_PI * a0_ * ratio * SmoothMin(p, points_[i].p_w, impl_->m);
  }
  return F;
}

double AnchorCurve::Force(double ER) const {
  return gsl_spline_eval(impl_->force.get(), std::clamp(ER, 0.0, ER_max_), nullptr);
}

double AnchorCurve::Stiffness(double ER) const {
  return gsl_spline_eval_deriv(impl_->force.get(), std::clamp(ER, 0.0, ER_max_), nullptr);
}

double AnchorCurve::Expansion(double F) const {
  return gsl_spline_eval(impl_->inverse.get(), std::clamp(F, impl_->F_lo, impl_->F_hi), nullptr);
}

double AnchorCurve::LimitForceOriginalArea() const {
  double F = 0.0;
  for (const auto& pt : points_) F += pt.weight * 2.0 * M_PI * a0_ * SmoothMin(pt.p_lim, pt.p_w, impl_->m);
  return F;
}

}  // namespace burrow::rom
