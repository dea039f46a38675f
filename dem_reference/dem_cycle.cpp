#include "dem_reference/dem_cycle.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "dem_reference/binary_io.h"

namespace burrow::dem {

namespace {
constexpr double kTiny = 1e-12;

ProbeRates Still() { return ProbeRates{}; }
}  // namespace

DemCycleMachine::DemCycleMachine(const DemCycleSetup& setup, double surface, double t0)
    : setup_(setup), probe_(setup.dims, setup.pose0, Still(), t0), surface_(surface), t0_(t0), t_(t0) {
  const CycleSpec& cy = setup_.cycle;
  if (!(setup_.F_S_r_peak > 0.0) || !std::isfinite(setup_.F_S_r_peak))
    throw InputError("DEM cycle: F_S,r,peak = " + FormatValue(setup_.F_S_r_peak) +
                     " N from the constant-velocity expansion: must be > 0 (the shaft touches no grains?)");
  if (!(setup_.shaft_mass > 0.0) || !(setup_.tip_mass > 0.0))
    throw InputError("DEM cycle: anchor wall masses must be > 0 kg (probe.density)");
  if (cy.increments < 1) throw InputError("cycle.increments = " + std::to_string(cy.increments) + ": must be >= 1");
  slot_shaft_ = probe_.Slot(ProbePartKind::Shaft);
  slot_tip_ = probe_.Slot(ProbePartKind::Tip);
  slot_cone_ = probe_.Slot(ProbePartKind::Cone);
  F_S_target_ = ShaftAnchorTarget(cy, setup_.F_S_r_peak);
  probe_.RecordEvery(0);
  // SE begins at the first load evaluation: its increments start from the measured F_S,r
}

double DemCycleMachine::OscillationVelocity(double t_in_stage) const {
  const CycleSpec& cy = setup_.cycle;
  const double period = OscillationPeriod(cy);
  if (period <= 0.0) return 0.0;
  double tau = std::fmod(t_in_stage, period);
  if (tau < cy.oscillation_left) return -cy.oscillation_velocity;                          // to the left
  if (tau < cy.oscillation_left + cy.oscillation_right) return cy.oscillation_velocity;  // to the right
  return -cy.oscillation_velocity;                                                         // back to the middle
}

AnchorServo DemCycleMachine::Servo(bool shaft, double F_app) const {
  AnchorServo s;
  s.on = true;
  s.mass = shaft ? setup_.shaft_mass : setup_.tip_mass;
  s.damping = setup_.servo_damping;
  s.F_app = F_app;
  return s;
}

// SE (shaft) or TAE (tip) in the shared increments from the measured (filtered) force to the target;
// false when the soil already presses with the target force (the stage ends at once)
bool DemCycleMachine::StartIncrements(bool shaft) {
  inc_ = ForceIncrements{shaft ? f_.F_S : f_.F_T, shaft ? F_S_target_ : F_T_target_, setup_.cycle.increments};
  if (inc_.AlreadyReached()) return false;
  increment_ = 1;
  if (shaft) probe_.SetShaftServo(Servo(true, inc_.Applied(1)));
  else probe_.SetTipServo(Servo(false, inc_.Applied(1)));
  settling_.Reset();
  return true;
}

// the next force increment of SE (shaft) or TAE (tip), or the stage's end (C1, C5) after the last
void DemCycleMachine::NextIncrement(bool shaft) {
  if (increment_ >= inc_.count) {
    Close(shaft ? StageEnd::C1 : StageEnd::C5);
    return;
  }
  ++increment_;
  if (shaft) probe_.SetShaftServo(Servo(true, inc_.Applied(increment_)));
  else probe_.SetTipServo(Servo(false, inc_.Applied(increment_)));
  settling_.Reset();
}

void DemCycleMachine::Begin(Stage s) {
  stage_ = s;
  t_stage_ = t_;
  stage_start_ = StageSnapshot{t_ - t0_, probe_.pose().u_S, probe_.pose().u_T, works_.total()};
  const CycleSpec& cy = setup_.cycle;
  ProbeRates r;
  AnchorServo off;
  switch (s) {
    case Stage::SE:
      probe_.SetRates(r);
      if (!StartIncrements(true)) Close(StageEnd::C1);
      break;
    case Stage::TPO: {
      probe_.SetShaftServo(Servo(true, F_S_target_));
      qt_period_ = PeriodMean{};
      qt_period_.period = OscillationPeriod(cy);
      r.v_cone = -cy.tip_velocity;
      r.v_x = OscillationVelocity(0.0);
      probe_.SetRates(r);
      break;
    }
    case Stage::TAE:
      probe_.SetShaftServo(off);  // held: rate 0
      probe_.SetRates(r);
      F_T_target_ = TipAnchorTarget(setup_.Q_S_max_ip, records_.back().Q_T_end, setup_.soil_friction);
      if (!StartIncrements(false)) Close(StageEnd::C5);
      break;
    case Stage::SC: {
      tip_held_at_limit_ = AtExpansionLimit(probe_.pose().u_T / setup_.dims.cone_radius, cy.ER_T_max);
      probe_.SetTipServo(tip_held_at_limit_ ? AnchorServo{} : Servo(false, F_T_target_));
      r.v_S = -cy.contraction_velocity;
      probe_.SetRates(r);
      if (probe_.pose().u_S <= 0.0) Close(StageEnd::C7);
      break;
    }
    case Stage::SR:
      r.v_shaft = -cy.retraction_velocity;
      probe_.SetRates(r);
      break;
    case Stage::TAC:
      probe_.SetTipServo(off);
      r.v_T = -cy.contraction_velocity;
      probe_.SetRates(r);
      if (probe_.pose().u_T <= 0.0) Close(StageEnd::C10);
      break;
  }
}

void DemCycleMachine::Close(StageEnd end) {
  const ProbePose& p = probe_.pose();
  const StageSnapshot now{t_ - t0_, p.u_S, p.u_T, works_.total()};
  records_.push_back(MakeStageRecord(stage_, 1, end, stage_start_, now, StageLoads{f_.F_S, f_.F_T, TipResistance()},
                                     tip_advance(), shaft_advance(), setup_.dims.shaft_radius, setup_.dims.cone_radius));
  if (!IsCriterion(end) || stage_ == Stage::TAC || stage_ == setup_.last_stage) {
    finished_ = true;
    probe_.SetShaftServo(AnchorServo{});
    probe_.SetTipServo(AnchorServo{});
    probe_.SetRates(Still());
    return;
  }
  if (stage_ == Stage::TPO && NoAdvance(tip_advance(), 2.0 * setup_.dims.cone_radius)) {
    Fail(RunStatus::NoAdvance, "the shaft anchor could not push the tip (C3 at the start of TPO)");
    return;
  }
  Begin(Stage(int(stage_) + 1));
}

double DemCycleMachine::TipResistance() const { return qt_period_.period > 0.0 ? qt_period_.Mean() : f_.Q_T; }

void DemCycleMachine::Fail(RunStatus status, const std::string& message) {
  status_ = status;
  message_ = message + " (" + StageName(stage_) + " of the DEM cycle at t = " + FormatValue(t_ - t0_) + " s)";
  finished_ = true;
  probe_.SetShaftServo(AnchorServo{});
  probe_.SetTipServo(AnchorServo{});
  probe_.SetRates(Still());
}

bool DemCycleMachine::Loads(double t, double dt, const std::vector<PartLoad>& loads) {
  probe_.Loads(t, dt, loads);
  t_ = t;
  if (finished_) return false;
  // measured loads: anchors' radial forces; Q_T on everything below the shaft, Q_S on the shaft
  double F_S = loads[size_t(slot_shaft_)].f_radial, F_T = loads[size_t(slot_tip_)].f_radial;
  double Q_T = 0.0, Q_S = 0.0;
  for (size_t p = 0; p < loads.size(); ++p) (int(p) == slot_shaft_ ? Q_S : Q_T) += loads[p].fz;
  const double F_x = loads[size_t(slot_cone_)].fx;
  if (!filter_started_) {
    f_ = Filtered{F_S, F_T, Q_T, Q_S, F_x};
    filter_started_ = true;
    Begin(Stage::SE);
    return !finished_;
  }
  if (dt > 0.0) {
    const double a = setup_.filter_time > 0.0 ? dt / (setup_.filter_time + dt) : 1.0;
    f_.F_S += a * (F_S - f_.F_S);
    f_.F_T += a * (F_T - f_.F_T);
    f_.Q_T += a * (Q_T - f_.Q_T);
    f_.Q_S += a * (Q_S - f_.Q_S);
    f_.F_x += a * (F_x - f_.F_x);
  }
  if (dt <= 0.0) return true;
  ++steps_;

  // works: magnitudes of each motion's power (instantaneous loads), booked as the ROM does
  const ProbePose& p = probe_.pose();
  const CycleSpec& cy = setup_.cycle;
  const double v_S = probe_.v_S(), v_T = probe_.v_T();
  MotionPowers power;
  power.shaft_radial = std::abs(F_S * v_S);
  power.tip_radial = std::abs(F_T * v_T);
  power.push = std::abs(Q_T * cy.tip_velocity);
  power.lateral = std::abs(F_x * OscillationVelocity(t - t_stage_));
  power.retraction = std::abs(Q_S * cy.retraction_velocity);
  AddWorks(works_, WorkRates(stage_, power), dt);
  if (setup_.record_every > 0 && (steps_ - 1) % setup_.record_every == 0) {
    CycleSample s;
    s.t = t - t0_;
    s.stage = stage_;
    s.ER_S = p.u_S / setup_.dims.shaft_radius;
    s.ER_T = p.u_T / setup_.dims.cone_radius;
    s.v_S = v_S;
    s.v_T = v_T;
    s.z_tip = surface_ - p.z_cone_point;
    s.z_shaft = surface_ - p.z_shaft_bottom;
    s.x_TO = p.x_cone;
    s.F_S_r = f_.F_S;
    s.F_Tcyl_r = f_.F_T;
    s.Q_T = f_.Q_T;
    s.Q_S = f_.Q_S;
    s.F_x = f_.F_x;
    s.W_tot = works_.total();
    samples_.push_back(s);
  }

  // the stage's criteria
  const double ER_S = p.u_S / setup_.dims.shaft_radius, ER_T = p.u_T / setup_.dims.cone_radius;
  switch (stage_) {
    case Stage::SE:
      if (ER_S > cy.ER_S_max) Close(StageEnd::C2);
      else if (settling_.Sample(v_S, cy.settle_velocity)) NextIncrement(true);
      break;
    case Stage::TPO: {
      ProbeRates r;
      r.v_cone = -cy.tip_velocity;
      r.v_x = OscillationVelocity(t - t_stage_);
      probe_.SetRates(r);
      // C3 on the filtered Q_T, or with the cone oscillating on its mean when a period completes
      const bool test_C3 = qt_period_.period > 0.0 ? qt_period_.Add(Q_T, dt) : true;
      if (ER_S > cy.ER_S_max) Close(StageEnd::C2);
      else if (tip_advance() >= AdvanceLimit(cy, 2.0 * setup_.dims.cone_radius)) Close(StageEnd::C4);
      else if (test_C3 && ShaftPushMargin(setup_.probe_friction, f_.F_S, TipResistance()) < 0.0) Close(StageEnd::C3);
      break;
    }
    case Stage::TAE:
      if (ER_T > cy.ER_T_max) Close(StageEnd::C6);
      else if (settling_.Sample(v_T, cy.settle_velocity)) NextIncrement(false);
      break;
    case Stage::SC:
    case Stage::SR:
      // the tip anchor holding its target stops at its device limit (C6)
      if (!tip_held_at_limit_ && AtExpansionLimit(ER_T, cy.ER_T_max)) {
        tip_held_at_limit_ = true;
        probe_.SetTipServo(AnchorServo{});
      }
      // (kTiny: the kinematic contraction steps by v dt, round-off leaves a hair above 0)
      if (stage_ == Stage::SC && p.u_S <= kTiny) Close(StageEnd::C7);
      else if (stage_ == Stage::SR && shaft_advance() >= tip_advance()) Close(StageEnd::C8);
      else if (stage_ == Stage::SR && TipHoldMargin(setup_.soil_friction, f_.F_T, f_.Q_S) < 0.0) {
        Close(StageEnd::AnchorSlip);
        status_ = RunStatus::AnchorSlip;
        message_ = "the tip anchor's capacity fell below the shaft resistance (C9) in SR at t = " + FormatValue(t - t0_) + " s";
      }
      break;
    case Stage::TAC:
      if (p.u_T <= kTiny) Close(StageEnd::C10);
      break;
  }
  if (!finished_ && t - t_stage_ > setup_.max_stage_time)
    Fail(RunStatus::Timeout, std::string(StageName(stage_)) + " did not end within " + FormatValue(setup_.max_stage_time) + " s");
  return !finished_;
}

// ---- checkpoint -----------------------------------------------------------------------------------

template <class Io, class Self>
bool DemCycleMachine::Fields(Io& io, Self& m) {
  return io.Field(m.setup_) && io.Object(m.probe_) && io.Field(m.surface_) && io.Field(m.t0_) && io.Field(m.t_) &&
         io.Field(m.stage_) && io.Field(m.t_stage_) && io.Field(m.f_) && io.Field(m.filter_started_) &&
         io.Field(m.slot_shaft_) && io.Field(m.slot_tip_) && io.Field(m.slot_cone_) && io.Field(m.increment_) &&
         io.Field(m.inc_) && io.Field(m.settling_) && io.Field(m.F_S_target_) && io.Field(m.F_T_target_) &&
         io.Field(m.tip_held_at_limit_) && io.Field(m.qt_period_) && io.Field(m.works_) && io.Field(m.stage_start_) &&
         io.Field(m.records_) &&
         io.Field(m.samples_) && io.Field(m.steps_) && io.Field(m.finished_) && io.Field(m.status_) &&
         io.Field(m.message_);
}

void DemCycleMachine::Save(BinaryWriter& w) const { Fields(w, *this); }

bool DemCycleMachine::Restore(BinaryReader& r) {
  if (!Fields(r, *this)) return false;
  auto stage_ok = [](Stage s) { return int(s) >= 0 && int(s) < kStageCount; };
  const int parts = int(probe_.parts().size());
  auto slot_ok = [&](int slot) { return slot >= 0 && slot < parts; };
  return stage_ok(stage_) && stage_ok(setup_.last_stage) && slot_ok(slot_shaft_) && slot_ok(slot_tip_) &&
         slot_ok(slot_cone_) && inc_.count >= 1;
}

// ---- peak test, wished-in-place, removal -------------------------------------------------------

namespace {
// prescribed shaft expansion with the loads recorded
class PeakDriver : public ProbeDriver {
 public:
  PeakDriver(const ProbeDimensions& d, const ProbePose& pose, double velocity, const PeakCriterion& crit,
             double filter_time, double t0, const std::function<bool(double, double)>& poll)
      : probe_(d, pose, Rates(velocity), t0), R_S_(d.shaft_radius), ER_max_(crit.ER_max), tau_(filter_time), curve_(crit),
        poll_(poll) {
    slot_ = probe_.Slot(ProbePartKind::Shaft);
  }
  const std::vector<ProbePart>& PartsAt(double t) override { return probe_.PartsAt(t); }
  bool Loads(double t, double dt, const std::vector<PartLoad>& loads) override {
    probe_.Loads(t, dt, loads);
    double F = loads[size_t(slot_)].f_radial;
    if (!started_ || dt <= 0.0) {
      F_ = F;
      started_ = true;
    }
    else F_ += (tau_ > 0 ? dt / (tau_ + dt) : 1.0) * (F - F_);
    double ER = probe_.pose().u_S / R_S_;
    if (dt > 0.0 && ++steps_ % 20 == 0) {
      out.ER.push_back(ER), out.F_S_r.push_back(F_);
      steady_ = curve_.Add(ER, F_);
      out.F_peak = curve_.peak(), out.ER_at_peak = curve_.ER_at_peak(), out.last_rise = curve_.last_rise();
      if (steady_) return false;
      if (poll_ && steps_ % 2000 == 0 && !poll_(ER, F_)) {
        interrupted_ = true;
        return false;
      }
    }
    return ER < ER_max_;
  }
  bool steady() const { return steady_; }
  bool interrupted() const { return interrupted_; }
  ShaftPeakTest out;

 private:
  static ProbeRates Rates(double v) {
    ProbeRates r;
    r.v_S = v;
    return r;
  }
  ProbeController probe_;
  double R_S_, ER_max_, tau_, F_ = 0.0;
  PeakCurve curve_;
  std::function<bool(double, double)> poll_;
  bool started_ = false, steady_ = false, interrupted_ = false;
  long steps_ = 0;
  int slot_ = -1;
};

// the closed probe, fixed
class FixedProbe : public ProbeDriver {
 public:
  FixedProbe(const ProbeDimensions& d, const ProbePose& pose) : parts_(MakeProbeParts(d, pose, ProbeRates{})) {}
  const std::vector<ProbePart>& PartsAt(double) override { return parts_; }
  bool Loads(double, double, const std::vector<PartLoad>&) override { return true; }

 private:
  std::vector<ProbePart> parts_;
};

double KeRatio(const DemModel& model, const DemState& s) {
  double M = 0.0, d = 0.0;
  for (int i = 0; i < s.size(); ++i) M += s.mass[size_t(i)], d += 2.0 * s.radius[size_t(i)];
  if (s.size() == 0 || M <= 0.0) return 0.0;
  d /= s.size();
  const double* g = model.spec.gravity;
  double gn = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  return ComputeEnergy(model, s).kinetic / (M * gn * d);
}
}  // namespace

bool PeakCurve::Add(double ER, double F) {
  const double before_all = largest();
  if (largest_.empty() || F > before_all) ER_at_largest_ = ER;
  ER_.push_back(ER);
  largest_.push_back(std::max(F, before_all));
  sum_.push_back((sum_.empty() ? 0.0 : sum_.back()) + F);
  // the window (ER - window, ER]: samples window_start_ .. newest; whole once it starts after the
  // first sample (window_start_ never falls back: once whole, every later window is)
  const bool first_whole = window_start_ == 0;
  while (ER_[window_start_] <= ER - crit_.window) ++window_start_;
  if (window_start_ == 0) return false;
  const size_t n = ER_.size(), outside = window_start_ - 1;  // the newest sample at or before ER - window
  const double mean = (sum_[n - 1] - sum_[outside]) / double(n - 1 - outside);
  if (first_whole || mean > peak_mean_) peak_mean_ = mean, ER_at_peak_ = ER - 0.5 * crit_.window;
  if (ER < crit_.window) return false;
  // steadiness: the largest force against the largest up to one window earlier (at `outside`)
  const double before = largest_[outside];
  if (before <= 0.0) return false;
  last_rise_ = largest() / before - 1.0;
  if (last_rise_ >= crit_.rise) rose_ = true;
  return crit_.rise > 0.0 && rose_ && last_rise_ < crit_.rise;
}

double PeakCurve::peak() const {
  if (window_start_ > 0 || sum_.empty()) return peak_mean_;
  return sum_.back() / double(sum_.size());
}
double PeakCurve::ER_at_peak() const {
  if (window_start_ > 0 || ER_.empty()) return ER_at_peak_;
  return 0.5 * (ER_.front() + ER_.back());
}

ShaftPeakTest RunShaftPeakTest(const DemModel& model, DemState& state, DemWorkspace& ws, const ProbeDimensions& d,
                               const ProbePose& pose, double velocity, const PeakCriterion& criterion,
                               double filter_time, int threads, const std::function<bool(double, double)>& poll) {
  PeakDriver drv(d, pose, velocity, criterion, filter_time, state.time, poll);
  DemRunOptions o;
  o.threads = threads;
  o.probe = &drv;
  o.n_steps = std::int64_t(std::ceil(criterion.ER_max * d.shaft_radius / velocity / model.dt)) + 10;
  state.forces_valid = false;
  state.contacts.valid = false;
  DemSummary r = DemAdvance(model, state, ws, o);
  drv.out.steps = r.steps;
  // grains jammed against the chamber wall reach the overlap limit before the force is steady: the
  // test ends there and the peak is the largest force before (reported as "overlap_limit")
  if (r.status == DemStatus::kExcessiveOverlap && drv.out.F_peak > 0.0) drv.out.status = "overlap_limit";
  else if (r.status != DemStatus::kOk && r.status != DemStatus::kStoppedByObserver) drv.out.status = r.BriefReport();
  else if (drv.interrupted()) drv.out.status = "interrupted";
  else if (!drv.steady() && criterion.rise > 0.0) drv.out.status = "not_steady";
  drv.out.ER_end = drv.out.ER.empty() ? 0.0 : drv.out.ER.back();
  return drv.out;
}

std::string OverlapReport(const DemState& s, const std::vector<ProbePart>& parts) {
  std::string out;
  char buf[256];
  // the grain with the largest overlap / radius with any part or grain
  int worst_grain = -1;
  double worst_all = 0.0;
  for (const auto& part : parts) {
    double worst = 0.0, z = 0.0;
    for (int i = 0; i < s.size(); ++i) {
      PartContact pc;
      const size_t k = size_t(i);
      if (SpherePartContact(part, s.x[k], s.y[k], s.z[k], s.radius[k], pc) && pc.delta / s.radius[k] > worst) {
        worst = pc.delta / s.radius[k];
        z = s.z[k];
        if (worst > worst_all) worst_all = worst, worst_grain = i;
      }
    }
    std::snprintf(buf, sizeof buf, "%s%s %.4f at z %.4f m", out.empty() ? "" : "; ", ProbePartName(part.kind), worst, z);
    out += buf;
  }
  double worst = 0.0, z = 0.0;
  const auto& c = s.contacts;
  auto pair_overlap = [&](size_t a, size_t b) {
    const double dx = s.x[a] - s.x[b], dy = s.y[a] - s.y[b], dz = s.z[a] - s.z[b];
    return s.radius[a] + s.radius[b] - std::sqrt(dx * dx + dy * dy + dz * dz);
  };
  const bool list = c.offset.size() == size_t(s.size()) + 1;
  if (list)
    for (int i = 0; i < s.size(); ++i)
      for (int e = c.offset[size_t(i)]; e < c.offset[size_t(i) + 1]; ++e) {
        const size_t a = size_t(i), b = size_t(c.j[size_t(e)]);
        const double ratio = pair_overlap(a, b) / std::min(s.radius[a], s.radius[b]);
        if (ratio > worst) worst = ratio, z = 0.5 * (s.z[a] + s.z[b]);
        if (ratio > worst_all) worst_all = ratio, worst_grain = s.radius[a] <= s.radius[b] ? i : int(b);
      }
  std::snprintf(buf, sizeof buf, "; grain-grain %.4f at z %.4f m", worst, z);
  out += buf;
  if (worst_grain < 0 || parts.empty()) return out;

  // the worst grain and everything touching it, in the cone's frame (rho from the cone's axis,
  // z above the cone's base)
  const size_t g = size_t(worst_grain);
  const ProbePart* cone = &parts.back();
  for (const auto& part : parts)
    if (part.kind == ProbePartKind::Cone) cone = &part;
  const double dx = s.x[g] - cone->axis_x, dy = s.y[g] - cone->axis_y;
  std::snprintf(buf, sizeof buf,
                ". Worst grain id %d (r %.2f mm): rho %.2f mm from the cone's axis (x %+.2f, y %+.2f), z %+.2f mm "
                "above the cone's base, v (%+.3f, %+.3f, %+.3f) m/s; touching:",
                s.id[g], 1e3 * s.radius[g], 1e3 * std::hypot(dx, dy), 1e3 * dx, 1e3 * dy,
                1e3 * (s.z[g] - cone->z_max), s.vx[g], s.vy[g], s.vz[g]);
  out += buf;
  for (const auto& part : parts) {
    PartContact pc;
    if (!SpherePartContact(part, s.x[g], s.y[g], s.z[g], s.radius[g], pc)) continue;
    std::snprintf(buf, sizeof buf, " %s %.4f (normal %+.2f %+.2f %+.2f, surface v %+.3f %+.3f %+.3f m/s);",
                  ProbePartName(part.kind), pc.delta / s.radius[g], pc.nx, pc.ny, pc.nz, pc.vx, pc.vy, pc.vz);
    out += buf;
  }
  int grains = 0;
  double deepest = 0.0;
  for (int j = 0; j < s.size(); ++j) {
    if (size_t(j) == g) continue;
    const double d = pair_overlap(g, size_t(j));
    if (d <= 0.0) continue;
    ++grains;
    deepest = std::max(deepest, d / std::min(s.radius[g], s.radius[size_t(j)]));
  }
  std::snprintf(buf, sizeof buf, " %d grains (deepest %.4f)", grains, deepest);
  return out + buf;
}

void RemoveParticles(DemState& s, const std::vector<char>& remove) {
  BURROW_ASSERT(remove.size() == size_t(s.size()), "RemoveParticles: flag count != particle count");
  size_t k = 0;
  const bool rot = !s.wx.empty();
  for (size_t i = 0; i < remove.size(); ++i) {
    if (remove[i]) continue;
    s.x[k] = s.x[i];
    s.y[k] = s.y[i];
    s.z[k] = s.z[i];
    s.vx[k] = s.vx[i];
    s.vy[k] = s.vy[i];
    s.vz[k] = s.vz[i];
    s.fx[k] = s.fx[i];
    s.fy[k] = s.fy[i];
    s.fz[k] = s.fz[i];
    s.radius[k] = s.radius[i];
    s.mass[k] = s.mass[i];
    s.id[k] = s.id[i];
    if (rot) {
      s.wx[k] = s.wx[i];
      s.wy[k] = s.wy[i];
      s.wz[k] = s.wz[i];
      s.tx[k] = s.tx[i];
      s.ty[k] = s.ty[i];
      s.tz[k] = s.tz[i];
    }
    ++k;
  }
  for (auto* v : {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.fx, &s.fy, &s.fz, &s.radius, &s.mass}) v->resize(k);
  s.id.resize(k);
  if (rot)
    for (auto* v : {&s.wx, &s.wy, &s.wz, &s.tx, &s.ty, &s.tz}) v->resize(k);
  s.contacts = ContactList{};
  s.forces_valid = false;
}

WishedInPlace InstallProbeInPlace(const DemModel& model, DemState& state, DemWorkspace& ws, const ProbeDimensions& d,
                                  const ProbePose& pose, double ke_ratio_stop, std::int64_t max_steps, int threads) {
  WishedInPlace out;
  std::vector<ProbePart> parts = MakeProbeParts(d, pose, ProbeRates{});
  std::vector<char> remove(size_t(state.size()), 0);
  for (int i = 0; i < state.size(); ++i) {
    PartContact pc;
    for (const auto& part : parts)
      if (SpherePartContact(part, state.x[size_t(i)], state.y[size_t(i)], state.z[size_t(i)], state.radius[size_t(i)], pc)) {
        remove[size_t(i)] = 1;
        break;
      }
  }
  for (char r : remove) out.removed += r;
  RemoveParticles(state, remove);
  FixedProbe probe(d, pose);
  DemRunOptions o;
  o.threads = threads;
  o.probe = &probe;
  o.n_steps = 2000;
  while (out.steps < max_steps) {
    DemSummary r = DemAdvance(model, state, ws, o);
    out.steps += r.steps;
    if (r.status != DemStatus::kOk) {
      out.status = r.BriefReport();
      break;
    }
    out.ke_ratio = KeRatio(model, state);
    if (out.steps >= 4000 && out.ke_ratio < ke_ratio_stop) {
      out.settled = true;
      break;
    }
  }
  return out;
}

}  // namespace burrow::dem
