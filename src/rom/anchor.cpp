#include "rom/anchor.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <gsl/gsl_integration.h>

#include "common/error.h"
#include "common/soil_state.h"
#include "rom/cavity.h"
#include "rom/cone.h"
#include "rom/probe_geometry.h"
#include "rom/smooth_min.h"
#include "rom/wedge.h"

namespace burrow::rom {
namespace {

constexpr int kNodes = 56;           // tabulation nodes (error vs ForceExact < 1e-3, tested)
constexpr double kFirstNode = 1e-7;  // [-] smallest non-zero ER node: inside the elastic range

// Monotone cubic (Steffen 1990, A&A 239, 443: slopes of eq. 11, one-sided at the ends; the same
// interpolant as GSL's gsl_interp_steffen) with its coefficients stored per interval. Why not
// gsl_spline: the cycle evaluates the force ~10^4 times per cycle, and GSL's evaluation (range
// check, type dispatch, search, error handler) cost ~250 instructions against ~40 here.
class MonotoneCubic {
 public:
  MonotoneCubic() = default;
  MonotoneCubic(const std::vector<double>& x, const std::vector<double>& y) : x_(x) {
    const size_t n = x.size();
    for (size_t i = 0; i + 1 < n; ++i)
      if (!(x[i + 1] > x[i]))
        throw NumericalError("anchor curve: spline set-up failed (force not strictly increasing in ER)");
    std::vector<double> slope(n);  // y' at the nodes
    slope[0] = (y[1] - y[0]) / (x[1] - x[0]);
    slope[n - 1] = (y[n - 1] - y[n - 2]) / (x[n - 1] - x[n - 2]);
    for (size_t i = 1; i + 1 < n; ++i) {
      const double h = x[i + 1] - x[i], h_prev = x[i] - x[i - 1];
      const double s = (y[i + 1] - y[i]) / h, s_prev = (y[i] - y[i - 1]) / h_prev;
      const double p = (s_prev * h + s * h_prev) / (h_prev + h);
      const double sign_sum = (s_prev > 0.0) - (s_prev < 0.0) + (s > 0.0) - (s < 0.0);
      slope[i] = sign_sum * std::min(std::fabs(s_prev), std::min(std::fabs(s), 0.5 * std::fabs(p)));
    }
    coef_.resize(n - 1);
    for (size_t i = 0; i + 1 < n; ++i) {
      const double h = x[i + 1] - x[i], s = (y[i + 1] - y[i]) / h;
      coef_[i] = {y[i], slope[i], (3 * s - 2 * slope[i] - slope[i + 1]) / h, (slope[i] + slope[i + 1] - 2 * s) / h / h};
    }
  }
  /// value at x in [front, back] (the caller clamps); `guess` an interval near x's, or -1
  double Value(double x, long guess = -1) const {
    const size_t i = Interval(x, guess);
    const Cubic& c = coef_[i];
    const double dx = x - x_[i];
    return c.c0 + dx * (c.c1 + dx * (c.c2 + dx * c.c3));
  }
  double Derivative(double x, long guess = -1) const {
    const size_t i = Interval(x, guess);
    const Cubic& c = coef_[i];
    const double dx = x - x_[i];
    return c.c1 + dx * (2 * c.c2 + dx * 3 * c.c3);
  }

 private:
  struct Cubic {
    double c0, c1, c2, c3;  // y_i, y'_i and the two higher Horner coefficients
  };
  // i with x_i <= x < x_(i+1); the last interval for x = back; from a guess by a short walk
  size_t Interval(double x, long guess) const {
    const long last = long(coef_.size()) - 1;
    if (guess < 0) {
      const size_t i = std::upper_bound(x_.begin(), x_.end(), x) - x_.begin();
      return std::min(std::max<size_t>(i, 1), coef_.size()) - 1;
    }
    long i = std::min(guess, last);
    while (i > 0 && x < x_[i]) --i;
    while (i < last && x >= x_[i + 1]) ++i;
    return size_t(i);
  }
  std::vector<double> x_;
  std::vector<Cubic> coef_;
};


}  // namespace

struct AnchorCurve::Impl {
  std::vector<CavityModel> cavities;
  double m = 4.0;
  double u_w = 0.0;       // [m] the wall movement that mobilises the wedge (0: at once)
  MonotoneCubic force;    // F(ER)
  MonotoneCubic inverse;  // ER(F)
  double F_lo = 0, F_hi = 0;
  double inv_log2_ratio = 0;  // 1 / log2 of the nodes' geometric ratio
};

namespace {
// the node interval of ER >= 0 on the geometric nodes, to within one (Interval walks the rest):
// log2(ER / kFirstNode) from the bits of the double, exponent plus mantissa fraction (off by
// < 0.09, a fifth of a node spacing), which costs ~10 instructions against ~50 for std::log
long NodeInterval(double ER, double inv_log2_ratio) {
  if (ER < kFirstNode) return 0;
  // (a product, not a quotient: a division's latency was a third of the lookup; the estimate
  // moves by an ulp, the walk finds the same interval)
  const uint64_t bits = std::bit_cast<uint64_t>(ER * (1.0 / kFirstNode));
  const double log2_approx = double(int(bits >> 52) - 1023) + double(bits & ((uint64_t(1) << 52) - 1)) * 0x1p-52;
  return 1 + long(log2_approx * inv_log2_ratio);
}
}  // namespace

AnchorCurve::AnchorCurve(const Scene& scene, AnchorKind kind, double z_top, double z_bot, double a0,
                         double ER_table_max, bool pushed)
    : impl_(std::make_unique<Impl>()), a0_(a0), z_top_(std::max(0.0, z_top)), z_bot_(z_bot), ER_max_(ER_table_max) {
  BURROW_ASSERT(z_bot_ > z_top_ && a0 > 0.0 && ER_table_max > 0.0, "anchor geometry must be positive");
  const SoilSpec& soil = scene.soil;
  impl_->m = scene.rom.wedge_sharpness;
  impl_->u_w = scene.rom.wedge_mobilisation * (z_bot_ - z_top_);

  // quadrature points along the anchor (Gauss-Legendre, GSL)
  int n = scene.rom.quadrature_points;
  gsl_integration_glfixed_table* table = gsl_integration_glfixed_table_alloc(n);
  BURROW_ASSERT(table, "Gauss-Legendre table allocation failed");
  for (int i = 0; i < n; ++i) {
    double z, w;
    gsl_integration_glfixed_point(z_top_, z_bot_, i, &z, &w, table);
    SoilState st = SoilStateAt(soil, scene.gravity, z);
    AnchorPoint pt;
    pt.z = z;
    pt.weight = w;
    pt.G = st.G;
    if (kind == AnchorKind::Shaft) {
      pt.p0 = scene.rom.shaft_stress_factor * st.sigma_h;
    } else if (pushed) {  // the stress the pushed cone leaves behind it
      pt.p0 = std::max(st.sigma_h, scene.rom.tip_stress_fraction * SphericalLimitPressure(st, soil.poisson));
    } else {
      pt.p0 = st.sigma_h;
    }
    // the shallow wedge to the surface caps the shaft (the study's SE). Brinch Hansen's law holds
    // at any depth (it tends to the flow at great depth), so it caps the tip anchor too; the
    // constant N_w stands for the shallow shaft's wedge only
    const bool capped = kind == AnchorKind::Shaft || scene.rom.wedge_model == "brinch_hansen";
    pt.p_w = capped ? WedgePressure(scene.rom, st, 2.0 * a0) : INFINITY;
    CavitySoil cs{st.strength.phi, st.strength.psi, 0.0, st.G, soil.poisson, pt.p0};
    // no inverse table: the curve's nodes are solved in one ascending sweep (CavityPressures),
    // which costs less than the table's 77 evaluations of the closed form
    impl_->cavities.push_back(MakeCavityModel(CavityGeometry::Cylinder, cs, CavityInverse::None));
    pt.p_lim = LimitPressure(impl_->cavities.back());
    points_.push_back(pt);
  }
  gsl_integration_glfixed_table_free(table);

  // tabulate F on 0 and geometric nodes kFirstNode..ER_table_max
  std::vector<double> er(kNodes), f(kNodes);
  er[0] = 0.0;
  double ratio = std::pow(ER_table_max / kFirstNode, 1.0 / (kNodes - 2));
  impl_->inv_log2_ratio = 1.0 / std::log2(ratio);
  for (int k = 1; k < kNodes; ++k) er[k] = kFirstNode * std::pow(ratio, k - 1);
  er[kNodes - 1] = ER_table_max;
  // the pressures of each quadrature point at all nodes, then the forces as ForceExact sums them
  std::vector<double> ratio_k(kNodes), p(kNodes * points_.size());
  for (int k = 0; k < kNodes; ++k) ratio_k[k] = 1.0 + er[k];
  for (size_t i = 0; i < points_.size(); ++i) CavityPressures(impl_->cavities[i], ratio_k.data(), kNodes, &p[i * kNodes]);
  for (int k = 0; k < kNodes; ++k) f[k] = ForceFromPressures(ratio_k[k], &p[k], kNodes);
  impl_->force = MonotoneCubic(er, f);
  impl_->inverse = MonotoneCubic(f, er);
  impl_->F_lo = f.front();
  impl_->F_hi = f.back();
}

AnchorCurve ShaftAnchorAtInstallDepth(const Scene& s) {
  const ProbeGeometry g = MakeProbeGeometry(s.probe);
  const PartDepths d = DepthsClosed(g, s.ip.depth);
  return AnchorCurve(s, AnchorKind::Shaft, d.shaft_top, d.shaft_bot, g.R_S, AnchorTableMax(s.cycle.ER_S_max));
}

AnchorCurve TipAnchorAfterAdvance(const Scene& s, double tip_advance) {
  const ProbeGeometry g = MakeProbeGeometry(s.probe);
  const PartDepths d = DepthsOpen(g, s.ip.depth + tip_advance, DepthsClosed(g, s.ip.depth).shaft_bot);
  return AnchorCurve(s, AnchorKind::Tip, d.tip_top, d.tip_bot, g.R_c, AnchorTableMax(s.cycle.ER_T_max),
                     s.ip.install != "wished_in_place");
}

double TipShaftUnloadingStiffness(double G, double a, double h_T, double r, double h_S, double gap) {
  BURROW_ASSERT(G > 0.0 && a > 0.0 && h_T > 0.0 && r > 0.0 && h_S > 0.0 && gap >= 0.0, "positive geometry");
  auto inv_rho = [r](double s) { return 1.0 / std::hypot(r, s); };
  const double s0 = gap, s1 = gap + h_S;
  return 2.0 * M_PI * G * a * r * (inv_rho(s0) - inv_rho(s1) - inv_rho(s0 + h_T) + inv_rho(s1 + h_T));
}

double AnchorCurve::MeanShearModulus() const {
  double G = 0.0;
  for (const auto& pt : points_) G += pt.G * pt.weight / length();
  return G;
}

AnchorCurve::~AnchorCurve() = default;
AnchorCurve::AnchorCurve(AnchorCurve&&) noexcept = default;
AnchorCurve& AnchorCurve::operator=(AnchorCurve&&) noexcept = default;

double AnchorCurve::ForceFromPressures(double ratio, const double* p, size_t stride) const {
  // with a mobilisation length u_w, a capped point's response above its rest pressure grows with
  // the wall's movement u as tanh(2 u / u_w): the p-y form of API RP 2A (2000), u_w the movement
  // that mobilises passive earth pressure (0.96 of it at u = u_w)
  const double mobilised = impl_->u_w > 0.0 ? std::tanh(2.0 * (ratio - 1.0) * a0_ / impl_->u_w) : 1.0;
  double F = 0.0;
  for (size_t i = 0; i < points_.size(); ++i) {
    const AnchorPoint& pt = points_[i];
    double pressure = SmoothMin(p[i * stride], pt.p_w, impl_->m);
    if (impl_->u_w > 0.0 && std::isfinite(pt.p_w)) pressure = pt.p0 + (pressure - pt.p0) * mobilised;
    F += pt.weight * 2.0 * M_PI * a0_ * ratio * pressure;
  }
  return F;
}

double AnchorCurve::ForceExact(double ER) const {
  double ratio = 1.0 + std::max(0.0, ER);
  std::vector<double> p(points_.size());
  for (size_t i = 0; i < points_.size(); ++i) CavityPressures(impl_->cavities[i], &ratio, 1, &p[i]);
  return ForceFromPressures(ratio, p.data(), 1);
}

double AnchorCurve::Force(double ER) const {
  const double x = std::clamp(ER, 0.0, ER_max_);
  return impl_->force.Value(x, NodeInterval(x, impl_->inv_log2_ratio));
}

double AnchorCurve::Stiffness(double ER) const {
  const double x = std::clamp(ER, 0.0, ER_max_);
  return impl_->force.Derivative(x, NodeInterval(x, impl_->inv_log2_ratio));
}

double AnchorCurve::Expansion(double F) const {
  return impl_->inverse.Value(std::clamp(F, impl_->F_lo, impl_->F_hi));
}

double AnchorCurve::LimitForceOriginalArea() const {
  double F = 0.0;
  for (const auto& pt : points_) F += pt.weight * 2.0 * M_PI * a0_ * SmoothMin(pt.p_lim, pt.p_w, impl_->m);
  return F;
}

}  // namespace burrow::rom
