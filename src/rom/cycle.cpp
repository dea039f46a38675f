#include "rom/cycle.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <gsl/gsl_integration.h>
#include <iterator>
#include <optional>

#include "common/cycle_rules.h"
#include "common/error.h"
#include "common/soil_state.h"
#include "rom/anchor.h"
#include "rom/oscillation.h"
#include "rom/penetration.h"
#include "rom/probe_geometry.h"
#include "rom/sundials.h"

namespace burrow::rom {
namespace {

// state and quadrature layout
enum StateIndex { kUS, kVS, kUT, kVT, kDTip, kDShaft, kStates };
enum WorkIndex { kWSE, kWTP, kWTO, kWTAE, kWSC, kWSR, kWTAC, kWorks };
// The explicit stages (SE, TAE, SC, TAC) integrate one vector: the four wall states u_S, v_S, u_T,
// v_T, then the works that have a rate there. The advances (TPO, SR only) and W_TP, W_TO, W_SR
// (closed form) do not change in them and are left out: the vector operations, ~30 % of an
// explicit step, are proportional to its length.
constexpr int kExplicitStates = 4;  // kUS, kVS, kUT, kVT
constexpr int kExplicitWorks[] = {kWSE, kWTAE, kWSC, kWTAC};
constexpr int kExplicitSize = kExplicitStates + int(std::size(kExplicitWorks));
// root slots (inactive slots return 1)
enum RootSlot { kRootC2, kRootSettle, kRootPeak, kRootGeom, kRootCapacity, kRootShaftMode, kRootTipMode, kRoots };

enum class Control { Held, Force, Kinematic };

// elastic unloading below the largest expansion reached (hysteresis of one anchor wall)
struct Hysteresis {
  bool unloading = false;
  double u_turn = 0.0;  // [m]
  double F_turn = 0.0;  // [N]
};

struct Anchor {
  std::optional<AnchorCurve> curve;
  double R0 = 0.0;    // [m] initial radius
  double m = 0.0;     // [kg] effective mass
  double c = 0.0;     // [N s/m] damping
  double K_el = 0.0;  // [N/m] elastic unloading stiffness dF/du
  Control control = Control::Held;
  double F_app = 0.0;   // [N] applied force under force control
  double v_kin = 0.0;   // [m/s] prescribed radial velocity under kinematic control
  Hysteresis h;
};

// The run's constants: the scene and what is derived from it once.
struct CycleModel {
  const Scene* scene = nullptr;
  ProbeGeometry g;
  double rho_b = 0.0;        // [kg/m3] bulk density
  double advance_max = 0.0;  // [m] C4 limit
  OscillationModel oscillation = OscillationModel::Constant;
};

// The mutable mode state the integrator's callbacks read: the stage, the anchors' control and
// hysteresis, the resistances over the current stage's range.
struct Context {
  const CycleModel* m = nullptr;
  Stage stage = Stage::SE;
  Anchor shaft, tip;
  double z_cone0 = 0.0, z_shaft0 = 0.0;  // [m] depths at the cycle's start
  // tip resistance and lateral cone force over the TPO range (linear in depth between the ends)
  double QT0 = 0.0, QT1 = 0.0, qc0 = 0.0, qc1 = 0.0;
  // shaft resistance over the SR range [N]; with passive_entry, its rate per metre of advance
  // (PassiveEntryRate) at the range's ends [N/m]
  double QS0 = 0.0, QS1 = 0.0;
  bool passive_entry = false;
  double u_S_sc_start = 0.0;  // [m] shaft displacement when SC started
  double d_tip_frozen = 0.0, d_shaft_frozen = 0.0;  // [m] the advances while the explicit method runs
  // ShaftRelaxation at the last restart's tip advance and relaxation length: the explicit stages
  // keep d_tip fixed, and its exp was ~5 % of their right-hand side
  double relax_d_tip = NAN, relax_length = NAN, relax_S = 1.0;
  int root_slot[kRoots] = {};  // the root slots the integrator watches (ActiveRoots), in order
  int active_roots = 0;
  double relaxation_length = 0.0;  // [m] l of the shaft's relaxation in this cycle
  double k_TS = 0.0;  // [N/m] the held shaft's force lost per metre of tip anchor expansion (0: none)
  bool sc_done = false;
};

double Lerp(double a, double b, double t) { return a + (b - a) * std::clamp(t, 0.0, 1.0); }

// shaft force relaxation with tip advance (TPO closure): r_res + (1 - r_res) exp(-d_tip / l)
double ShaftRelaxation(const Context& c, double d_tip) {
  const double r_res = c.m->scene->rom.relaxation_residual;
  return r_res + (1.0 - r_res) * std::exp(-d_tip / c.relaxation_length);
}

// tip anchor force lost as the shaft contracts (SC closure): 1 - iota (1 - u_S / u_S,SC start)
double TipRelaxation(const Context& c, double u_S) {
  if (c.stage == Stage::SC && c.u_S_sc_start > 0.0)
    return 1.0 - c.m->scene->rom.interaction * (1.0 - std::max(0.0, u_S) / c.u_S_sc_start);
  return c.sc_done ? 1.0 - c.m->scene->rom.interaction : 1.0;
}

double LoadingForce(const Anchor& a, double u, double relax) { return relax * a.curve->Force(u / a.R0); }

// below the largest expansion the soil unloads elastically, never above the (relaxed) loading curve
double SoilForce(const Anchor& a, double u, double relax) {
  if (!a.curve) return 0.0;
  if (a.h.unloading)
    return std::min(std::max(0.0, a.h.F_turn - a.K_el * (a.h.u_turn - u)), LoadingForce(a, u, relax));
  return LoadingForce(a, u, relax);
}

// [m] the wall returns to loading a hair beyond its turning point, so that the switch's root
// function is not zero where the integrator restarts (CVODES rejects roots "at and very near" t0).
// 1e-7 R0 (~2 nm) is above the solver's length tolerance (atol_length 1e-10 m ~ 5e-9 R0): with
// 1e-9 R0 the integration noise of a wall at rest crossed it, and the tip anchor switched mode
// ~190 times in SR at 15 g (each a restart). Below u_turn + offset the unloading law is the
// loading curve anyway (the elastic line lies above it), so only the switch moves.
double ReloadOffset(const Anchor& a) { return 1e-7 * a.R0; }

// `factor` times the tip's vertical limit resistance at advance d_tip without oscillation: the IP
// resistance over the TPO range, mobilised over delta_m
double StaticQT(const Context& c, double d_tip, double factor = 1.0) {
  return factor * Lerp(c.QT0, c.QT1, d_tip / c.m->advance_max) * -std::expm1(-d_tip / c.m->scene->rom.mobilisation_length);
}

// the cone's lateral limit resistance f_x q_c A_x at advance d_tip
double LateralLimit(const Context& c, double d_tip) {
  return c.m->scene->rom.lateral_cone_factor * Lerp(c.qc0, c.qc1, d_tip / c.m->advance_max) * c.m->g.A_x;
}

// the resistance the tip meets in TPO at advance d_tip (rom/oscillation.h)
TipResistance TipInTPO(const Context& c, double d_tip) {
  const CycleSpec& cy = c.m->scene->cycle;
  if (cy.oscillation_velocity <= 0.0) return {StaticQT(c, d_tip), 0.0};
  const double Q_x = LateralLimit(c, d_tip);
  if (c.m->oscillation == OscillationModel::FlowRule)
    return FlowRuleResistance(StaticQT(c, d_tip), Q_x, cy.tip_velocity, cy.oscillation_velocity);
  return {StaticQT(c, d_tip, 1.0 - c.m->scene->rom.oscillation_reduction), Q_x};
}

double QT(const Context& c, double d_tip) { return TipInTPO(c, d_tip).F_z; }

double QS(const Context& c, double d_shaft, double d_tip) {
  double t = d_tip > 0.0 ? d_shaft / d_tip : 0.0;
  if (c.passive_entry) return Lerp(c.QS0, c.QS1, t) * d_shaft;
  return Lerp(c.QS0, c.QS1, t) * -std::expm1(-d_shaft / c.m->scene->rom.mobilisation_length);
}

// int_0^D (a + b x) (1 - exp(-x / delta)) dx
double MobilisedIntegral(double a, double b, double delta, double D) {
  double one_minus_E = -std::expm1(-D / delta), E = 1.0 - one_minus_E;
  return a * (D - delta * one_minus_E) + b * (0.5 * D * D - delta * delta * one_minus_E + delta * D * E);
}

// The works whose forces depend only on an advance that grows at a constant rate, in closed form
// over the current stage so far [J]: W_TP and W_TO over TPO (d_tip = v_p t), W_SR over SR
// (d_shaft = v_SR t). Exact, in place of quadratures whose error control spent steps on the
// mobilisation 1 - exp(-d / delta_m) (12 % of the steps at 15 g).
struct PathWorks {
  double W_TP = 0.0, W_TO = 0.0, W_SR = 0.0;
};

// int_0^D F_z dd and int_0^D F_x dd of the tip in TPO [N m]: 16-point Gauss-Legendre on the
// mobilisation's range [0, min(D, 6 delta_m)] and on the rest, where the integrands are smooth
// (16 points and 64 give the same works to 9 digits on the default scene)
std::pair<double, double> TipIntegralsOverAdvance(const Context& c, double D) {
  static const gsl_integration_glfixed_table* table = gsl_integration_glfixed_table_alloc(16);
  double I_z = 0.0, I_x = 0.0;
  const double split = std::min(D, 6.0 * c.m->scene->rom.mobilisation_length);
  for (auto [a, b] : {std::pair{0.0, split}, std::pair{split, D}}) {
    if (b <= a) continue;
    for (size_t i = 0; i < table->n; ++i) {
      double x, w;
      gsl_integration_glfixed_point(a, b, i, &x, &w, table);
      const TipResistance r = TipInTPO(c, x);
      I_z += w * r.F_z;
      I_x += w * r.F_x;
    }
  }
  return {I_z, I_x};
}

PathWorks PathWorksSoFar(const Context& c, const double* y) {
  const CycleSpec& cy = c.m->scene->cycle;
  const RomSpec& rom = c.m->scene->rom;
  PathWorks w;
  if (c.stage == Stage::TPO && c.m->oscillation == OscillationModel::FlowRule && cy.oscillation_velocity > 0.0) {
    // the flow rule's components have no closed-form integral: Gauss-Legendre over the advance
    const auto [I_z, I_x] = TipIntegralsOverAdvance(c, y[kDTip]);
    w.W_TP = I_z;
    w.W_TO = cy.oscillation_velocity / cy.tip_velocity * I_x;
  } else if (c.stage == Stage::TPO) {
    double D = y[kDTip];
    double reduction = cy.oscillation_velocity > 0.0 ? 1.0 - rom.oscillation_reduction : 1.0;
    w.W_TP = reduction * MobilisedIntegral(c.QT0, (c.QT1 - c.QT0) / c.m->advance_max, rom.mobilisation_length, D);
    if (cy.oscillation_velocity > 0.0)  // W_TO = int |F_x| v_TO dt with dt = dd / v_p
      w.W_TO = cy.oscillation_velocity / cy.tip_velocity * rom.lateral_cone_factor * c.m->g.A_x *
               (c.qc0 * D + 0.5 * (c.qc1 - c.qc0) * D * D / c.m->advance_max);
  } else if (c.stage == Stage::SR && y[kDTip] > 0.0 && c.passive_entry) {
    // int_0^D (a + b x) x dx
    const double D = y[kDShaft], b = (c.QS1 - c.QS0) / y[kDTip];
    w.W_SR = c.QS0 * D * D / 2.0 + b * D * D * D / 3.0;
  } else if (c.stage == Stage::SR && y[kDTip] > 0.0) {
    w.W_SR = MobilisedIntegral(c.QS0, (c.QS1 - c.QS0) / y[kDTip], rom.mobilisation_length, y[kDShaft]);
  }
  return w;
}

struct Forces {
  double F_S, F_T, Q_T, Q_S, F_x, a_S, a_T;
};

Forces Evaluate(const Context& c, const double* y) {
  Forces f{};
  const bool same_relax = y[kDTip] == c.relax_d_tip && c.relaxation_length == c.relax_length;
  f.F_S = SoilForce(c.shaft, y[kUS], same_relax ? c.relax_S : ShaftRelaxation(c, y[kDTip]));
  if (c.k_TS > 0.0) f.F_S = std::max(0.0, f.F_S - c.k_TS * std::max(0.0, y[kUT]));
  f.F_T = SoilForce(c.tip, y[kUT], TipRelaxation(c, y[kUS]));
  const TipResistance tip = c.stage == Stage::TPO ? TipInTPO(c, y[kDTip]) : TipResistance{};
  f.Q_T = tip.F_z;
  f.F_x = tip.F_x;
  f.Q_S = c.stage == Stage::SR ? QS(c, y[kDShaft], y[kDTip]) : 0.0;
  f.a_S = c.shaft.control == Control::Force ? (c.shaft.F_app - f.F_S - c.shaft.c * y[kVS]) / c.shaft.m : 0.0;
  f.a_T = c.tip.control == Control::Force ? (c.tip.F_app - f.F_T - c.tip.c * y[kVT]) / c.tip.m : 0.0;
  return f;
}

// dy/dt; > 0 (recoverable: the integrator retries with a smaller step) for a non-finite force
int StateRates(const Context& c, const Forces& f, const double* y, double* d) {
  if (!std::isfinite(f.F_S) || !std::isfinite(f.F_T)) return 1;  // recoverable: CVODES retries smaller
  d[kUS] = c.shaft.control == Control::Held ? 0.0 : y[kVS];
  d[kVS] = f.a_S;
  d[kUT] = c.tip.control == Control::Held ? 0.0 : y[kVT];
  d[kVT] = f.a_T;
  // an anchor cannot close below its original size: at u = 0 it rests on its stop
  if (c.shaft.control == Control::Force && y[kUS] <= 0.0 && y[kVS] <= 0.0 && f.a_S <= 0.0) d[kUS] = d[kVS] = 0.0;
  if (c.tip.control == Control::Force && y[kUT] <= 0.0 && y[kVT] <= 0.0 && f.a_T <= 0.0) d[kUT] = d[kVT] = 0.0;
  d[kDTip] = c.stage == Stage::TPO ? c.m->scene->cycle.tip_velocity : 0.0;
  d[kDShaft] = c.stage == Stage::SR ? c.m->scene->cycle.retraction_velocity : 0.0;
  return 0;
}

// the powers that the quadratures integrate [W], booked by stage as common/cycle_rules.h says
// (W_TP, W_TO, W_SR: PathWorksSoFar)
void QuadratureRates(const Context& c, const Forces& f, const double* y, double* q) {
  MotionPowers p;
  p.shaft_radial = std::abs(f.F_S * y[kVS]);
  p.tip_radial = std::abs(f.F_T * y[kVT]);
  const Works w = burrow::WorkRates(c.stage, p);
  q[kWSE] = w.W_SE;
  q[kWTP] = 0.0;
  q[kWTO] = 0.0;
  q[kWTAE] = w.W_TAE;
  q[kWSC] = w.W_SC;
  q[kWSR] = 0.0;
  q[kWTAC] = w.W_TAC;
}

// (the callbacks read the serial vectors' data directly: N_VGetArrayPointer is two calls into
// unoptimised SUNDIALS code, ~2 % of the cycle)
int Rhs(double /*t*/, N_Vector yv, N_Vector ydot, void* data) {
  const Context& c = *static_cast<const Context*>(data);
  const double* y = NV_DATA_S(yv);
  return StateRates(c, Evaluate(c, y), y, NV_DATA_S(ydot));
}

int QuadRhs(double /*t*/, N_Vector yv, N_Vector qdot, void* data) {
  const Context& c = *static_cast<const Context*>(data);
  const double* y = NV_DATA_S(yv);
  QuadratureRates(c, Evaluate(c, y), y, NV_DATA_S(qdot));
  return 0;
}

// the full state of the explicit method's vector z (the advances do not move in its stages)
void ExpandExplicit(const Context& c, const double* z, double* y) {
  for (int i = 0; i < kExplicitStates; ++i) y[i] = z[i];
  y[kDTip] = c.d_tip_frozen;
  y[kDShaft] = c.d_shaft_frozen;
}

// explicit RK: one vector of the wall states followed by the works (ERKStep has no quadratures)
int ErkRhs(double /*t*/, N_Vector zv, N_Vector zdot, void* data) {
  const Context& c = *static_cast<const Context*>(data);
  double y[kStates], dy[kStates], q[kWorks];
  ExpandExplicit(c, NV_DATA_S(zv), y);
  double* d = NV_DATA_S(zdot);
  Forces f = Evaluate(c, y);
  QuadratureRates(c, f, y, q);
  int flag = StateRates(c, f, y, dy);
  for (int i = 0; i < kExplicitStates; ++i) d[i] = dy[i];
  for (int k = 0; k < int(std::size(kExplicitWorks)); ++k) d[kExplicitStates + k] = q[kExplicitWorks[k]];
  return flag;
}

// which root slots the current mode watches (the others are constant 1 in RootValues)
std::array<bool, kRoots> ActiveRoots(const Context& c) {
  std::array<bool, kRoots> on{};
  const Stage s = c.stage;
  on[kRootC2] = s == Stage::SE || s == Stage::TPO || ((s == Stage::SC || s == Stage::SR) && c.tip.control == Control::Force);
  on[kRootSettle] = on[kRootPeak] = s == Stage::SE || s == Stage::TAE;
  on[kRootGeom] = s != Stage::SE;
  on[kRootCapacity] = s == Stage::TPO || s == Stage::SR;
  on[kRootShaftMode] = c.shaft.control == Control::Force && c.shaft.curve;
  on[kRootTipMode] = c.tip.control == Control::Force && c.tip.curve;
  return on;
}

void RootValues(const Context& c, const double* y, double* g) {
  const CycleSpec& cy = c.m->scene->cycle;
  for (int i = 0; i < kRoots; ++i) g[i] = 1.0;
  const std::array<bool, kRoots> on = ActiveRoots(c);
  Forces f = Evaluate(c, y);
  const bool shaft_ctrl = c.stage == Stage::SE;  // the settle roots watch the shaft in SE, the tip in TAE
  if (on[kRootC2] && (c.stage == Stage::SE || c.stage == Stage::TPO)) g[kRootC2] = y[kUS] / c.m->g.R_S - cy.ER_S_max;
  // while holding its target in SC and SR the tip anchor stops at its device limit (C6)
  if (on[kRootC2] && (c.stage == Stage::SC || c.stage == Stage::SR)) g[kRootC2] = y[kUT] / c.m->g.R_c - cy.ER_T_max;
  if (on[kRootSettle]) {
    g[kRootSettle] = (shaft_ctrl ? y[kVS] : y[kVT]) - cy.settle_velocity;
    g[kRootPeak] = shaft_ctrl ? f.a_S : f.a_T;
  }
  switch (c.stage) {
    case Stage::TPO:
      g[kRootGeom] = y[kDTip] - c.m->advance_max;                    // C4
      g[kRootCapacity] = ShaftPushMargin(c.m->scene->probe.friction, f.F_S, f.Q_T);  // C3
      break;
    case Stage::TAE: g[kRootGeom] = y[kUT] / c.m->g.R_c - cy.ER_T_max; break;  // C6
    case Stage::SC: g[kRootGeom] = y[kUS]; break;                           // C7
    case Stage::SR:
      g[kRootGeom] = y[kDShaft] - y[kDTip];                         // C8
      g[kRootCapacity] = TipHoldMargin(c.m->scene->soil.friction, f.F_T, f.Q_S);  // C9
      break;
    case Stage::TAC: g[kRootGeom] = y[kUT]; break;  // C10
    default: break;
  }
  auto mode_root = [&](const Anchor& a, double u, double v) {
    if (!a.h.unloading) return v;                    // loading -> unloading at v = 0 (moving inwards)
    return a.h.u_turn + ReloadOffset(a) - u;         // unloading -> loading past the turning point
  };
  if (on[kRootShaftMode]) g[kRootShaftMode] = mode_root(c.shaft, y[kUS], y[kVS]);
  if (on[kRootTipMode]) g[kRootTipMode] = mode_root(c.tip, y[kUT], y[kVT]);
}

// The integrators watch only the active slots (Context::root_slot, set at each restart): their
// root search loops over every function at every step in unoptimised code (-O0), and a mode has
// 1-5 of the 7. Constant functions never change sign, so the events found are the same.
void ActiveRootValues(const Context& c, const double* y, double* g_active) {
  double g[kRoots];
  RootValues(c, y, g);
  for (int i = 0; i < c.active_roots; ++i) g_active[i] = g[c.root_slot[i]];
}

int Roots(double /*t*/, N_Vector yv, double* g, void* data) {
  ActiveRootValues(*static_cast<const Context*>(data), NV_DATA_S(yv), g);
  return 0;
}

int ErkRoots(double /*t*/, N_Vector zv, double* g, void* data) {
  const Context& c = *static_cast<const Context*>(data);
  double y[kStates];
  ExpandExplicit(c, NV_DATA_S(zv), y);
  ActiveRootValues(c, y, g);
  return 0;
}

// directions: C2 up, settle down, peak down, geometric criterion (up, or down for C7/C10),
// capacity down, mode switches down
std::array<int, kRoots> RootDirections(Stage stage) {
  std::array<int, kRoots> dir = {1, -1, -1, 1, -1, -1, -1};
  if (stage == Stage::SC || stage == Stage::TAC) dir[kRootGeom] = -1;
  return dir;
}

// The integration method of a mode. The cycle restarts at every force increment and switch (~25
// times), and a BDF method restarts at order 1 with tiny steps: ~25 of the ~55 steps of an
// increment were that ramp. A one-step explicit Runge-Kutta method (5th order, below) has no
// ramp, but its stability bound (|h lambda| < ~3 on the real axis) makes a stiff mode expensive: a force-controlled
// wall has a fast rate c/m and a slow one K_t/c, so ~S = c^2 / (m K_t) steps per increment
// (K_t the soil's tangent stiffness). Explicit RK therefore runs the short stages (SE, TAE, SC,
// TAC) when every force-controlled wall has S <= kMaxExplicitStiffness (the calibrated set: S =
// 1.1-15 at any gravity, since c^2 and K_t both scale with G); BDF runs TPO and SR (0.2-0.7 s, many
// fast time constants long) and the rest. Measured on the calibrated scene: 2.1x fewer steps.
enum class Method { Bdf, Explicit };
constexpr double kMaxExplicitStiffness = 50.0;  // BDF needs ~50 steps per increment (restart ramp included)

double StiffnessRatio(const Anchor& a, double u) {
  double K_t = a.h.unloading ? a.K_el : a.curve->Stiffness(u / a.R0) / a.R0;  // [N/m]
  return K_t > 0.0 ? a.c * a.c / (a.m * K_t) : INFINITY;
}

Method ChooseMethod(const Context& c, const double* y, bool allow_explicit) {
  if (!allow_explicit || c.stage == Stage::TPO || c.stage == Stage::SR) return Method::Bdf;
  bool stiff = (c.shaft.control == Control::Force && c.shaft.curve && StiffnessRatio(c.shaft, y[kUS]) > kMaxExplicitStiffness) ||
               (c.tip.control == Control::Force && c.tip.curve && StiffnessRatio(c.tip, y[kUT]) > kMaxExplicitStiffness);
  return stiff ? Method::Bdf : Method::Explicit;
}

// The explicit method is Cash-Karp 5(4) (six stages, no FSAL) with a cubic Hermite interpolant
// for its roots, at 0.5x the tolerances: of the tables and interpolants measured it took the
// fewest instructions per cycle with every stage quantity within 6e-5 of a tight solution (test
// Cycle.DefaultTolerancesMatchATightSolutionStageByStage); the measurements are in
// bench/results/explicit_method.txt and docs/model.md ("Solver"). The settle times of SE's
// increments (a velocity root) are the least accurate quantity and set the factor.
constexpr double kExplicitTolFactor = 0.5;
constexpr int kExplicitInterpolantDegree = 3;
// ERKStep's error norm is a root mean square over the vector's length. The factor above was
// measured with all 13 states and works in the vector, of which the 5 left out now have no rate
// and so no error: the tolerances are scaled by sqrt(13 / 8) so that the norm, and with it every
// step, stays what it was.
const double kExplicitNormScale = std::sqrt(double(int(kStates) + int(kWorks)) / kExplicitSize);

class Integrator {
 public:
  Integrator(Context* ctx, const CycleOptions& o) : ctx_(ctx), opt_(o) {
    y_ = NewVector(kStates, sun_.ctx);
    q_ = NewVector(kWorks, sun_.ctx);
    abstol_ = NewVector(kStates, sun_.ctx);
    N_VConst(0.0, y_.get());
    N_VConst(0.0, q_.get());
    double* at = N_VGetArrayPointer(abstol_.get());
    at[kUS] = at[kUT] = at[kDTip] = at[kDShaft] = o.atol_length;
    at[kVS] = at[kVT] = o.atol_velocity;
    // BDF (CVODES) with the works as quadratures
    mem_.reset(CVodeCreate(CV_BDF, sun_.ctx));
    if (!mem_) throw NumericalError("CVodeCreate failed");
    CheckFlag(CVodeInit(mem_.get(), Rhs, 0.0, y_.get()), "CVodeInit");
    CheckFlag(CVodeSVtolerances(mem_.get(), o.rtol, abstol_.get()), "CVodeSVtolerances");
    CheckFlag(CVodeSetUserData(mem_.get(), ctx_), "CVodeSetUserData");
    A_.reset(SUNDenseMatrix(kStates, kStates, sun_.ctx));
    LS_.reset(SUNLinSol_Dense(y_.get(), A_.get(), sun_.ctx));
    CheckFlag(CVodeSetLinearSolver(mem_.get(), LS_.get(), A_.get()), "CVodeSetLinearSolver");
    CheckFlag(CVodeSetMaxNumSteps(mem_.get(), o.max_steps), "CVodeSetMaxNumSteps");
    CheckFlag(CVodeQuadInit(mem_.get(), QuadRhs, q_.get()), "CVodeQuadInit");
    CheckFlag(CVodeSetQuadErrCon(mem_.get(), SUNTRUE), "CVodeSetQuadErrCon");  // W_tot is 1e-3 off without it (burrow bench)
    CheckFlag(CVodeQuadSStolerances(mem_.get(), o.rtol, kWorkAtol), "CVodeQuadSStolerances");
    CheckFlag(CVodeRootInit(mem_.get(), kRoots, Roots), "CVodeRootInit");
    CheckFlag(CVodeSetNoInactiveRootWarn(mem_.get()), "CVodeSetNoInactiveRootWarn");
    CheckFlag(CVodeSetErrHandlerFn(mem_.get(), ErrorHandler, &last_error_), "CVodeSetErrHandlerFn");
    // explicit RK (ERKStep) on states and works together, the works under error control as above
    z_ = NewVector(kExplicitSize, sun_.ctx);
    zatol_ = NewVector(kExplicitSize, sun_.ctx);
    N_VConst(0.0, z_.get());
    double* zat = N_VGetArrayPointer(zatol_.get());
    const double explicit_tol = kExplicitTolFactor * kExplicitNormScale;
    for (int i = 0; i < kExplicitStates; ++i) zat[i] = explicit_tol * at[i];
    for (int i = kExplicitStates; i < kExplicitSize; ++i) zat[i] = explicit_tol * kWorkAtol;
    erk_.reset(ERKStepCreate(ErkRhs, 0.0, z_.get(), sun_.ctx));
    if (!erk_) throw NumericalError("ERKStepCreate failed");
    CheckArkFlag(ERKStepSVtolerances(erk_.get(), explicit_tol * o.rtol, zatol_.get()), "ERKStepSVtolerances");
    CheckArkFlag(ERKStepSetTableNum(erk_.get(), ARKODE_CASH_KARP_6_4_5), "ERKStepSetTableNum");
    CheckArkFlag(ERKStepSetInterpolantDegree(erk_.get(), kExplicitInterpolantDegree), "ERKStepSetInterpolantDegree");
    CheckArkFlag(ERKStepSetUserData(erk_.get(), ctx_), "ERKStepSetUserData");
    CheckArkFlag(ERKStepSetMaxNumSteps(erk_.get(), o.max_steps), "ERKStepSetMaxNumSteps");
    CheckArkFlag(ERKStepRootInit(erk_.get(), kRoots, ErkRoots), "ERKStepRootInit");
    CheckArkFlag(ERKStepSetNoInactiveRootWarn(erk_.get()), "ERKStepSetNoInactiveRootWarn");
    CheckArkFlag(ERKStepSetErrHandlerFn(erk_.get(), ErrorHandler, &last_error_), "ERKStepSetErrHandlerFn");
  }

  const std::string& last_error() const { return last_error_; }

  double* y() { return N_VGetArrayPointer(y_.get()); }
  double t() const { return t_; }
  const double* works() { return N_VGetArrayPointer(q_.get()); }

  // restarts after a mode change at the current time and state (works carry on), with the
  // method the new mode calls for
  void Restart() {
    Accumulate();
    ctx_->relax_d_tip = y()[kDTip];
    ctx_->relax_length = ctx_->relaxation_length;
    ctx_->relax_S = ShaftRelaxation(*ctx_, y()[kDTip]);
    method_ = ChooseMethod(*ctx_, y(), opt_.allow_explicit);
    const std::array<int, kRoots> all_dir = RootDirections(ctx_->stage);
    const std::array<bool, kRoots> on = ActiveRoots(*ctx_);
    std::array<int, kRoots> dir{};
    ctx_->active_roots = 0;
    for (int i = 0; i < kRoots; ++i)
      if (on[i]) {
        dir[ctx_->active_roots] = all_dir[i];
        ctx_->root_slot[ctx_->active_roots++] = i;
      }
    const int n_roots = ctx_->active_roots;
    if (method_ == Method::Explicit) {
      // a one-step method needs no history: it starts from the state, and from its last step
      // size rather than ERKStep's estimate of a first step (-3 % instructions at 1 g)
      double* z = N_VGetArrayPointer(z_.get());
      std::memcpy(z, y(), sizeof(double) * kExplicitStates);
      for (int k = 0; k < int(std::size(kExplicitWorks)); ++k) z[kExplicitStates + k] = works()[kExplicitWorks[k]];
      ctx_->d_tip_frozen = y()[kDTip];
      ctx_->d_shaft_frozen = y()[kDShaft];
      double h = 0.0;
      CheckArkFlag(ERKStepGetCurrentStep(erk_.get(), &h), "ERKStepGetCurrentStep");
      CheckArkFlag(ERKStepReset(erk_.get(), t_, z_.get()), "ERKStepReset");
      if (h > 0.0) CheckArkFlag(ERKStepSetInitStep(erk_.get(), h), "ERKStepSetInitStep");
      CheckArkFlag(ERKStepRootInit(erk_.get(), n_roots, n_roots > 0 ? ErkRoots : nullptr), "ERKStepRootInit");
      if (n_roots > 0) CheckArkFlag(ERKStepSetRootDirection(erk_.get(), dir.data()), "ERKStepSetRootDirection");
      return;
    }
    // start from the last step size rather than CVODES' tiny default: restarts are frequent (every
    // increment and every switch) and the error test shrinks a step that is too bold
    double h = 0.0;
    CheckFlag(CVodeGetCurrentStep(mem_.get(), &h), "CVodeGetCurrentStep");
    CheckFlag(CVodeReInit(mem_.get(), t_, y_.get()), "CVodeReInit");
    if (h > 0.0) CheckFlag(CVodeSetInitStep(mem_.get(), 0.5 * h), "CVodeSetInitStep");
    CheckFlag(CVodeQuadReInit(mem_.get(), q_.get()), "CVodeQuadReInit");
    CheckFlag(CVodeRootInit(mem_.get(), n_roots, n_roots > 0 ? Roots : nullptr), "CVodeRootInit");
    if (n_roots > 0) CheckFlag(CVodeSetRootDirection(mem_.get(), dir.data()), "CVodeSetRootDirection");
  }

  // integrates towards t_out; returns CV_ROOT_RETURN (roots in `found`), CV_SUCCESS, or a failure
  // flag (a CVODES or ARKODE flag: FlagName names it)
  int Advance(double t_out, std::array<int, kRoots>& found) {
    double t_reached = t_;
    if (method_ == Method::Explicit) {
      int flag = ERKStepEvolve(erk_.get(), t_out, z_.get(), &t_reached, ARK_NORMAL);
      if (flag >= 0) {
        t_ = t_reached;
        const double* z = N_VGetArrayPointer(z_.get());
        std::memcpy(y(), z, sizeof(double) * kExplicitStates);
        double* q = N_VGetArrayPointer(q_.get());
        for (int k = 0; k < int(std::size(kExplicitWorks)); ++k) q[kExplicitWorks[k]] = z[kExplicitStates + k];
      }
      if (flag == ARK_ROOT_RETURN) {
        std::array<int, kRoots> active{};
        CheckArkFlag(ERKStepGetRootInfo(erk_.get(), active.data()), "ERKStepGetRootInfo");
        ExpandRootInfo(active, found);
        ++stats_.root_events;
        return CV_ROOT_RETURN;
      }
      return flag >= 0 ? CV_SUCCESS : flag;
    }
    int flag = CVode(mem_.get(), t_out, y_.get(), &t_reached, CV_NORMAL);
    if (flag >= 0) {
      t_ = t_reached;
      double tq;
      CheckFlag(CVodeGetQuad(mem_.get(), &tq, q_.get()), "CVodeGetQuad");
    }
    if (flag == CV_ROOT_RETURN) {
      std::array<int, kRoots> active{};
      CheckFlag(CVodeGetRootInfo(mem_.get(), active.data()), "CVodeGetRootInfo");
      ExpandRootInfo(active, found);
      ++stats_.root_events;
    }
    return flag;
  }

  // the integrator's root flags of the active slots, placed at their RootSlot
  void ExpandRootInfo(const std::array<int, kRoots>& active, std::array<int, kRoots>& found) const {
    found.fill(0);
    for (int i = 0; i < ctx_->active_roots; ++i) found[ctx_->root_slot[i]] = active[i];
  }

  // adds a stage's closed-form works at its end (the next Restart passes them to the integrator)
  void AddWorks(const PathWorks& w) {
    double* q = N_VGetArrayPointer(q_.get());
    q[kWTP] += w.W_TP;
    q[kWTO] += w.W_TO;
    q[kWSR] += w.W_SR;
  }

  // "CVODES CV_CONV_FAILURE" or "ARKODE ARK_ERR_FAILURE" for a failure flag of Advance
  std::string FlagName(int flag) const {
    return method_ == Method::Explicit ? "ARKODE " + ArkodeFlagName(flag) : "CVODES " + CvodeFlagName(flag);
  }

  // counters so far: those banked at restarts plus the current segment's (idempotent)
  SolverStats Stats() {
    SolverStats banked = stats_;
    long erk[3] = {erk_steps_, erk_rhs_, erk_fails_};
    Accumulate();
    SolverStats total = stats_;
    stats_ = banked;
    erk_steps_ = erk[0];
    erk_rhs_ = erk[1];
    erk_fails_ = erk[2];
    return total;
  }

 private:
  // banks the current segment's counters (CVODES resets its counters at CVodeReInit, ERKStep's
  // run on across resets)
  void Accumulate() {
    long v = 0;
    if (method_ == Method::Explicit) {
      CheckArkFlag(ERKStepGetNumSteps(erk_.get(), &v), "ERKStepGetNumSteps");
      stats_.steps += v - erk_steps_;
      erk_steps_ = v;
      CheckArkFlag(ERKStepGetNumRhsEvals(erk_.get(), &v), "ERKStepGetNumRhsEvals");
      stats_.rhs_evals += v - erk_rhs_;
      erk_rhs_ = v;
      CheckArkFlag(ERKStepGetNumErrTestFails(erk_.get(), &v), "ERKStepGetNumErrTestFails");
      stats_.error_test_fails += v - erk_fails_;
      erk_fails_ = v;
      return;
    }
    CheckFlag(CVodeGetNumSteps(mem_.get(), &v), "CVodeGetNumSteps");
    stats_.steps += v;
    CheckFlag(CVodeGetNumRhsEvals(mem_.get(), &v), "CVodeGetNumRhsEvals");
    stats_.rhs_evals += v;
    CheckFlag(CVodeGetNumJacEvals(mem_.get(), &v), "CVodeGetNumJacEvals");
    stats_.jac_evals += v;
    CheckFlag(CVodeGetNumErrTestFails(mem_.get(), &v), "CVodeGetNumErrTestFails");
    stats_.error_test_fails += v;
    CheckFlag(CVodeGetNumNonlinSolvConvFails(mem_.get(), &v), "CVodeGetNumNonlinSolvConvFails");
    stats_.nonlinear_fails += v;
  }

  // library code never prints: SUNDIALS messages are kept for the run summary
  static void ErrorHandler(int /*code*/, const char* module, const char* function, char* msg, void* data) {
    *static_cast<std::string*>(data) = std::string(module) + " " + function + ": " + msg;
  }

  static constexpr double kWorkAtol = 1e-9;  // [J] absolute tolerance on the works

  std::string last_error_;
  SundialsContext sun_;
  Context* ctx_;
  CycleOptions opt_;
  NVectorPtr y_, q_, abstol_, z_, zatol_;
  MatrixPtr A_;
  LinSolPtr LS_;
  CvodePtr mem_;
  ErkPtr erk_;
  Method method_ = Method::Bdf;
  double t_ = 0.0;
  SolverStats stats_;
  long erk_steps_ = 0, erk_rhs_ = 0, erk_fails_ = 0;  // ERKStep's counters when last banked
};

// mass, damping and unloading stiffness of an anchor wall from its curve
void SetAnchorDynamics(Anchor& a, const Scene& s, double rho_b, double part_mass) {
  double h = a.curve->length();
  double G_mean = a.curve->MeanShearModulus(), K = 0.0;
  for (const auto& pt : a.curve->points()) K += 4.0 * M_PI * pt.G * pt.weight;  // dF/du of 2 pi a h (p0 + 2 G u / a0) at u = 0
  a.m = part_mass + s.rom.added_mass_factor * rho_b * M_PI * a.R0 * a.R0 * h;
  a.c = s.rom.damping_factor * 2.0 * M_PI * a.R0 * h * std::sqrt(G_mean * rho_b);
  a.K_el = K;
}

// what the time series records
CycleSample Sample(const Context& c, double t, int cycle, const double* y, const double* w) {
  Forces f = Evaluate(c, y);
  CycleSample s;
  s.t = t;
  s.cycle = cycle;
  s.stage = c.stage;
  s.ER_S = y[kUS] / c.m->g.R_S;
  s.ER_T = y[kUT] / c.m->g.R_c;
  s.v_S = y[kVS];
  s.v_T = y[kVT];
  s.z_tip = c.z_cone0 + y[kDTip];
  s.z_shaft = c.z_shaft0 + y[kDShaft];
  s.F_S_r = f.F_S;
  s.F_Tcyl_r = f.F_T;
  s.Q_T = f.Q_T;
  s.Q_S = f.Q_S;
  s.F_x = f.F_x;
  PathWorks p = PathWorksSoFar(c, y);
  double W = p.W_TP + p.W_TO + p.W_SR;
  for (int i = 0; i < kWorks; ++i) W += w[i];
  s.W_tot = W;
  return s;
}


// How a stage ended: the criterion, or the failure with its message.
struct StageOutcome {
  StageEnd end = StageEnd::C1;
  std::string message;  // for a failure: where and why
};

using RootHandler = std::function<std::optional<StageOutcome>(const std::array<int, kRoots>&)>;

// One run: the initial penetration's forces, then the cycles, each a sequence of modes of one
// integrator. The stage rules (targets, increments, limits, records, works) are the shared ones of
// common/cycle_rules.h; this class holds only the ROM's control flow around them.
class CycleRun {
 public:
  CycleRun(const Scene& scene, const CycleOptions& options, const CycleRecorder& recorder)
      : scene_(scene), cy_(scene.cycle), options_(options), recorder_(recorder) {
    model_.scene = &scene;
    model_.g = MakeProbeGeometry(scene.probe);
    model_.rho_b = BulkDensity(scene.soil);
    model_.advance_max = AdvanceLimit(cy_, scene.probe.cone_diameter);
    model_.oscillation = ParseOscillationModel(scene.rom.oscillation_model);
    c_.m = &model_;
    c_.shaft.R0 = model_.g.R_S;
    c_.tip.R0 = model_.g.R_c;
  }

  RunSummary Run() {
    auto wall_start = std::chrono::steady_clock::now();
    out_.engine = "rom";
    out_.gravity = scene_.gravity;
    // initial penetration: forces at the end, Q_S grows with depth so its maximum is at the end
    ip_ = PenetrationAt(scene_, scene_.ip.depth);
    out_.ip = IpResult{scene_.ip.depth, ip_.Q_T(), ip_.Q_S()};
    c_.z_cone0 = scene_.ip.depth;
    c_.z_shaft0 = DepthsClosed(model_.g, scene_.ip.depth).shaft_bot;
    try {
      integ_.emplace(&c_, options_);
      for (int cycle = 1; cycle <= cy_.cycles && out_.status == RunStatus::Ok; ++cycle) {
        if (!RunCycle(cycle)) break;
        out_.cycles_completed = cycle;
        if (cy_.target_depth > 0.0 && c_.z_cone0 >= cy_.target_depth) break;
        if (cy_.target_depth > 0.0 && cycle == cy_.cycles)
          Fail(RunStatus::TargetNotReached,
               "cycle.target_depth not reached within cycle.cycles = " + std::to_string(cy_.cycles));
      }
      out_.solver = integ_->Stats();
      const double* w = integ_->works();
      out_.work = Works{w[kWSE], w[kWTP], w[kWTO], w[kWTAE], w[kWSC], w[kWSR], w[kWTAC]};
    } catch (const NumericalError& e) {
      out_.status = RunStatus::SolverFailure;
      out_.message = e.what();
    } catch (const InputError& e) {
      // a parameter combination outside a sub-model's validity (e.g. soil too soft for the cavity
      // solution's small elastic strains at this stress): a named status, not a crash
      out_.status = RunStatus::InvalidInput;
      out_.message = e.what();
    }
    out_.depth_reached = c_.z_cone0;
    out_.advance_per_cycle = out_.cycles_completed > 0 ? total_advance_ / out_.cycles_completed : 0.0;
    out_.energy_per_m = total_advance_ > 0.0 ? out_.work.total() / total_advance_ : 0.0;
    out_.solver.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    return out_;
  }

 private:
  Integrator& integ() { return *integ_; }
  double* y() { return integ_->y(); }

  void Fail(RunStatus status, const std::string& message) {
    out_.status = status;
    out_.message = message;
  }

  double WorksSum() {
    double W = 0.0;
    for (int i = 0; i < kWorks; ++i) W += integ().works()[i];
    return W;
  }

  StageSnapshot Snapshot() { return StageSnapshot{integ().t(), y()[kUS], y()[kUT], WorksSum()}; }

  // the stage record; the next stage starts here
  void CloseStage(StageEnd end) {
    integ().AddWorks(PathWorksSoFar(c_, y()));
    Forces f = Evaluate(c_, y());
    StageSnapshot now = Snapshot();
    out_.stages.push_back(MakeStageRecord(c_.stage, cycle_, end, stage_start_, now, StageLoads{f.F_S, f.F_T, f.Q_T},
                                          y()[kDTip], y()[kDShaft], model_.g.R_S, model_.g.R_c));
    stage_start_ = now;
  }

  // a failed stage is recorded with its failure, and the run stops
  bool StopOnFailure(const StageOutcome& o) {
    if (IsCriterion(o.end)) return false;
    Fail(StatusOf(o.end), o.message);
    CloseStage(o.end);
    return true;
  }

  double ShaftOrTipRelaxation(const Anchor& a) {
    return &a == &c_.shaft ? ShaftRelaxation(c_, y()[kDTip]) : TipRelaxation(c_, y()[kUS]);
  }

  void TurnToUnloading(Anchor& a, double u) {
    a.h.F_turn = SoilForce(a, u, ShaftOrTipRelaxation(a));
    a.h.u_turn = u;
    a.h.unloading = true;
  }

  // a force-controlled wall whose soil pushes harder than the actuator moves inwards from rest:
  // it starts on the elastic unloading branch (the v = 0 root cannot fire at the restart itself)
  void SettleDirection(Anchor& a, double u, double v) {
    if (a.control != Control::Force || a.h.unloading || v > 0.0) return;
    if (a.F_app < SoilForce(a, u, ShaftOrTipRelaxation(a))) TurnToUnloading(a, u);
  }

  void BeginStage(Stage s) {
    c_.stage = s;
    SettleDirection(c_.shaft, y()[kUS], y()[kVS]);
    SettleDirection(c_.tip, y()[kUT], y()[kVT]);
    integ().Restart();
  }

  // an anchor stops where it is and keeps its force (held: it unloads elastically if pulled)
  void Hold(Anchor& a, int v_index, int u_index) {
    a.control = Control::Held;
    y()[v_index] = 0.0;
    if (!a.h.unloading) TurnToUnloading(a, y()[u_index]);
  }

  void HoldTipAtLimit() {
    Hold(c_.tip, kVT, kUT);
    integ().Restart();
  }

  // runs the current stage until one of its end events: the criterion, or a failure
  StageOutcome RunStage(const RootHandler& on_root) {
    double t_limit = integ().t() + options_.max_stage_time;
    while (true) {
      double t_out = t_limit;
      if (recorder_ && options_.record_interval > 0.0) {
        if (next_record_ <= integ().t()) {
          recorder_(Sample(c_, integ().t(), cycle_, y(), integ().works()));
          next_record_ = integ().t() + options_.record_interval;
        }
        t_out = std::min(t_limit, next_record_);
      }
      std::array<int, kRoots> found{};
      int flag = integ().Advance(t_out, found);
      if (flag < 0)
        return {StageEnd::SolverFailure, integ().FlagName(flag) + " in " + StageName(c_.stage) + " of cycle " +
                                             std::to_string(cycle_) + " at t = " + FormatValue(integ().t()) + " s (" +
                                             integ().last_error() + ")"};
      if (flag == CV_ROOT_RETURN) {
        // hysteresis switches first: they change the force law, not the stage
        bool restart = false;
        if (found[kRootShaftMode]) {
          if (c_.shaft.h.unloading) c_.shaft.h.unloading = false;
          else TurnToUnloading(c_.shaft, y()[kUS]);
          restart = true;
        }
        if (found[kRootTipMode]) {
          if (c_.tip.h.unloading) c_.tip.h.unloading = false;
          else TurnToUnloading(c_.tip, y()[kUT]);
          restart = true;
        }
        if (auto end = on_root(found)) return *end;
        if (restart) integ().Restart();
        continue;
      }
      if (integ().t() >= t_limit - 1e-12)
        return {StageEnd::Timeout, std::string(StageName(c_.stage)) + " of cycle " + std::to_string(cycle_) +
                                       " did not end within " + FormatValue(options_.max_stage_time) + " s"};
    }
  }

  // The increment-settling rule of common/cycle_rules.h (IncrementSettling) located by two roots:
  // the velocity falling below settle_velocity, or its peak when that stays below. The next
  // increment applies the shared ForceIncrements' force; after the last the stage ends on `done`.
  std::optional<StageOutcome> IncrementRoot(const std::array<int, kRoots>& found, double v, StageEnd done, Anchor& a) {
    bool settled = found[kRootSettle] || (found[kRootPeak] && v < cy_.settle_velocity);
    if (!settled) return std::nullopt;
    if (increment_ >= inc_.count) return StageOutcome{done, {}};
    ++increment_;
    a.F_app = inc_.Applied(increment_);
    integ().Restart();
    return std::nullopt;
  }

  // a force-controlled stage of `a` (SE: the shaft, TAE: the tip) in increments to `target`,
  // ending on `done` or on the expansion-limit criterion `limit`
  StageOutcome RunIncrements(Stage s, Anchor& a, int v_index, double target, StageEnd done, StageEnd limit) {
    a.control = Control::Force;
    inc_ = ForceIncrements{a.curve->Force(0.0), target, cy_.increments};
    increment_ = 1;
    a.F_app = inc_.Applied(1);
    BeginStage(s);
    if (inc_.AlreadyReached()) return {done, {}};  // the soil already presses with the target force
    const int limit_root = s == Stage::SE ? kRootC2 : kRootGeom;
    return RunStage([&](const std::array<int, kRoots>& found) -> std::optional<StageOutcome> {
      if (found[limit_root]) return StageOutcome{limit, {}};
      return IncrementRoot(found, y()[v_index], done, a);
    });
  }

  // one cycle from rest at the current depth; false when the run stops
  bool RunCycle(int cycle) {
    cycle_ = cycle;
    next_record_ = integ().t();
    for (int i = 0; i < kStates; ++i) y()[i] = 0.0;
    c_.sc_done = false;
    c_.shaft.h = c_.tip.h = Hysteresis{};
    c_.tip.curve.reset();
    PartDepths dep = DepthsOpen(model_.g, c_.z_cone0, c_.z_shaft0);
    if (c_.z_cone0 + model_.advance_max >= scene_.chamber.height) {
      Fail(RunStatus::ChamberBottom, "the cone point would pass the chamber bottom in cycle " + std::to_string(cycle));
      return false;
    }
    c_.shaft.curve.emplace(scene_, AnchorKind::Shaft, dep.shaft_top, dep.shaft_bot, model_.g.R_S, AnchorTableMax(cy_.ER_S_max));
    SetAnchorDynamics(c_.shaft, scene_, model_.rho_b, model_.g.mass_shaft);
    // l = l_r (p0 / 1 kPa)^n_l at the shaft's mid-depth (1 kPa: the study's shaft stress at ~1 g)
    double p0_shaft = SoilStateAt(scene_.soil, scene_.gravity, 0.5 * (dep.shaft_top + dep.shaft_bot)).p0;
    c_.relaxation_length = scene_.rom.relaxation_length * std::pow(p0_shaft / 1e3, scene_.rom.relaxation_exponent);
    double F_peak = ShaftPeakForce(*c_.shaft.curve, scene_.rom);
    double F_target = ShaftAnchorTarget(cy_, F_peak);
    // TPO and SR resistances at the ends of their ranges (the IP forces at the first cycle's depth)
    // (a probe wished in place: in the first cycle no pushed cone has passed the tip's soil; the
    // oscillating cone of TPO loosens the soil it passes rather than compressing it, as the DEM
    // reference's TAE shows: docs/rom_vs_dem.md)
    const bool no_ip = cycle == 1 && scene_.ip.install == "wished_in_place";
    PenetrationForces at_start = cycle == 1 && !no_ip ? ip_ : PenetrationAt(scene_, c_.z_cone0, !no_ip);
    PenetrationForces at_limit = PenetrationAt(scene_, c_.z_cone0 + model_.advance_max, !no_ip);
    c_.QT0 = at_start.Q_T();
    c_.QT1 = at_limit.Q_T();
    c_.qc0 = at_start.q_c;
    c_.qc1 = at_limit.q_c;
    // Q_S,max of the IP at this depth; none when the probe is wished in place (no IP)
    double Q_S_ref = no_ip ? 0.0 : at_start.Q_S();
    if (cycle == 1) {
      out_.F_S_r_peak = F_peak;
      out_.F_S_r_target = F_target;
    }
    stage_start_ = Snapshot();

    // SE: force-controlled shaft expansion in increments to the target (C1) or C2
    c_.tip.control = Control::Held;
    StageOutcome end = RunIncrements(Stage::SE, c_.shaft, kVS, F_target, StageEnd::C1, StageEnd::C2);
    if (StopOnFailure(end)) return false;
    CloseStage(end.end);

    // TPO: tip pushed at v_p with oscillation; the shaft holds F_target (C2, C3, C4)
    c_.shaft.F_app = F_target;
    BeginStage(Stage::TPO);
    end = RunStage([&](const std::array<int, kRoots>& found) -> std::optional<StageOutcome> {
      if (found[kRootC2]) return StageOutcome{StageEnd::C2, {}};
      if (found[kRootGeom]) return StageOutcome{StageEnd::C4, {}};
      if (found[kRootCapacity]) return StageOutcome{StageEnd::C3, {}};
      return std::nullopt;
    });
    if (StopOnFailure(end)) return false;
    double Q_T_end = QT(c_, y()[kDTip]);
    CloseStage(end.end);
    if (NoAdvance(y()[kDTip], scene_.probe.cone_diameter)) {
      Fail(RunStatus::NoAdvance,
           "the shaft anchor could not push the tip (C3 at the start of TPO) in cycle " + std::to_string(cycle));
      return false;
    }

    // TAE: the shaft is held; the tip anchor expands in increments to (Q_S + Q_T) / mu
    Hold(c_.shaft, kVS, kUS);  // held: the force stays
    PartDepths now = DepthsOpen(model_.g, c_.z_cone0 + y()[kDTip], c_.z_shaft0);
    c_.tip.curve.emplace(scene_, AnchorKind::Tip, now.tip_top, now.tip_bot, model_.g.R_c, AnchorTableMax(cy_.ER_T_max),
                         !no_ip);
    SetAnchorDynamics(c_.tip, scene_, model_.rho_b, scene_.probe.density * M_PI * model_.g.R_c * model_.g.R_c * model_.g.h_T);
    // the held shaft loses what the tip anchor's expansion relieves at its wall (until the cycle ends)
    if (scene_.rom.tip_shaft_interaction == "elastic")
      c_.k_TS = TipShaftUnloadingStiffness(c_.shaft.curve->MeanShearModulus(), model_.g.R_c, model_.g.h_T, model_.g.R_S,
                                           model_.g.h_S, now.tip_top - now.shaft_bot);
    double F_T_target = TipAnchorTarget(Q_S_ref, Q_T_end, scene_.soil.friction);
    if (cycle == 1) out_.F_Tcyl_r_target = F_T_target;
    end = RunIncrements(Stage::TAE, c_.tip, kVT, F_T_target, StageEnd::C5, StageEnd::C6);
    if (StopOnFailure(end)) return false;
    CloseStage(end.end);

    // SC: the shaft contracts at constant rate to its original diameter (C7)
    c_.tip.F_app = F_T_target;
    c_.shaft.control = Control::Kinematic;
    y()[kVS] = -cy_.contraction_velocity;
    c_.u_S_sc_start = y()[kUS];
    if (AtExpansionLimit(y()[kUT] / model_.g.R_c, cy_.ER_T_max)) Hold(c_.tip, kVT, kUT);  // TAE ended at C6
    BeginStage(Stage::SC);
    if (y()[kUS] <= 0.0) {
      end = {StageEnd::C7, {}};
    } else {
      end = RunStage([&](const std::array<int, kRoots>& found) -> std::optional<StageOutcome> {
        if (found[kRootGeom]) return StageOutcome{StageEnd::C7, {}};
        if (found[kRootC2]) HoldTipAtLimit();
        return std::nullopt;
      });
    }
    if (StopOnFailure(end)) return false;
    y()[kUS] = 0.0;
    y()[kVS] = 0.0;
    c_.shaft.control = Control::Held;
    c_.sc_done = true;
    CloseStage(end.end);

    // SR: the shaft is dragged down until it has advanced as far as the tip (C8); C9 fails it
    c_.passive_entry = scene_.rom.retraction_resistance == "passive_entry";
    if (c_.passive_entry) {
      c_.QS0 = PassiveEntryRate(scene_, c_.z_shaft0);
      c_.QS1 = PassiveEntryRate(scene_, c_.z_shaft0 + y()[kDTip]);
    } else {
      c_.QS0 = at_start.Q_S();
      c_.QS1 = y()[kDTip] >= model_.advance_max * (1.0 - 1e-9) ? at_limit.Q_S()
                                                              : PenetrationAt(scene_, c_.z_cone0 + y()[kDTip]).Q_S();
    }
    BeginStage(Stage::SR);
    end = RunStage([&](const std::array<int, kRoots>& found) -> std::optional<StageOutcome> {
      if (found[kRootCapacity])
        return StageOutcome{StageEnd::AnchorSlip,
                            "the tip anchor's capacity fell below the shaft resistance (C9) in SR of cycle " +
                                std::to_string(cycle_)};
      if (found[kRootGeom]) return StageOutcome{StageEnd::C8, {}};
      if (found[kRootC2]) HoldTipAtLimit();
      return std::nullopt;
    });
    if (StopOnFailure(end)) return false;
    CloseStage(end.end);

    // TAC: the tip anchor contracts at constant rate to its original size (C10)
    c_.tip.control = Control::Kinematic;
    if (!c_.tip.h.unloading) TurnToUnloading(c_.tip, y()[kUT]);
    y()[kVT] = -cy_.contraction_velocity;
    BeginStage(Stage::TAC);
    if (y()[kUT] <= 0.0) {
      end = {StageEnd::C10, {}};
    } else {
      end = RunStage([&](const std::array<int, kRoots>& found) -> std::optional<StageOutcome> {
        if (found[kRootGeom]) return StageOutcome{StageEnd::C10, {}};
        return std::nullopt;
      });
    }
    if (StopOnFailure(end)) return false;
    y()[kUT] = 0.0;
    y()[kVT] = 0.0;
    c_.tip.control = Control::Held;
    CloseStage(end.end);
    if (recorder_) recorder_(Sample(c_, integ().t(), cycle, y(), integ().works()));
    c_.k_TS = 0.0;

    // the next cycle starts where this one ended
    double advance = y()[kDShaft];
    total_advance_ += advance;
    c_.z_cone0 += y()[kDTip];
    c_.z_shaft0 += advance;
    return true;
  }

  const Scene& scene_;
  const CycleSpec& cy_;
  const CycleOptions options_;
  const CycleRecorder& recorder_;
  CycleModel model_;
  Context c_;
  std::optional<Integrator> integ_;
  RunSummary out_;
  PenetrationForces ip_{};
  double total_advance_ = 0.0;
  double next_record_ = 0.0;
  int cycle_ = 1;
  StageSnapshot stage_start_;
  ForceIncrements inc_;
  int increment_ = 0;
};

}  // namespace

void ValidateCycleOptions(const CycleOptions& o) {
  auto bad = [](const std::string& field, double v, const std::string& allowed) {
    throw InputError("solver option " + field + " = " + FormatValue(v) + ": " + allowed);
  };
  if (!(o.rtol > 0.0 && o.rtol < 1.0)) bad("rtol", o.rtol, "must be in (0, 1)");
  if (!(o.atol_length > 0.0) || !std::isfinite(o.atol_length)) bad("atol_length", o.atol_length, "must be > 0 m");
  if (!(o.atol_velocity > 0.0) || !std::isfinite(o.atol_velocity)) bad("atol_velocity", o.atol_velocity, "must be > 0 m/s");
  if (o.max_steps < 1) bad("max_steps", double(o.max_steps), "must be >= 1");
  if (!(o.max_stage_time > 0.0) || !std::isfinite(o.max_stage_time)) bad("max_stage_time", o.max_stage_time, "must be > 0 s");
  if (!(o.record_interval >= 0.0) || !std::isfinite(o.record_interval))
    bad("record_interval", o.record_interval, "must be >= 0 s (0: no time series)");
}

RunSummary RunCycles(const Scene& scene, const CycleOptions& options, const CycleRecorder& recorder) {
  ValidateCycleOptions(options);
  return CycleRun(scene, options, recorder).Run();
}

}  // namespace burrow::rom
