#include "dem_reference/element_test.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>

#include "common/error.h"
#include "common/text.h"
#include "dem_reference/bed.h"
#include "dem_reference/wall.h"

namespace burrow::dem {
namespace {

constexpr double kServoAlpha = 0.2;         // share of a wall's stress error corrected per step
constexpr double kApproach = 0.1;           // below this share of its target a servoed wall closes at its cap
constexpr double kEquilibriumStress = 5e-3; // |sigma / target - 1| of every servoed axis
constexpr double kEquilibriumForce = 1e-3;  // mean |net force on a grain| / (p d_mean^2)
constexpr double kPrepRate = 10.0;          // compression: I x this (the state is not measured)
constexpr std::int64_t kCheck = 500;        // [steps] between checks while equilibrating
constexpr std::int64_t kMaxEquilibriumSteps = 6000000;
constexpr double kTransits = 40.0;          // a probe's ramp lasts this many wave transits
constexpr double kIntegralTransits = 10.0;  // the servo's integral time in wave transits
constexpr double kAspect = 2.0;             // the triaxial sample's height / width (as a laboratory specimen)
constexpr double kOedometerAspect = 4.0;    // the oedometer's loose cloud: about 2 once compressed
constexpr double kOedometerMaxStrain = 0.75;
// q/p beyond this (phi_mob > 57.6 deg, sigma_3 / sigma_1 < 0.05) is a column of sticking,
// non-rotating grains spanning the sample between the platens, not the soil's strength: the test ends
constexpr double kJammedStressRatio = 2.4;
constexpr double kJamMargin = 0.02;         // [-] axial strain dropped before a jam
constexpr double kSmooth = 0.02;            // [-] running-median window of the peak (axial strain)
constexpr double kPlateauStart = 0.08;      // [-] the stress ratio's plateau: past this axial strain
constexpr double kJamRise = 2.0 * M_PI / 180.0;  // [rad] a jam: the smoothed angle this far above the plateau
constexpr double kDilationWindow = 0.01;    // [-] the dilation rate: slopes over this much axial strain

// The six walls of the box: 2a at lo[a] (normal +e_a), 2a+1 at hi[a] (normal -e_a). Each axis
// is servoed to a stress, moved at a given speed, or ramped through a prescribed strain.
class BoxDriver final : public WallDriver {
 public:
  enum class Mode { kServo, kSpeed, kRamp };
  struct Axis {
    Mode mode = Mode::kServo;
    double target = 0.0;  // [Pa] kServo
    double u = 0.0;       // [m/s] outward speed of each wall (kSpeed: given; kServo: the servo's)
    double ui = 0.0;      // [m/s] kServo: the integral part of u
    double L_ref = 0.0, eps_from = 0.0, eps_to = 0.0, t0 = 0.0, T = 1.0;  // kRamp: strain of L_ref
    double centre = 0.0;
  };
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  Axis axis[3];
  double dt = 0.0;     // [s] the model's step (servo gain)
  double u_max = 0.0;  // [m/s] servo speed cap
  double tau_i = 1.0;  // [s] servo integral time
  // the loads averaged since the last Reset
  double sum_sigma[3] = {0, 0, 0};
  std::int64_t n_sum = 0;

  BoxDriver() : planes_(6) {}
  double Length(int a) const { return hi[a] - lo[a]; }
  double Area(int a) const { return Length((a + 1) % 3) * Length((a + 2) % 3); }
  double Volume() const { return Length(0) * Length(1) * Length(2); }
  void Reset() {
    std::fill(sum_sigma, sum_sigma + 3, 0.0);
    n_sum = 0;
  }
  double MeanSigma(int a) const { return n_sum > 0 ? sum_sigma[a] / double(n_sum) : 0.0; }
  void Servo(int a, double target) {
    if (axis[a].mode != Mode::kServo) axis[a].ui = 0.0;
    axis[a].mode = Mode::kServo;
    axis[a].target = target;
  }
  void Speed(int a, double u) {
    axis[a].mode = Mode::kSpeed;
    axis[a].u = u;
  }
  // the axis' length from (1 - eps_from) L to (1 - eps_to) L over [t0, t0 + T] (cosine), L the current length
  void Ramp(int a, double eps_from, double eps_to, double t0, double T, double L_ref) {
    Axis& x = axis[a];
    x.mode = Mode::kRamp;
    x.L_ref = L_ref;
    x.eps_from = eps_from;
    x.eps_to = eps_to;
    x.t0 = t0;
    x.T = T;
    x.centre = 0.5 * (lo[a] + hi[a]);
  }
  const std::vector<PlaneWall>& PlanesAt(double t) override {
    const double h = t - t_last_;
    t_last_ = t;
    for (int a = 0; a < 3; ++a) {
      Axis& x = axis[a];
      if (x.mode == Mode::kRamp) {
        const double tau = std::clamp((t - x.t0) / x.T, 0.0, 1.0);
        const double eps = x.eps_from + (x.eps_to - x.eps_from) * 0.5 * (1.0 - std::cos(M_PI * tau));
        const double rate = (tau > 0.0 && tau < 1.0)
                                ? (x.eps_to - x.eps_from) * 0.5 * M_PI / x.T * std::sin(M_PI * tau)
                                : 0.0;
        const double L = x.L_ref * (1.0 - eps);
        lo[a] = x.centre - 0.5 * L;
        hi[a] = x.centre + 0.5 * L;
        x.u = -0.5 * x.L_ref * rate;
      } else {
        lo[a] -= x.u * h;
        hi[a] += x.u * h;
      }
      PlaneWall& pl = planes_[2 * a];
      PlaneWall& ph = planes_[2 * a + 1];
      pl = PlaneWall{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
      ph = pl;
      pl.point[a] = lo[a];
      pl.normal[a] = 1.0;
      pl.velocity[a] = -x.u;
      ph.point[a] = hi[a];
      ph.normal[a] = -1.0;
      ph.velocity[a] = x.u;
    }
    return planes_;
  }
  bool Loads(double t, double step_dt, const std::vector<WallLoad>& loads) override {
    (void)t;
    for (int a = 0; a < 3; ++a) {
      const double A = Area(a);
      // the walls are frictionless: the elastic normal force is the static load (the dashpots
      // would feed the wall's own velocity back into the servo at once)
      const double s_lo = loads[2 * a].elastic / A, s_hi = loads[2 * a + 1].elastic / A;
      const double sigma = 0.5 * (s_lo + s_hi);
      sum_sigma[a] += sigma;
      Axis& x = axis[a];
      if (x.mode != Mode::kServo) continue;
      // far below the target (a loose cloud): inward at the cap; near it, the gain of the measured
      // contacts, but never above that of a dense layer at the target stress (few or
      // intermittent contacts at a wall must not make the wall jump)
      const double S = std::max(loads[2 * a].stiffness + loads[2 * a + 1].stiffness, LayerStiffness(a, x.target));
      // proportional (the wall layer's stiffness) plus integral action (over tau_i, a few wave
      // transits of the sample): the integral carries the speed a dilating or contracting sample
      // needs, so that the stress holds its target without a steady error
      const double up = kServoAlpha * 2.0 * A * (sigma - x.target) / (S * dt);
      x.ui = std::clamp(x.ui + up * step_dt / tau_i, -u_max, u_max);
      double u = sigma < kApproach * x.target ? -u_max : up + x.ui;
      x.u = std::clamp(u, -u_max, u_max);
    }
    ++n_sum;
    return true;
  }
  void SetTime(double t) { t_last_ = t; }
  // [N/m] the normal stiffness of the grains touching both walls of axis a in a dense layer at
  // stress sigma: about 0.7 contacts per d^2 of wall, each carrying sigma d^2 / 0.7 (Hertz, R* = R)
  double LayerStiffness(int a, double sigma) const {
    const double A = Area(a), n_w = 0.7 * A / (d * d), f = sigma * A / n_w, R = 0.5 * d;
    const double delta = std::pow(3.0 * f / (4.0 * E_wall * std::sqrt(R)), 2.0 / 3.0);
    return 2.0 * n_w * 2.0 * E_wall * std::sqrt(R * delta);
  }
  double d = 0.0;       // [m] mean grain diameter
  double E_wall = 0.0;  // [Pa] effective modulus E* of a grain-wall contact

 private:
  std::vector<PlaneWall> planes_;
  double t_last_ = 0.0;
};

DemSpec BoxSpec(const ElementTestSetup& s, const Material& grain, double friction, const BoxDriver& box) {
  DemSpec spec;
  spec.grain = grain;
  spec.grain.friction = friction;
  spec.wall = grain;  // the walls: the grains' stiffness, frictionless
  spec.wall.friction = 0.0;
  spec.probe = spec.wall;
  spec.r_min = 0.5 * s.d_min;
  spec.r_max = 0.5 * s.d_max;
  spec.gravity[0] = spec.gravity[1] = spec.gravity[2] = 0.0;
  spec.rotation_free = s.rotation_free;
  spec.time_step_safety = s.time_step_safety;
  spec.max_overlap_ratio = s.max_overlap;
  for (int a = 0; a < 3; ++a) {
    PlaneWall lo{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, hi = lo;
    lo.point[a] = box.lo[a];
    lo.normal[a] = 1.0;
    hi.point[a] = box.hi[a];
    hi.normal[a] = -1.0;
    spec.planes.push_back(lo);
    spec.planes.push_back(hi);
  }
  return spec;
}

// random sequential insertion of n spheres (diameters uniform in [d_min, d_max]) in a box W x W x
// aspect W at the solid fraction f, largest first
DemState InsertBox(const DemModel& model, const ElementTestSetup& s, double aspect, BoxDriver& box) {
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<double> r(size_t(s.n_particles));
  double solid = 0.0;
  for (double& ri : r) {
    ri = 0.5 * (s.d_min + (s.d_max - s.d_min) * U(rng));
    solid += 4.0 / 3.0 * M_PI * ri * ri * ri;
  }
  std::sort(r.begin(), r.end(), std::greater<>());
  const double W = std::cbrt(solid / (s.insertion_fraction * aspect));
  const double L[3] = {W, W, aspect * W};
  for (int a = 0; a < 3; ++a) {
    box.lo[a] = 0.0;
    box.hi[a] = L[a];
  }
  // cell grid for the overlap test
  int nc[3];
  for (int a = 0; a < 3; ++a) nc[a] = std::max(1, int(L[a] / s.d_max));
  std::vector<std::vector<int>> cells(static_cast<size_t>(nc[0]) * nc[1] * nc[2]);
  auto cell = [&](double v, int a) { return std::clamp(int(v / L[a] * nc[a]), 0, nc[a] - 1); };
  DemState st;
  std::vector<double> px, py, pz;
  for (double ri : r) {
    bool placed = false;
    for (int attempt = 0; attempt < 100000 && !placed; ++attempt) {
      const double x = ri + (L[0] - 2 * ri) * U(rng), y = ri + (L[1] - 2 * ri) * U(rng), z = ri + (L[2] - 2 * ri) * U(rng);
      const int cx = cell(x, 0), cy = cell(y, 1), cz = cell(z, 2);
      bool free = true;
      for (int i = std::max(0, cx - 1); i <= std::min(nc[0] - 1, cx + 1) && free; ++i)
        for (int j = std::max(0, cy - 1); j <= std::min(nc[1] - 1, cy + 1) && free; ++j)
          for (int k = std::max(0, cz - 1); k <= std::min(nc[2] - 1, cz + 1) && free; ++k)
            for (int q : cells[(size_t(i) * nc[1] + j) * nc[2] + k]) {
              const double dx = x - px[q], dy = y - py[q], dz = z - pz[q], rr = ri + st.radius[q];
              if (dx * dx + dy * dy + dz * dz < rr * rr) {
                free = false;
                break;
              }
            }
      if (!free) continue;
      cells[(size_t(cx) * nc[1] + cy) * nc[2] + cz].push_back(int(px.size()));
      px.push_back(x);
      py.push_back(y);
      pz.push_back(z);
      AddParticle(model, st, x, y, z, ri);
      placed = true;
    }
    if (!placed)
      throw InputError("dem.insertion_fraction = " + FormatValue(s.insertion_fraction) +
                       ": the element test's box cannot hold its grains at this solid fraction (use <= 0.3)");
  }
  return st;
}

double SolidVolume(const DemState& st) {
  double v = 0.0;
  for (double r : st.radius) v += 4.0 / 3.0 * M_PI * r * r * r;
  return v;
}

}  // namespace

const char* ElementTestName(ElementTest t) { return t == ElementTest::kTriaxial ? "triaxial" : "oedometer"; }

ElementTestSetup MakeElementTestSetup(const Scene& sc, ElementTest test) {
  const DemSceneSpec& d = sc.dem;
  const SoilTestSpec& t = sc.soil_test;
  ElementTestSetup s;
  s.test = test;
  if (t.zone > int(d.zone_scales.size()))
    throw InputError("soil_test.zone = " + std::to_string(t.zone) + ": the scene has " +
                     std::to_string(d.zone_scales.size()) + " PRM zones (dem.zone_scales); use 1 .. " +
                     std::to_string(d.zone_scales.size()));
  s.stiffness_scale_prep = d.stiffness_scale;
  s.stiffness_scale = d.probe_stiffness_scale > 0.0 ? d.probe_stiffness_scale : d.stiffness_scale;
  s.grain_prep = MaterialFromShearModulus(d.grain_shear_modulus * s.stiffness_scale_prep, d.grain_poisson,
                                          sc.soil.particle_density, d.restitution, sc.soil.friction);
  s.grain = MaterialFromShearModulus(d.grain_shear_modulus * s.stiffness_scale, d.grain_poisson,
                                     sc.soil.particle_density, d.restitution, sc.soil.friction);
  s.settle_friction = d.settle_friction;
  const double k = d.size_ratio, d_mean = d.zone_scales[size_t(t.zone - 1)] * sc.soil.d50 * d.particle_scale;
  ZoneDiameters(d_mean, k, &s.d_min, &s.d_max);  // as the bed's zones
  s.n_particles = t.particles;
  s.seed = std::uint32_t(d.seed);
  s.insertion_fraction = d.insertion_fraction;
  s.rotation_free = d.rotation == "free";
  s.time_step_safety = d.time_step_safety;
  s.pressure = t.pressure;
  s.axial_strain = t.axial_strain;
  s.critical_window = t.critical_window;
  s.inertial_number = t.inertial_number;
  s.oedometer_stress = t.oedometer_stress;
  s.probe_strain = t.probe_strain;
  s.max_overlap = t.max_overlap;
  if (test == ElementTest::kOedometer && !(t.oedometer_stress > t.pressure))
    throw InputError("soil_test.oedometer_stress = " + FormatValue(t.oedometer_stress) +
                     " Pa: the oedometer loads from soil_test.pressure = " + FormatValue(t.pressure) +
                     " Pa upwards; use a larger value");
  if (!(t.critical_window < t.axial_strain))
    throw InputError("soil_test.critical_window = " + FormatValue(t.critical_window) +
                     ": must be smaller than soil_test.axial_strain = " + FormatValue(t.axial_strain));
  return s;
}

void AffineModuli(const Material& m, double R, double Z, double phi, double p, double* K, double* G) {
  // equal spheres: R* = R / 2, 1/E* = 2 (1 - nu^2) / E, S_t / S_n = 2 (1 - nu) / (2 - nu)
  const double E_eff = m.youngs_modulus / (2.0 * (1.0 - m.poisson * m.poisson));
  const double f = 4.0 * M_PI * R * R * p / (Z * phi);  // mean normal contact force
  const double R_eff = 0.5 * R;
  const double delta = std::pow(f / (4.0 / 3.0 * E_eff * std::sqrt(R_eff)), 2.0 / 3.0);
  const double S_n = 2.0 * E_eff * std::sqrt(R_eff * delta);
  const double S_t = 2.0 * (1.0 - m.poisson) / (2.0 - m.poisson) * S_n;
  *K = Z * phi * S_n / (6.0 * M_PI * R);
  *G = Z * phi * (2.0 * S_n + 3.0 * S_t) / (20.0 * M_PI * R);
}

namespace {

// The test's sequence over one state: the models of the phases, the box, the bookkeeping.
class ElementRun {
 public:
  ElementRun(const ElementTestSetup& s, const ElementTestControl& c) : s_(s), c_(c) {}

  ElementTestResult Run() {
    auto t0 = std::chrono::steady_clock::now();
    last_progress_ = t0;
    try {
      Sequence();
    } catch (const Stop&) {
    }
    r_.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r_;
  }

 private:
  struct Stop {};
  const ElementTestSetup& s_;
  const ElementTestControl& c_;
  ElementTestResult r_;
  BoxDriver box_;
  DemState st_;
  DemWorkspace ws_;
  DemModel model_;
  std::string phase_;
  std::chrono::steady_clock::time_point last_progress_;

  [[noreturn]] void Fail(RunStatus status, const std::string& msg) {
    r_.status = status;
    r_.message = msg;
    throw Stop{};
  }
  void UseModel(const Material& grain, double friction) {
    model_ = BuildDemModel(BoxSpec(s_, grain, friction, box_));
    box_.dt = model_.dt;
    box_.d = s_.d_mean();
    box_.E_wall = model_.wall.E_eff;
    st_.forces_valid = false;
  }
  double SpeedCap(double rate) const { return rate * 0.5 * std::max({box_.Length(0), box_.Length(1), box_.Length(2)}); }
  // [1/s] the loading's strain rate at mean stress p
  double Rate(double p) const { return s_.inertial_number * std::sqrt(p / s_.grain.density) / s_.d_mean(); }

  // overlap_stop: an overlap beyond the limit returns the summary (kExcessiveOverlap) instead of
  // failing the test
  DemSummary Advance(std::int64_t n, bool overlap_stop = false) {
    DemRunOptions o;
    o.n_steps = n;
    o.threads = c_.threads;
    o.walls = &box_;
    box_.SetTime(st_.time);
    DemSummary sum = DemAdvance(model_, st_, ws_, o);
    r_.steps += sum.steps;
    if (overlap_stop && sum.status == DemStatus::kExcessiveOverlap) return sum;
    if (sum.status != DemStatus::kOk) Fail(RunStatus::DemFailure, phase_ + ": " + sum.message);
    if (c_.stop && c_.stop()) Fail(RunStatus::Interrupted, "stopped by request in " + phase_);
    return sum;
  }
  void Progress(const std::string& text) {
    if (!c_.progress) return;
    auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_progress_).count() < 2.0) return;
    last_progress_ = now;
    c_.progress(phase_ + ": " + text);
  }
  // [-] mean |net force| of the grains / (p d_mean^2): 0 in static equilibrium (rattlers carry no force)
  double UnbalancedForce() const {
    double sum = 0.0;
    for (int i = 0; i < st_.size(); ++i) sum += std::sqrt(st_.fx[i] * st_.fx[i] + st_.fy[i] * st_.fy[i] + st_.fz[i] * st_.fz[i]);
    return sum / st_.size() / (s_.pressure * s_.d_mean() * s_.d_mean());
  }
  // [s] an estimate of a wave's transit across the sample at mean stress p (affine moduli of a
  // packing with Z = 5, solid fraction 0.6: an upper bound of the speed)
  double WaveTime(double p) const {
    double K, G;
    AffineModuli(model_.spec.grain, 0.5 * s_.d_mean(), 5.0, 0.6, p, &K, &G);
    const double c = std::sqrt((K + 4.0 / 3.0 * G) / (0.6 * s_.grain.density));
    return std::max({box_.Length(0), box_.Length(1), box_.Length(2)}) / c;
  }
  // runs until every servoed axis holds its target and the grains are in static equilibrium
  void Equilibrate(const std::string& phase, double u_cap) {
    phase_ = phase;
    box_.u_max = u_cap;
    box_.tau_i = kIntegralTransits * WaveTime(s_.pressure);
    const double V_s = SolidVolume(st_);
    std::int64_t steps = 0;
    while (true) {
      box_.Reset();
      Advance(kCheck);
      steps += kCheck;
      double err = 0.0;
      for (int a = 0; a < 3; ++a)
        if (box_.axis[a].mode == BoxDriver::Mode::kServo)
          err = std::max(err, std::abs(box_.MeanSigma(a) / box_.axis[a].target - 1.0));
      const double ke = UnbalancedForce();
      Progress("stress error " + FormatValue(err) + ", unbalanced force " + FormatValue(ke) + ", porosity " +
               FormatValue(1.0 - V_s / box_.Volume()) + ", " + std::to_string(steps) + " steps");
      if (err < kEquilibriumStress && ke < kEquilibriumForce) return;
      if (steps >= kMaxEquilibriumSteps)
        Fail(RunStatus::NotSettled, phase + " did not reach equilibrium in " + std::to_string(steps) +
                                        " steps (stress error " + FormatValue(err) + ", unbalanced force " + FormatValue(ke) + ")");
    }
  }
  // holds the walls where they are (speed 0) for a time [s], averaging the loads over its second half
  void Hold(double T) {
    for (int a = 0; a < 3; ++a) box_.Speed(a, 0.0);
    const std::int64_t n = std::max<std::int64_t>(2, std::int64_t(std::ceil(T / model_.dt)));
    Advance(n / 2);
    box_.Reset();
    Advance(n - n / 2);
  }
  void RampAll(const double from[3], const double to[3], double T) {
    const double L[3] = {box_.Length(0), box_.Length(1), box_.Length(2)};
    for (int a = 0; a < 3; ++a) box_.Ramp(a, from[a], to[a], st_.time, T, L[a] / (1.0 - from[a]));
    Advance(std::int64_t(std::ceil(T / model_.dt)) + 1);
  }

  SampleMeasurement Measure() const;

  void Sequence() {
    phase_ = "insertion";
    const bool oedometer = s_.test == ElementTest::kOedometer;
    {
      DemModel m0 = BuildDemModel(BoxSpec(s_, s_.grain_prep, s_.settle_friction, box_));
      st_ = InsertBox(m0, s_, oedometer ? kOedometerAspect : kAspect, box_);
    }
    if (oedometer) {
      // one-dimensional compression of the loose cloud with the real friction and stiffness
      UseModel(s_.grain, s_.grain.friction);
      r_.dt = model_.dt;
      for (int a = 0; a < 3; ++a) r_.box0[a] = box_.Length(a);
      Oedometer();
      r_.prepared = Measure();
      return;
    }
    // 2. compression with the settle friction at the bed's stiffness
    UseModel(s_.grain_prep, s_.settle_friction);
    for (int a = 0; a < 3; ++a) box_.Servo(a, s_.pressure);
    const double prep_cap = SpeedCap(kPrepRate * Rate(s_.pressure));
    Equilibrate("compression (settle friction " + FormatValue(s_.settle_friction) + ")", prep_cap);
    // 3. the real friction with unloaded tangential springs, then the probe stages' stiffness
    st_.contacts = ContactList{};
    UseModel(s_.grain_prep, s_.grain.friction);
    Equilibrate("equilibrium (friction " + FormatValue(s_.grain.friction) + ")", prep_cap);
    if (s_.stiffness_scale != s_.stiffness_scale_prep) {
      UseModel(s_.grain, s_.grain.friction);
      Equilibrate("equilibrium (stiffness x " + FormatValue(s_.stiffness_scale) + ")", prep_cap);
    }
    r_.prep_steps = r_.steps;
    r_.dt = model_.dt;
    r_.prepared = Measure();
    SmallStrainProbes();
    for (int a = 0; a < 3; ++a) r_.box0[a] = box_.Length(a);
    Triaxial();
  }

  void SmallStrainProbes() {
    phase_ = "small-strain probes";
    const SampleMeasurement& m = r_.prepared;
    SmallStrain& ss = r_.small;
    ss.amplitude = s_.probe_strain;
    const double phi = 1.0 - m.porosity, R = 0.5 * s_.d_mean();
    AffineModuli(s_.grain, R, std::max(m.coordination_nonrattler, 1.0), phi, r_.prepared.sigma_boundary[2] / 3.0 +
                 (r_.prepared.sigma_boundary[0] + r_.prepared.sigma_boundary[1]) / 3.0, &ss.K_emt, &ss.G_emt);
    const double c = std::sqrt((ss.K_emt + 4.0 / 3.0 * ss.G_emt) / (phi * s_.grain.density));
    const double L = std::max({box_.Length(0), box_.Length(1), box_.Length(2)});
    const double T = kTransits * L / c, hold = 0.5 * T;
    ss.ramp_time = T;
    const double e = s_.probe_strain, zero[3] = {0, 0, 0};
    auto sig = [&](int a) { return box_.MeanSigma(a); };
    auto pm = [&] { return (sig(0) + sig(1) + sig(2)) / 3.0; };
    // pure shear in x-y: eps_x = +e, eps_y = -e
    Hold(hold);
    const double d0 = sig(0) - sig(1);
    const double shear[3] = {e, -e, 0.0};
    RampAll(zero, shear, T);
    Hold(hold);
    const double d1 = sig(0) - sig(1);
    RampAll(shear, zero, T);
    Hold(hold);
    const double d2 = sig(0) - sig(1);
    ss.G_load = (d1 - d0) / (4.0 * e);
    ss.G = (d1 - d2) / (4.0 * e);
    // isotropic: eps = +e on every axis (eps_v = 3 e)
    const double p0 = pm();
    const double iso[3] = {e, e, e};
    RampAll(zero, iso, T);
    Hold(hold);
    const double p1 = pm();
    RampAll(iso, zero, T);
    Hold(hold);
    const double p2 = pm();
    ss.K_load = (p1 - p0) / (3.0 * e);
    ss.K = (p1 - p2) / (3.0 * e);
    ss.poisson = (3.0 * ss.K - 2.0 * ss.G) / (2.0 * (3.0 * ss.K + ss.G));
    ss.young = 9.0 * ss.K * ss.G / (3.0 * ss.K + ss.G);
    if (!(ss.G > 0.0 && ss.K > 0.0 && std::isfinite(ss.poisson)))
      Fail(RunStatus::DemFailure, "small-strain probes gave G = " + FormatValue(ss.G) + " Pa, K = " +
                                      FormatValue(ss.K) + " Pa (not an elastic response; the sample is not at rest?)");
    // back to the confining stress before the loading
    for (int a = 0; a < 3; ++a) box_.Servo(a, s_.pressure);
    Equilibrate("equilibrium after the probes", SpeedCap(Rate(s_.pressure)));
  }

  // one record of the loading from the loads averaged since the last record
  void Record(std::int64_t n_steps, const DemSummary& sum) {
    SampleState x;
    x.time = st_.time;
    for (int a = 0; a < 3; ++a) {
      x.eps[a] = 1.0 - box_.Length(a) / r_.box0[a];
      x.sigma[a] = box_.MeanSigma(a);
    }
    x.eps_v = 1.0 - box_.Volume() / (r_.box0[0] * r_.box0[1] * r_.box0[2]);
    x.porosity = 1.0 - SolidVolume(st_) / box_.Volume();
    x.coordination = 2.0 * double(sum.contacts) / double(st_.size());
    const SampleState prev = r_.series.empty() ? SampleState{} : r_.series.back();
    const double dtime = double(n_steps) * model_.dt;
    const double rate_a = (x.eps[2] - prev.eps[2]) / dtime;
    const double rate_r = 0.5 * ((x.eps[0] - prev.eps[0]) + (x.eps[1] - prev.eps[1])) / dtime;
    x.inertial_number = (std::abs(rate_a) + std::abs(rate_r)) * s_.d_mean() * std::sqrt(s_.grain.density / std::max(x.p(), 1e-300));
    for (double v : {x.sigma[0], x.sigma[1], x.sigma[2], x.porosity, x.inertial_number})
      if (!std::isfinite(v)) Fail(RunStatus::DemFailure, phase_ + ": non-finite stress or strain");
    r_.series.push_back(x);
  }

  void Triaxial() {
    phase_ = "triaxial";
    const double rate = Rate(s_.pressure);
    box_.Servo(0, s_.pressure);
    box_.Servo(1, s_.pressure);
    box_.Speed(2, -0.5 * rate * r_.box0[2]);
    box_.u_max = 3.0 * SpeedCap(rate);
    box_.tau_i = kIntegralTransits * WaveTime(s_.pressure);
    const double duration = s_.axial_strain / rate;
    const std::int64_t total = std::int64_t(std::ceil(duration / model_.dt));
    const std::int64_t every = std::max<std::int64_t>(1, total / 600);
    r_.series.clear();
    Record(1, DemSummary{});
    r_.series.back().inertial_number = 0.0;
    double peak_mismatch = 0.0, best = -1.0;
    auto jammed = [&](double eps) {
      // the column builds up over about 1 % of axial strain: the records of the last 2 % are not the soil's
      r_.triaxial.jammed_at = eps;
      while (r_.series.size() > 1 && r_.series.back().eps[2] > eps - kJamMargin) r_.series.pop_back();
    };
    while (r_.series.back().eps[2] < s_.axial_strain) {
      box_.Reset();
      DemSummary sum = Advance(every, true);
      if (sum.status == DemStatus::kExcessiveOverlap) {
        // a jammed column's grains reach the overlap limit before q/p shows it (at high stress)
        if (r_.series.back().eps[2] < 2.0 * s_.critical_window + kJamMargin)
          Fail(RunStatus::DemFailure, phase_ + ": " + sum.message);
        r_.triaxial.jam_reason = "overlap limit (" + sum.message + ")";
        jammed(r_.series.back().eps[2]);
        break;
      }
      Record(every, sum);
      const SampleState& x = r_.series.back();
      const double q_p = x.q() / x.p();
      if (q_p > best) {  // the internal stress check at the (running) peak, every few records
        best = q_p;
        if (r_.series.size() % 10 == 0) peak_mismatch = Measure().stress_mismatch;
      }
      Progress("eps_a " + FormatValue(x.eps[2]) + ", q/p " + FormatValue(q_p) + ", eps_v " + FormatValue(x.eps_v));
      if (q_p > kJammedStressRatio) {
        r_.triaxial.jam_reason = "q/p above " + FormatValue(kJammedStressRatio);
        jammed(x.eps[2]);
        break;
      }
    }
    if (r_.triaxial.jammed_at > 0.0 && r_.triaxial.jammed_at < 2.0 * s_.critical_window)
      Fail(RunStatus::DemFailure, "triaxial: a column of grains jammed the sample at axial strain " +
                                      FormatValue(r_.triaxial.jammed_at) + ", before a critical state");
    Analyse(peak_mismatch);
  }

  void Analyse(double peak_mismatch) {
    const double jammed = r_.triaxial.jammed_at;
    const std::string reason = r_.triaxial.jam_reason;
    r_.triaxial = AnalyseTriaxial(r_.series, s_.critical_window);
    r_.triaxial.mismatch_peak = peak_mismatch;
    if (jammed > 0.0 && r_.triaxial.jammed_at == 0.0) {  // the run's own stop, when the analysis found none earlier
      r_.triaxial.jammed_at = jammed;
      r_.triaxial.jam_reason = reason;
    }
  }

  // one-dimensional compression from the loose cloud: the lateral walls fixed, the axial walls
  // servoed to soil_test.pressure (to equilibrium), then closing at the loading rate of the
  // current stress, records every 1e-4 of axial strain
  void Oedometer() {
    phase_ = "oedometer";
    box_.Speed(0, 0.0);
    box_.Speed(1, 0.0);
    box_.Servo(2, s_.pressure);
    Equilibrate("one-dimensional compression to " + FormatValue(s_.pressure) + " Pa", SpeedCap(kPrepRate * Rate(s_.pressure)));
    phase_ = "oedometer";
    for (int a = 0; a < 3; ++a) r_.box0[a] = box_.Length(a);
    r_.series.clear();
    Record(1, DemSummary{});
    r_.series.back().inertial_number = 0.0;
    double sigma_v = r_.series.back().sigma[2], eps_a = 0.0;
    while (sigma_v < s_.oedometer_stress) {
      if (eps_a > kOedometerMaxStrain)
        Fail(RunStatus::DemFailure, "oedometer: axial strain above " + FormatValue(kOedometerMaxStrain) +
                                        " before sigma_v = " + FormatValue(s_.oedometer_stress) + " Pa");
      const double rate = Rate(std::max(sigma_v, s_.pressure));
      box_.Speed(2, -0.5 * rate * r_.box0[2]);
      const std::int64_t every = std::max<std::int64_t>(10, std::int64_t(1e-4 / (rate * model_.dt)));
      box_.Reset();
      DemSummary sum = Advance(every);
      Record(every, sum);
      sigma_v = r_.series.back().sigma[2];
      eps_a = r_.series.back().eps[2];
      Progress("sigma_v " + FormatValue(sigma_v) + " Pa, eps_a " + FormatValue(eps_a) + ", K0 " +
               FormatValue(0.5 * (box_.MeanSigma(0) + box_.MeanSigma(1)) / std::max(sigma_v, 1e-300)));
    }
    OedometerResult& o = r_.oedometer;
    double sum = 0, sum2 = 0;
    int m = 0;
    double next = s_.pressure;
    for (const auto& x : r_.series) {
      const double sh = 0.5 * (x.sigma[0] + x.sigma[1]);
      const double k0 = sh / x.sigma[2];
      if (x.sigma[2] >= 2.0 * s_.pressure) {  // the loading's own state, past the compaction's
        sum += k0;
        sum2 += k0 * k0;
        ++m;
      }
      if (x.sigma[2] >= next) {
        o.levels.push_back({x.sigma[2], sh, k0, x.porosity});
        while (next <= x.sigma[2]) next *= std::pow(10.0, 0.25);
      }
    }
    o.K0 = m > 0 ? sum / m : 0.0;
    o.K0_sd = m > 1 ? std::sqrt(std::max(0.0, (sum2 - sum * sum / m) / (m - 1))) : 0.0;
    if (m == 0) Fail(RunStatus::DemFailure, "oedometer: no record above 2 x soil_test.pressure");
  }
};

SampleMeasurement ElementRun::Measure() const {
  SampleMeasurement m;
  const int N = st_.size();
  const ContactList& c = st_.contacts;
  const ContactLaw lg = MakeContactLaw(model_.grain), lw = MakeContactLaw(model_.wall);
  const bool tang = model_.tangential && c.sx.size() == c.j.size();
  std::vector<int> count(size_t(N), 0);
  double s_int[3] = {0, 0, 0}, s_core[3] = {0, 0, 0}, s_bnd[3] = {0, 0, 0};
  const double margin = 2.0 * s_.d_max;
  double lo_c[3], hi_c[3];
  for (int a = 0; a < 3; ++a) {
    lo_c[a] = box_.lo[a] + margin;
    hi_c[a] = box_.hi[a] - margin;
  }
  auto in_core = [&](const double p[3]) {
    for (int a = 0; a < 3; ++a)
      if (p[a] < lo_c[a] || p[a] > hi_c[a]) return false;
    return true;
  };
  std::int64_t n_c = 0;
  double ov_sum = 0.0;
  for (int i = 0; i < N; ++i)
    for (int k = c.offset[i]; k < c.offset[i + 1]; ++k) {
      const int j = c.j[k];
      const double l[3] = {st_.x[j] - st_.x[i], st_.y[j] - st_.y[i], st_.z[j] - st_.z[i]};
      const double dist = std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
      const double ri = st_.radius[i], rj = st_.radius[j], delta = ri + rj - dist;
      if (!(delta > 0.0)) continue;
      const double n[3] = {l[0] / dist, l[1] / dist, l[2] / dist};
      const double xi[3] = {tang ? c.sx[k] : 0.0, tang ? c.sy[k] : 0.0, tang ? c.sz[k] : 0.0};
      ContactForce f = StaticContactForce(lg, ri * rj / (ri + rj), n[0], n[1], n[2], delta, tang ? xi : nullptr);
      const double fj[3] = {-f.fx, -f.fy, -f.fz};  // on j from i
      const double cp[3] = {st_.x[i] + (ri - 0.5 * delta) * n[0], st_.y[i] + (ri - 0.5 * delta) * n[1],
                            st_.z[i] + (ri - 0.5 * delta) * n[2]};
      const bool core = in_core(cp);
      for (int a = 0; a < 3; ++a) {
        s_int[a] += l[a] * fj[a];
        if (core) s_core[a] += l[a] * fj[a];
      }
      ++count[size_t(i)];
      ++count[size_t(j)];
      ++n_c;
      const double ratio = delta / std::min(ri, rj);
      ov_sum += ratio;
      m.max_overlap = std::max(m.max_overlap, ratio);
    }
  std::vector<int> gg = count;
  for (int i = 0; i < N; ++i) {
    const double ri = st_.radius[i];
    for (int w = 0; w < 6; ++w) {
      const int a = w / 2;
      const double pos = w % 2 == 0 ? box_.lo[a] : box_.hi[a];
      const double xa = a == 0 ? st_.x[i] : a == 1 ? st_.y[i] : st_.z[i];
      const double delta = ri - (w % 2 == 0 ? xa - pos : pos - xa);
      if (!(delta > 0.0)) continue;
      const double Fn = HertzElasticForce(HertzStiffness(lw, ri, delta), delta);
      s_int[a] += (ri - 0.5 * delta) * Fn;  // -(x_c - x_i) (x) f on the grain, diagonal
      s_bnd[a] += Fn;
      ++count[size_t(i)];
    }
  }
  const double V = box_.Volume();
  double core_V = 1.0;
  for (int a = 0; a < 3; ++a) core_V *= std::max(hi_c[a] - lo_c[a], 0.0);
  for (int a = 0; a < 3; ++a) {
    m.sigma_internal[a] = s_int[a] / V;
    m.sigma_core[a] = core_V > 0.0 ? s_core[a] / core_V : 0.0;
    m.sigma_boundary[a] = s_bnd[a] / (2.0 * box_.Area(a));
  }
  const double p = (m.sigma_boundary[0] + m.sigma_boundary[1] + m.sigma_boundary[2]) / 3.0;
  for (int a = 0; a < 3; ++a) {
    m.stress_mismatch = std::max(m.stress_mismatch, std::abs(m.sigma_internal[a] - m.sigma_boundary[a]) / p);
    m.core_mismatch = std::max(m.core_mismatch, std::abs(m.sigma_core[a] - m.sigma_boundary[a]) / p);
  }
  const double Vs = SolidVolume(st_);
  m.porosity = 1.0 - Vs / V;
  m.void_ratio = m.porosity / (1.0 - m.porosity);
  m.coordination = 2.0 * double(n_c) / double(N);
  int rattlers = 0;
  std::int64_t z_sum = 0;
  for (int i = 0; i < N; ++i) {
    if (count[size_t(i)] < 2) {
      ++rattlers;
      continue;
    }
    z_sum += gg[size_t(i)];
  }
  m.rattler_fraction = double(rattlers) / double(N);
  m.coordination_nonrattler = N > rattlers ? double(z_sum) / double(N - rattlers) : 0.0;
  m.mean_overlap = n_c > 0 ? ov_sum / double(n_c) : 0.0;
  m.kinetic_ratio = KineticEnergy(st_) / (p * Vs);
  m.unbalanced_force = UnbalancedForce();
  return m;
}

}  // namespace

TriaxialResult AnalyseTriaxial(const std::vector<SampleState>& all, double critical_window) {
  TriaxialResult t;
  if (all.size() < 5) return t;
  auto sin_phi_of = [](const SampleState& x) {
    const double s3 = 0.5 * (x.sigma[0] + x.sigma[1]);
    return (x.sigma[2] - s3) / (x.sigma[2] + s3);
  };
  // running median of sin phi over kSmooth of axial strain (robust to short bursts of load)
  auto running_median = [](const std::vector<SampleState>& S, auto value) {
    const int n = int(S.size());
    std::vector<double> out(static_cast<size_t>(n));
    for (int i = 0, lo = 0, hi = 0; i < n; ++i) {
      while (S[lo].eps[2] < S[i].eps[2] - 0.5 * kSmooth) ++lo;
      if (hi < i) hi = i;
      while (hi + 1 < n && S[hi + 1].eps[2] <= S[i].eps[2] + 0.5 * kSmooth) ++hi;
      std::vector<double> w;
      for (int k = lo; k <= hi; ++k) w.push_back(value(S[k]));
      std::nth_element(w.begin(), w.begin() + w.size() / 2, w.end());
      out[size_t(i)] = w[w.size() / 2];
    }
    return out;
  };
  // a column of grains jamming the sample lifts the stress ratio above its plateau for good: the
  // plateau is the median angle past kPlateauStart, the onset the first strain past it where the
  // smoothed angle exceeds the plateau by kJamRise; the records from kJamMargin before are dropped
  std::vector<SampleState> S = all;
  {
    const std::vector<double> m = running_median(S, sin_phi_of);
    std::vector<double> late;
    for (size_t i = 0; i < S.size(); ++i)
      if (S[i].eps[2] >= kPlateauStart) late.push_back(std::asin(std::clamp(m[i], -1.0, 1.0)));
    if (late.size() >= 5) {
      std::vector<double> sorted = late;
      std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
      const double plateau = sorted[sorted.size() / 2];
      for (size_t i = 0; i < S.size(); ++i)
        if (S[i].eps[2] >= kPlateauStart && std::asin(std::clamp(m[i], -1.0, 1.0)) > plateau + kJamRise) {
          t.jammed_at = S[i].eps[2];
          t.jam_reason = "the stress ratio left its plateau";
          while (S.size() > 5 && S.back().eps[2] > t.jammed_at - kJamMargin) S.pop_back();
          break;
        }
    }
  }
  const int n = int(S.size());
  const std::vector<double> smooth = running_median(S, sin_phi_of);
  double best = -1.0;
  for (int i = 0; i < n; ++i)
    if (smooth[size_t(i)] > best) {
      best = smooth[size_t(i)];
      t.eps_peak = S[i].eps[2];
      t.q_p_peak = 6.0 * best / (3.0 - best);  // q/p of sin phi in triaxial compression
    }
  t.phi_peak = std::asin(std::clamp(best, -1.0, 1.0));
  // least-squares slope of eps_v against eps_a over [a, b]
  auto slope = [&](double a, double b) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int m = 0;
    for (const auto& x : S)
      if (x.eps[2] >= a && x.eps[2] <= b) {
        sx += x.eps[2];
        sy += x.eps_v;
        sxx += x.eps[2] * x.eps[2];
        sxy += x.eps[2] * x.eps_v;
        ++m;
      }
    const double den = m * sxx - sx * sx;
    return m >= 3 && den > 0.0 ? (m * sxy - sx * sy) / den : 0.0;
  };
  const double end = S.back().eps[2], a_cv = end - critical_window;
  // the window's median mobilised angle, and Rowe's (1962) stress-dilatancy estimate of phi_cv from
  // every record of it: sigma_1 / sigma_3 = tan^2(45 deg + phi_cv / 2) (1 - d eps_v / d eps_a)
  std::vector<double> cv, rowe;
  double por = 0.0;
  for (int i = 0; i < n; ++i)
    if (S[i].eps[2] >= a_cv) {
      cv.push_back(std::asin(std::clamp(sin_phi_of(S[i]), -1.0, 1.0)));
      const double c = S[i].eps[2];
      const double d = slope(c - 0.5 * kDilationWindow, c + 0.5 * kDilationWindow);
      const double R = S[i].sigma[2] / (0.5 * (S[i].sigma[0] + S[i].sigma[1]));
      if (1.0 - d > 0.0 && R > 0.0) rowe.push_back(2.0 * std::atan(std::sqrt(R / (1.0 - d))) - 0.5 * M_PI);
      por += S[i].porosity;
    }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t m = v.size();
    return m == 0 ? 0.0 : m % 2 ? v[m / 2] : 0.5 * (v[m / 2 - 1] + v[m / 2]);
  };
  const int m = int(cv.size());
  if (m > 0) {
    t.phi_cv = median(cv);
    double ss = 0.0;
    for (double v : cv) ss += (v - t.phi_cv) * (v - t.phi_cv);
    t.phi_cv_sd = m > 1 ? std::sqrt(ss / (m - 1)) : 0.0;
    t.porosity_cv = por / m;
  }
  t.phi_cv_rowe = median(rowe);
  t.dilatancy_cv = slope(a_cv, end);
  // the largest dilation rate over kDilationWindow windows of axial strain
  double best_psi = -1.0;
  for (int i = 0; i < n; ++i) {
    const double c = S[i].eps[2];
    if (c < 0.5 * kDilationWindow || c > end - 0.5 * kDilationWindow) continue;
    const double d = slope(c - 0.5 * kDilationWindow, c + 0.5 * kDilationWindow);
    const double sp = -d / (2.0 - d);
    if (sp > best_psi) {
      best_psi = sp;
      t.eps_psi_max = c;
    }
  }
  t.psi_max = std::asin(std::clamp(best_psi, -1.0, 1.0));
  double I_sum = 0.0;
  for (int i = 1; i < n; ++i) {
    I_sum += S[i].inertial_number;
    t.inertial_max = std::max(t.inertial_max, S[i].inertial_number);
  }
  t.inertial_mean = n > 1 ? I_sum / (n - 1) : 0.0;
  t.eps_end = end;
  return t;
}

std::vector<SampleState> ReadElementTestCsv(const std::string& text) {
  std::vector<SampleState> out;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> v;
    std::istringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) v.push_back(std::stod(cell));
    if (v.size() < 15) throw InputError("element-test CSV: a row has " + std::to_string(v.size()) + " columns, 15 expected");
    SampleState x;
    x.time = v[0];
    for (int a = 0; a < 3; ++a) {
      x.eps[a] = v[1 + a];
      x.sigma[a] = v[5 + a];
    }
    x.eps_v = v[4];
    x.porosity = v[12];
    x.coordination = v[13];
    x.inertial_number = v[14];
    out.push_back(x);
  }
  return out;
}

ElementTestResult RunElementTest(const ElementTestSetup& setup, const ElementTestControl& control) {
  ElementRun run(setup, control);
  return run.Run();
}

std::string ElementTestCsv(const ElementTestResult& r) {
  std::string out =
      "t_s,eps_x,eps_y,eps_z,eps_v,sigma_x_Pa,sigma_y_Pa,sigma_z_Pa,p_Pa,q_Pa,q_over_p,phi_mob_deg,porosity,"
      "coordination,inertial_number\n";
  for (const SampleState& x : r.series) {
    const double s3 = 0.5 * (x.sigma[0] + x.sigma[1]);
    const double sp = (x.sigma[2] - s3) / (x.sigma[2] + s3);
    const double v[] = {x.time,     x.eps[0],   x.eps[1],   x.eps[2], x.eps_v,         x.sigma[0],
                        x.sigma[1], x.sigma[2], x.p(),      x.q(),    x.q() / x.p(),   std::asin(std::clamp(sp, -1.0, 1.0)) * 180.0 / M_PI,
                        x.porosity, x.coordination, x.inertial_number};
    for (size_t k = 0; k < std::size(v); ++k) out += (k ? "," : "") + FormatValue(v[k]);
    out += "\n";
  }
  return out;
}

nlohmann::json ElementTestJson(const ElementTestSetup& s, const ElementTestResult& r) {
  using nlohmann::json;
  constexpr double deg = 180.0 / M_PI;
  auto triple = [](const double v[3]) { return json::array({v[0], v[1], v[2]}); };
  json j;
  j["engine"] = "dem";
  j["stage"] = ElementTestName(s.test);
  j["status"] = RunStatusName(r.status);
  if (!r.message.empty()) j["message"] = r.message;
  j["material"] = {{"grain_shear_modulus", s.grain.youngs_modulus / (2.0 * (1.0 + s.grain.poisson))},
                   {"grain_poisson", s.grain.poisson},
                   {"particle_density", s.grain.density},
                   {"friction", s.grain.friction},
                   {"settle_friction", s.settle_friction},
                   {"restitution", s.grain.restitution},
                   {"rotation", s.rotation_free ? "free" : "restricted"},
                   {"stiffness_scale", s.stiffness_scale},
                   {"stiffness_scale_preparation", s.stiffness_scale_prep},
                   {"d_min", s.d_min},
                   {"d_max", s.d_max}};
  j["sample"] = {{"particles", s.n_particles}, {"seed", s.seed},     {"pressure", s.pressure},
                 {"box", triple(r.box0)},      {"dt", r.dt},         {"inertial_number_target", s.inertial_number},
                 {"steps", r.steps},           {"preparation_steps", r.prep_steps}, {"wall_time", r.wall_time}};
  const SampleMeasurement& m = r.prepared;
  j[s.test == ElementTest::kTriaxial ? "prepared" : "final_state"] = {{"porosity", m.porosity},
                   {"void_ratio", m.void_ratio},
                   {"coordination", m.coordination},
                   {"coordination_nonrattler", m.coordination_nonrattler},
                   {"rattler_fraction", m.rattler_fraction},
                   {"mean_overlap", m.mean_overlap},
                   {"max_overlap", m.max_overlap},
                   {"sigma_boundary", triple(m.sigma_boundary)},
                   {"sigma_internal", triple(m.sigma_internal)},
                   {"sigma_core", triple(m.sigma_core)},
                   {"stress_mismatch", m.stress_mismatch},
                   {"core_mismatch", m.core_mismatch},
                   {"kinetic_ratio", m.kinetic_ratio},
                   {"unbalanced_force", m.unbalanced_force}};
  // the small-strain probes at the isotropic state stand when the shear after them fails (a jam)
  if (s.test == ElementTest::kTriaxial && r.small.G > 0.0) {
    const SmallStrain& ss = r.small;
    j["small_strain"] = {{"amplitude", ss.amplitude}, {"G0", ss.G},         {"K", ss.K},
                         {"G0_loading", ss.G_load},  {"K_loading", ss.K_load}, {"poisson", ss.poisson},
                         {"young", ss.young},         {"G_affine", ss.G_emt}, {"K_affine", ss.K_emt},
                         {"G0_over_affine", ss.G / ss.G_emt}, {"K_over_affine", ss.K / ss.K_emt},
                         {"ramp_time", ss.ramp_time}};
  }
  if (r.status != RunStatus::Ok) return j;
  if (s.test == ElementTest::kTriaxial) {
    const TriaxialResult& t = r.triaxial;
    j["triaxial"] = {{"phi_peak_deg", t.phi_peak * deg},
                     {"eps_peak", t.eps_peak},
                     {"q_p_peak", t.q_p_peak},
                     {"phi_cv_deg", t.phi_cv * deg},
                     {"phi_cv_sd_deg", t.phi_cv_sd * deg},
                     {"critical_window", s.critical_window},
                     {"axial_strain", s.axial_strain},
                     {"dilatancy_cv", t.dilatancy_cv},
                     {"psi_max_deg", t.psi_max * deg},
                     {"eps_psi_max", t.eps_psi_max},
                     {"porosity_cv", t.porosity_cv},
                     {"inertial_number_mean", t.inertial_mean},
                     {"inertial_number_max", t.inertial_max},
                     {"stress_mismatch_peak", t.mismatch_peak},
                     {"phi_cv_rowe_deg", t.phi_cv_rowe * deg},
                     {"eps_end", t.eps_end},
                     {"jammed_at", t.jammed_at},
                     {"jam_reason", t.jam_reason}};
  } else {
    const OedometerResult& o = r.oedometer;
    json lv = json::array();
    for (const auto& l : o.levels)
      lv.push_back({{"sigma_v", l.sigma_v}, {"sigma_h", l.sigma_h}, {"K0", l.K0}, {"porosity", l.porosity}});
    j["oedometer"] = {{"K0", o.K0}, {"K0_sd", o.K0_sd}, {"final_stress", s.oedometer_stress}, {"levels", lv}};
  }
  return j;
}

}  // namespace burrow::dem
