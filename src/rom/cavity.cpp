// Yu & Houlsby (1991) cavity expansion; see cavity.h for the symbols and docs/cavity.md for the
// derivation, the numerical method and its measured accuracy.
#include "rom/cavity.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_spline.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <mutex>
#include <string>
#include <type_traits>
#include <vector>

#include "common/error.h"

namespace burrow {

// V(zeta) with V = ln((R - 1) / (R_lim - R)) and zeta = ln(a / a_yield - 1): both ends of the
// curve become straight lines (slope 1 just past first yield, slope q as a / a0 -> infinity),
// so a cubic spline is accurate everywhere and the extrapolation past the table is exact to
// double precision there.
struct CavityTable {
  gsl_spline* spline = nullptr;
  double zeta_lo = 0.0, zeta_hi = 0.0;  ///< [-] first and last node
  double V_lo = 0.0, V_hi = 0.0;        ///< [-] values there
  CavityTable() = default;
  CavityTable(const CavityTable&) = delete;
  CavityTable& operator=(const CavityTable&) = delete;
  ~CavityTable() { gsl_spline_free(spline); }
};

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxPhiDeg = 50.0;
constexpr double kMaxDelta = 0.1;      // small-strain elastic zone: hoop strain at yield < 10 %
constexpr int kMaxSeriesTerms = 2000;  // enough for xi R up to kMaxXiR
constexpr double kMaxXiR = 600.0;      // the largest term is ~e^(xi R)
constexpr double kMaxXi = 100.0;       // near-Tresca soils beyond this are rejected (MakeCavityModel)
constexpr double kTableVLo = -36.0;    // R - 1 = 2e-16 (R_lim - 1): p - p1y below p's rounding
constexpr double kTableVHi = 40.0;     // R_lim - R = 4e-18 (R_lim - 1): p = p_lim in doubles
constexpr int kTableNodes = 77;        // spacing 1 in V: the spline is good to ~1e-4 and Newton polishes it (docs/cavity.md)

void QuietGsl() {
  // GSL's default handler aborts; every GSL status is checked here instead.
  static std::once_flag once;
  std::call_once(once, [] { gsl_set_error_handler_off(); });
}

std::string Deg(double rad) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", rad * 180.0 / kPi);
  return buf;
}

// (exp(m L) - 1) / m, continuous through m = 0 where it is L: the n = gamma term of the series
// needs no special case (expm1 keeps full precision for tiny m L).
double ExpRatio(double m, double L) { return m == 0.0 ? L : std::expm1(m * L) / m; }

// sum_{n >= n0} xi^n / n! R1^n (exp((n - gamma) L) - 1) / (n - gamma),  L >= 0
//   = R1^gamma integral_{R1}^{R2} exp(xi t) t^(-gamma - 1) dt (R2 = R1 e^L), less its first n0 terms.
// (The factor R1^gamma is left out: callers need R1^gamma times the integral, and cancelling it
// analytically keeps a / a0 - 1 precise when it is O(delta).)
// Term n is computed as [(xi R2)^n / n!] [(exp((n - gamma) L) - 1) / (n - gamma) e^(-n L)]: the
// first factor is at most e^(xi R2), the second at most L, so nothing overflows for xi R2 < 700
// (a separate xi^n / n! and R^n would under- and overflow when xi R is large).
// All terms are positive and term ratios are bounded by xi R2 / (n + 1), so once n + 1 >= 2 xi R2
// the tail is below the last term: stopping at a term < 1e-17 of the sum leaves a relative
// truncation error below 1e-17.
double Series(const CavityModel& M, double R1, double L, int n0, const char* where) {
  const double x = M.xi * R1 * std::exp(L);  // xi R2
  if (!(x < kMaxXiR))
    throw NumericalError(std::string("cavity expansion series (") + where + "): xi R = " + FormatValue(x) +
                         " too large to sum (limit " + FormatValue(kMaxXiR) + ")");
  const double e_mL = std::exp(-L), e_gL = std::exp(-M.gamma * L);
  double coef = 1.0;  // (xi R2)^n / n!
  for (int n = 1; n <= n0; ++n) coef *= x / n;
  double e_nL = std::pow(e_mL, n0);  // e^(-n L)
  double sum = 0.0;
  for (int n = n0; n < kMaxSeriesTerms; ++n) {
    const double m = n - M.gamma;
    // (e^(mL) - 1)/m e^(-nL), from whichever side keeps it finite
    const double g = m < 0.0 ? std::expm1(m * L) / m * e_nL : (m == 0.0 ? L : -std::expm1(-m * L) / m) * e_gL;
    const double term = coef * g;
    sum += term;
    if (n + 1 >= 2.0 * x && term <= 1e-17 * sum) return sum;
    coef *= x / (n + 1);
    e_nL *= e_mL;
  }
  throw NumericalError(std::string("cavity expansion series (") + where + "): no convergence in " +
                       std::to_string(kMaxSeriesTerms) + " terms (xi R = " + FormatValue(x) + ")");
}

// Lambda1(R) less its n = 0 term (1 - R^-gamma) / gamma; O(xi).
double Lambda1Tail(const CavityModel& M, double lnR) { return Series(M, 1.0, lnR, 1, "Lambda1"); }

struct LogExpansion {
  double u = 0.0;      ///< [-] ln(a / a_yield)
  double du_dR = 0.0;  ///< [-] du / dR
};

// u = ln(a / a_yield) at R = 1 + dR1 = R_lim - dRl (both given to full relative precision).
// With Lambda* = Lambda1(R_lim) = eta (1 - delta)^q / gamma = (1 + eps0) / gamma the closed form is
//   u = -ln(R) / m - ln(1 - Lambda1(R) / Lambda*) / q = -ln(Z / (1 + eps0)) / q,
//   Z = gamma R^gamma (Lambda* - Lambda1(R)),  Z = 1 at R = 1 (u = 0) and Z = 0 at R_lim,
// using gamma / q = 1 / m. The rigid-plastic parts of ln R / m and of the series cancel to
// O(delta) (a rigid soil does not expand), so Z is never formed as a difference of O(1) terms:
//  * lower half of [1, R_lim]: Z - 1 - eps0 = eps0 (R^gamma - 1) - gamma R^gamma Lambda1Tail(R)
//    (Lambda1 from 1 to R), u = -log1p((Z - 1 - eps0) / (1 + eps0)) / q;
//  * upper half: Lambda* - Lambda1(R) is the integral from R to R_lim, summed directly, its n = 0
//    term exactly: Z = (1 - e^(-gamma L2)) + T, T = gamma sum_{n>=1}, L2 = ln(R_lim / R); then
//    Z - 1 - eps0 = T - e^(-gamma L2) - eps0 when Z is not small, else u = -(ln Z - log1p(eps0)) / q
//    keeps a / a0 -> infinity at full relative precision.
LogExpansion ExpansionLog(const CavityModel& M, double dR1, double dRl) {
  const double R = 1.0 + dR1;
  const double L = std::log1p(dR1);
  const double egL = std::exp(M.gamma * L);
  LogExpansion out;
  double Z = 0.0;
  if (dR1 <= dRl) {
    const double arg = (M.eps0 * std::expm1(M.gamma * L) - M.gamma * egL * Lambda1Tail(M, L)) / (1.0 + M.eps0);
    out.u = -std::log1p(arg) / M.q;
    Z = (1.0 + M.eps0) * (1.0 + arg);
  } else {
    const double L2 = std::log1p(dRl / R);
    const double T = M.gamma * Series(M, R, L2, 1, "limit difference");
    const double B = std::exp(-M.gamma * L2);
    Z = -std::expm1(-M.gamma * L2) + T;
    const double arg = (T - B - M.eps0) / (1.0 + M.eps0);
    out.u = arg > -0.5 ? -std::log1p(arg) / M.q : -(std::log(Z) - std::log1p(M.eps0)) / M.q;
  }
  // du/dR = -1/(m R) + exp(xi R) R^(-gamma-1) / (q (Lambda* - Lambda1(R))), Lambda* - Lambda1 = Z / (gamma R^gamma)
  out.du_dR = -1.0 / (M.m * R) + M.gamma * std::exp(M.xi * R) / (R * M.q * Z);
  return out;
}

double Logistic(double V) { return 1.0 / (1.0 + std::exp(-V)); }

struct RFromV {
  double dR1, dRl;  // R - 1, R_lim - R
};
RFromV RAt(const CavityModel& M, double V) {
  return {(M.R_lim - 1.0) * Logistic(V), (M.R_lim - 1.0) * Logistic(-V)};
}

double PressureAtV(const CavityModel& M, double V) {
  const RFromV r = RAt(M, V);
  // from the nearer end, so p never rounds past p_lim and keeps precision near p1y
  return V < 0.0 ? M.p1y + M.dp_dR * r.dR1 : M.p_lim - M.dp_dR * r.dRl;
}

// Brent root of f in [lo, hi] (GSL). Exceptions never cross the C solver: the callback stores
// one and reports NaN, which stops GSL (GSL_EBADFUNC); it is rethrown here.
template <class F>
double Brent(F&& f, double lo, double hi, double epsabs, double epsrel, const char* where) {
  QuietGsl();
  struct Ctx {
    std::remove_reference_t<F>* f;
    std::exception_ptr error;
  } ctx{&f, nullptr};
  gsl_function gf;
  gf.function = [](double x, void* p) {
    Ctx* c = static_cast<Ctx*>(p);
    try {
      return (*c->f)(x);
    } catch (...) {
      c->error = std::current_exception();
      return std::numeric_limits<double>::quiet_NaN();
    }
  };
  gf.params = &ctx;
  std::unique_ptr<gsl_root_fsolver, void (*)(gsl_root_fsolver*)> s(gsl_root_fsolver_alloc(gsl_root_fsolver_brent),
                                                                    gsl_root_fsolver_free);
  if (!s) throw NumericalError(std::string(where) + ": cannot allocate the GSL Brent solver");
  int status = gsl_root_fsolver_set(s.get(), &gf, lo, hi);
  for (int iter = 0; status == GSL_SUCCESS && iter < 200; ++iter) {
    status = gsl_root_fsolver_iterate(s.get());
    if (status != GSL_SUCCESS) break;
    status = gsl_root_test_interval(gsl_root_fsolver_x_lower(s.get()), gsl_root_fsolver_x_upper(s.get()), epsabs,
                                    epsrel);
    if (status == GSL_SUCCESS) return gsl_root_fsolver_root(s.get());
    if (status == GSL_CONTINUE) status = GSL_SUCCESS;
  }
  if (ctx.error) std::rethrow_exception(ctx.error);
  throw NumericalError(std::string(where) + ": Brent root failed in [" + FormatValue(lo) + ", " + FormatValue(hi) +
                       "] (GSL: " + gsl_strerror(status == GSL_SUCCESS ? GSL_EMAXITER : status) + ")");
}

// the message is built only on failure (formatting it cost ~8 % of an anchor curve's build)
template <class Message>
void Require(bool ok, Message&& what) {
  if (!ok) throw InputError(what());
}

void Validate(CavityGeometry geometry, const CavitySoil& s) {
  Require(geometry == CavityGeometry::Cylinder || geometry == CavityGeometry::Sphere, [&] {
    return "cavity geometry = " + std::to_string(static_cast<int>(geometry)) + ": must be Cylinder (1) or Sphere (2)";
  });
  const double phi_max = kMaxPhiDeg * kPi / 180.0 * (1.0 + 1e-12);
  Require(s.phi > 0.0 && s.phi <= phi_max, [&] {
    return "cavity phi = " + Deg(s.phi) + " deg (" + FormatValue(s.phi) + " rad): must be in (0, 50] deg";
  });
  Require(s.psi >= 0.0 && s.psi <= s.phi, [&] {
    return "cavity psi = " + Deg(s.psi) + " deg (" + FormatValue(s.psi) + " rad): must be in [0, phi] = [0, " +
           Deg(s.phi) + "] deg";
  });
  Require(s.c >= 0.0 && std::isfinite(s.c),
          [&] { return "cavity c = " + FormatValue(s.c) + " Pa: must be finite and >= 0 Pa"; });
  Require(s.G > 0.0 && std::isfinite(s.G),
          [&] { return "cavity G = " + FormatValue(s.G) + " Pa: must be finite and > 0 Pa"; });
  Require(s.nu >= 0.0 && s.nu < 0.5, [&] { return "cavity nu = " + FormatValue(s.nu) + ": must be in [0, 0.5)"; });
  Require(s.p0 > 0.0 && std::isfinite(s.p0),
          [&] { return "cavity p0 = " + FormatValue(s.p0) + " Pa: must be finite and > 0 Pa"; });
}

// u(V) and du/dV for the table and the Newton polish.
LogExpansion ExpansionLogAtV(const CavityModel& M, double V) {
  const RFromV r = RAt(M, V);
  LogExpansion e = ExpansionLog(M, r.dR1, r.dRl);
  e.du_dR *= r.dR1 * r.dRl / (M.R_lim - 1.0);  // now du/dV
  return e;
}

void BuildTable(CavityModel& M) {
  auto table = std::make_shared<CavityTable>();
  std::vector<double> zeta(kTableNodes), V(kTableNodes);
  for (int j = 0; j < kTableNodes; ++j) {
    V[j] = kTableVLo + (kTableVHi - kTableVLo) * j / (kTableNodes - 1);
    const double u = ExpansionLogAtV(M, V[j]).u;
    zeta[j] = std::log(std::expm1(u));
    if (!(u > 0.0) || !std::isfinite(zeta[j]) || (j > 0 && !(zeta[j] > zeta[j - 1])))
      throw NumericalError("cavity inverse table: a/a0 not increasing at node " + std::to_string(j) +
                           " (V = " + FormatValue(V[j]) + ", ln(a/a0) - ln(a_yield/a0) = " + FormatValue(u) + ")");
  }
  table->spline = gsl_spline_alloc(gsl_interp_cspline, kTableNodes);
  if (table->spline == nullptr) throw NumericalError("cavity inverse table: cannot allocate the GSL spline");
  const int status = gsl_spline_init(table->spline, zeta.data(), V.data(), kTableNodes);
  if (status != GSL_SUCCESS)
    throw NumericalError(std::string("cavity inverse table: gsl_spline_init failed: ") + gsl_strerror(status));
  table->zeta_lo = zeta.front();
  table->zeta_hi = zeta.back();
  table->V_lo = V.front();
  table->V_hi = V.back();
  M.table = std::move(table);
}

void RequireExpansionRatio(double x, const char* where) {
  if (!(x >= 1.0))
    throw NumericalError(std::string(where) + ": a/a0 = " + FormatValue(x) +
                         " outside [1, inf) (cavity contraction is not modelled)");
}

// V at expansion ratio x > x_yield, from the table, polished by Newton on ln u.
double SolveV(const CavityModel& M, double t) {
  // t = a / a_yield - 1 > 0
  BURROW_ASSERT(M.table != nullptr, "CavityPressure needs a model built with CavityInverse::Table");
  const CavityTable& T = *M.table;
  const double zeta = std::log(t);
  if (zeta <= T.zeta_lo) return T.V_lo + (zeta - T.zeta_lo);     // slope-1 asymptote
  if (zeta >= T.zeta_hi) return T.V_hi + M.q * (zeta - T.zeta_hi);  // slope-q asymptote
  double V = gsl_spline_eval(T.spline, zeta, nullptr);
  const double u_target = std::log1p(t);
  // Newton on ln u(V) = ln u_target (ln u is nearly linear in V at both ends). The coarse spline is
  // good to ~1e-4 in V, so two steps land at ~1e-15 (quadratic convergence); a step still > 1e-9
  // earns another, up to five.
  for (int iter = 0; iter < 5; ++iter) {
    const LogExpansion e = ExpansionLogAtV(M, V);
    const double step = -std::log1p((e.u - u_target) / u_target) * e.u / e.du_dR;
    if (!std::isfinite(step)) break;
    V += step;
    if (std::fabs(step) < 1e-9) break;
  }
  return V;
}

// V at a / a_yield - 1 = t > 0 without the table: Newton on ln u(V) = ln u_target as in SolveV,
// safeguarded by bisection in [-60, 60] (beyond, p is p1y or p_lim to rounding), started from the
// last evaluation `last` (a neighbouring root: a table's ascending nodes cost ~3 evaluations each).
// On return `last` holds the newest evaluation.
struct VEvaluation {
  double V = 0.0;
  LogExpansion e;
  bool valid = false;
};
double SolveVContinued(const CavityModel& M, double t, VEvaluation& last) {
  const double u_target = std::log1p(t);
  double lo = -60.0, hi = 60.0;
  if (!last.valid) last = {0.0, ExpansionLogAtV(M, 0.0), true};
  double V = last.V, last_step = INFINITY;
  for (int iter = 0; iter < 200; ++iter) {
    const LogExpansion& e = last.e;
    const double g = std::log1p((e.u - u_target) / u_target);  // ln u(V) - ln u_target, increasing in V
    if (g < 0.0) lo = V;
    else hi = V;
    const double step = -g * e.u / e.du_dR;
    if (std::fabs(step) < 1e-9) return std::clamp(V + step, lo, hi);  // as SolveV: the error is now ~1e-18
    // bisection when Newton would leave the bracket or does not at least halve its step
    const bool newton = V + step > lo && V + step < hi && std::fabs(step) < 0.5 * std::fabs(last_step);
    const double next = newton ? V + step : 0.5 * (lo + hi);
    last_step = next - V;
    V = next;
    if (hi - lo < 1e-12) return V;
    last = {V, ExpansionLogAtV(M, V), true};
  }
  throw NumericalError("CavityPressures: no convergence at a/a_yield - 1 = " + FormatValue(t));
}

// small-strain a / a0 - 1 in the plastic range at R = 1 + dR1 (docs/cavity.md, sec. 3):
//   delta R^gamma + (g0 / q)(R^gamma - 1) + (xi / m) R (R^(gamma - 1) - 1) / (gamma - 1),  g0 = -ln eta
double SmallStrainStrain(const CavityModel& M, double dR1) {
  const double L = std::log1p(dR1);
  const double em1 = std::expm1(M.gamma * L);
  const double g0 = -std::log(M.eta);
  return M.delta * (1.0 + em1) + g0 / M.q * em1 + M.xi / M.m * (1.0 + dR1) * ExpRatio(M.gamma - 1.0, L);
}

}  // namespace

CavityModel MakeCavityModel(CavityGeometry geometry, const CavitySoil& soil, CavityInverse inverse) {
  QuietGsl();
  Validate(geometry, soil);
  CavityModel M;
  M.geometry = geometry;
  M.soil = soil;
  const double k = geometry == CavityGeometry::Cylinder ? 1.0 : 2.0;
  const double nu = soil.nu;
  M.k = k;
  const double sphi = std::sin(soil.phi), spsi = std::sin(soil.psi);
  M.alpha = (1.0 + sphi) / (1.0 - sphi);
  M.beta = (1.0 + spsi) / (1.0 - spsi);
  M.Y = 2.0 * soil.c * std::cos(soil.phi) / (1.0 - sphi);
  M.E = 2.0 * soil.G * (1.0 + nu);
  const double am1 = 2.0 * sphi / (1.0 - sphi);  // alpha - 1 without cancellation at small phi
  M.T0 = M.Y + am1 * soil.p0;
  M.p1y = soil.p0 + k * M.T0 / (k + M.alpha);
  M.delta = M.T0 / (2.0 * (k + M.alpha) * soil.G);
  if (!(M.delta < kMaxDelta))
    throw InputError("cavity G = " + FormatValue(soil.G) + " Pa: too soft for the strength and p0: the hoop strain at "
                     "first yield delta = (Y + (alpha - 1) p0) / (2 (k + alpha) G) = " + FormatValue(M.delta) +
                     " must be < " + FormatValue(kMaxDelta) + " (small-strain elastic zone)");
  M.gamma = M.alpha * (M.beta + k) / (k * am1 * M.beta);
  M.q = (M.beta + k) / M.beta;
  M.m = M.q / M.gamma;
  const double twomk = 2.0 - k;
  const double ln_eta = (M.beta + k) * (1.0 - 2.0 * nu) * (1.0 + twomk * nu) * M.T0 / (M.E * am1 * M.beta);
  M.eta = std::exp(ln_eta);
  M.xi = (1.0 - nu * nu * twomk) * (1.0 + k) * M.delta / ((1.0 + nu) * am1 * M.beta) *
         (M.alpha * M.beta + k * (1.0 - 2.0 * nu) + 2.0 * nu -
          k * nu * (M.alpha + M.beta) / (1.0 - nu * twomk));
  if (!(M.xi <= kMaxXi))
    throw InputError("cavity phi = " + Deg(soil.phi) + " deg, c = " + FormatValue(soil.c) + " Pa, G = " +
                     FormatValue(soil.G) + " Pa: nearly frictionless cohesive soil with soft elasticity: the "
                     "Yu-Houlsby elastic-strain coefficient xi = " + FormatValue(M.xi) + " must be <= " +
                     FormatValue(kMaxXi) + " (raise phi or G, or lower c)");
  M.eps0 = std::expm1(ln_eta + M.q * std::log1p(-M.delta));
  M.x_yield = 1.0 / (1.0 - M.delta);
  M.dp_dR = (M.Y + am1 * M.p1y) / am1;
  BURROW_ASSERT(M.xi >= 0.0 && M.gamma > 0.0 && M.eps0 > -1.0, "cavity constants out of range");

  // R_lim: the denominator of the closed form vanishes, Z = 0 (see ExpansionLog), i.e.
  // F(R) = gamma Lambda1Tail(R) - eps0 - R^-gamma = 0; F increases from -(1 + eps0) at R = 1.
  auto F = [&M](double lnR) {
    return M.gamma * Lambda1Tail(M, lnR) - M.eps0 - std::exp(-M.gamma * lnR);
  };
  // step ln R by at most 1 and xi R by at most ~1: the series costs ~ xi R terms, so never
  // overshoot R_lim by much
  double lo = 0.0, hi = std::min(1.0, 1.0 / M.xi), F_hi;
  while ((F_hi = F(hi)) <= 0.0) {
    lo = hi;
    hi += std::min(1.0, 1.0 / (M.xi * std::exp(lo)));
    if (hi > 200.0)
      throw NumericalError("cavity limit pressure: no root of the Yu-Houlsby denominator for R < e^200 (xi = " +
                           FormatValue(M.xi) + ", eps0 = " + FormatValue(M.eps0) + ")");
  }
  // Newton in the bracket (F' = gamma R^-gamma e^(xi R) in closed form), bisection when it would
  // leave it: ~5 evaluations of the series where Brent took ~10 (the anchors and the cone build
  // ~30 models per cycle)
  double L = hi, F_L = F_hi;
  for (int iter = 0;; ++iter) {
    if (F_L > 0.0) hi = L;
    else lo = L;
    const double step = -F_L / (M.gamma * std::exp(M.xi * std::exp(L) - M.gamma * L));
    // converged quadratically: after a step below 1e-9 L the error is ~1e-18 L, under the ~1e-15
    // rounding noise of F (waiting for a 1e-15 step instead cost ~15 more evaluations on noise)
    if (std::fabs(step) <= 1e-9 * std::fabs(L)) {
      L = std::clamp(L + step, lo, hi);
      break;
    }
    L = L + step > lo && L + step < hi ? L + step : 0.5 * (lo + hi);
    if (hi - lo <= 1e-15 * hi) break;
    if (iter == 200)
      throw NumericalError("cavity limit pressure: no convergence in [" + FormatValue(lo) + ", " + FormatValue(hi) + "]");
    F_L = F(L);
  }
  const double lnR_lim = L;
  M.R_lim = std::exp(lnR_lim);
  M.p_lim = M.p1y + M.dp_dR * (M.R_lim - 1.0);  // the same R_lim - 1 as RAt, so p(V -> inf) = p_lim
  if (inverse == CavityInverse::Table) BuildTable(M);
  return M;
}

double CavityPressure(const CavityModel& M, double x) {
  RequireExpansionRatio(x, "CavityPressure");
  if (std::isinf(x)) return M.p_lim;
  const double t = std::fma(x, 1.0 - M.delta, -1.0);  // a / a_yield - 1
  if (t <= 0.0) return M.soil.p0 + 2.0 * M.k * M.soil.G * (x - 1.0) / x;  // elastic: (a - a0)/a = (p - p0)/(2kG)
  return PressureAtV(M, SolveV(M, t));
}

void CavityPressures(const CavityModel& M, const double* x, int n, double* p) {
  VEvaluation last;
  for (int i = 0; i < n; ++i) {
    RequireExpansionRatio(x[i], "CavityPressures");
    if (std::isinf(x[i])) {
      p[i] = M.p_lim;
      continue;
    }
    const double t = std::fma(x[i], 1.0 - M.delta, -1.0);  // a / a_yield - 1
    p[i] = t <= 0.0 ? M.soil.p0 + 2.0 * M.k * M.soil.G * (x[i] - 1.0) / x[i] : PressureAtV(M, SolveVContinued(M, t, last));
  }
}

double CavityPressureExact(const CavityModel& M, double x) {
  RequireExpansionRatio(x, "CavityPressureExact");
  if (std::isinf(x)) return M.p_lim;
  const double t = std::fma(x, 1.0 - M.delta, -1.0);
  if (t <= 0.0) return M.soil.p0 + 2.0 * M.k * M.soil.G * (x - 1.0) / x;
  const double u_target = std::log1p(t);
  auto f = [&](double V) { return std::log(ExpansionLogAtV(M, V).u / u_target); };
  constexpr double kLo = -60.0, kHi = 60.0;  // beyond these p is p1y or p_lim to rounding
  if (f(kLo) >= 0.0) return PressureAtV(M, kLo);
  if (f(kHi) <= 0.0) return PressureAtV(M, kHi);
  return PressureAtV(M, Brent(f, kLo, kHi, 1e-14, 0.0, "CavityPressureExact"));
}

double CavityExpansion(const CavityModel& M, double p) {
  if (!(p >= M.soil.p0 && p <= M.p_lim))
    throw NumericalError("CavityExpansion: p = " + FormatValue(p) + " Pa outside [p0, p_lim] = [" +
                         FormatValue(M.soil.p0) + ", " + FormatValue(M.p_lim) + "] Pa");
  if (p == M.p_lim) return std::numeric_limits<double>::infinity();
  if (p <= M.p1y) return 1.0 / (1.0 - (p - M.soil.p0) / (2.0 * M.k * M.soil.G));
  const double dR1 = (p - M.p1y) / M.dp_dR, dRl = (M.p_lim - p) / M.dp_dR;
  return M.x_yield * std::exp(ExpansionLog(M, dR1, dRl).u);
}

double LimitPressure(const CavityModel& M) { return M.p_lim; }

double FirstYieldPressure(const CavityModel& M) { return M.p1y; }

double PlasticRadius(const CavityModel& M, double x) {
  RequireExpansionRatio(x, "PlasticRadius");
  if (std::isinf(x)) return x;
  const double t = std::fma(x, 1.0 - M.delta, -1.0);
  if (t <= 0.0) return x;
  // (c / a)^m = R: equilibrium with the yield condition in the plastic zone
  const RFromV r = RAt(M, SolveV(M, t));
  return x * std::exp(std::log1p(r.dR1) / M.m);
}

double SmallStrainCavityExpansion(const CavityModel& M, double p) {
  if (!(p >= M.soil.p0) || std::isinf(p))
    throw NumericalError("SmallStrainCavityExpansion: p = " + FormatValue(p) + " Pa outside [p0, inf) with p0 = " +
                         FormatValue(M.soil.p0) + " Pa");
  if (p <= M.p1y) return 1.0 + (p - M.soil.p0) / (2.0 * M.k * M.soil.G);
  return 1.0 + SmallStrainStrain(M, (p - M.p1y) / M.dp_dR);
}

double SmallStrainCavityPressure(const CavityModel& M, double x) {
  RequireExpansionRatio(x, "SmallStrainCavityPressure");
  if (std::isinf(x))
    throw NumericalError("SmallStrainCavityPressure: a/a0 = inf has no finite small-strain pressure");
  const double strain = x - 1.0;
  if (strain <= M.delta) return M.soil.p0 + 2.0 * M.k * M.soil.G * strain;
  // root in s = ln R: strain(R) grows like R^gamma, so step s by at most 2 / gamma (strain x e^2)
  auto f = [&](double s) { return std::log(SmallStrainStrain(M, std::expm1(s)) / strain); };
  const double ds = std::min(1.0, 2.0 / M.gamma);
  double lo = 0.0, hi = ds;
  while (f(hi) < 0.0) {
    lo = hi;
    hi += ds;
    if (M.gamma * hi > 700.0)
      throw NumericalError("SmallStrainCavityPressure: no bracket for a/a0 = " + FormatValue(x));
  }
  const double s = Brent(f, lo, hi, 1e-15, 1e-15, "SmallStrainCavityPressure");
  return M.p1y + M.dp_dR * std::expm1(s);
}

}  // namespace burrow
