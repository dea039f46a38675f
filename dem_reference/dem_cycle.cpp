#include "dem_reference/dem_cycle.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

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
  F_S_target_ = cy.target_fraction * setup_.F_S_r_peak;
  probe_.RecordEvery(0);
  // SE begins at the first load evaluation: its increments start from the measured F_S,r
}

double DemCycleMachine::OscillationVelocity(double t_in_stage) const {
  const CycleSpec& cy = setup_.cycle;
  const double period = cy.oscillation_left + cy.oscillation_right + cy.oscillation_back;
  if (cy.oscillation_velocity <= 0.0 || period <= 0.0) return 0.0;
  double tau = std::fmod(t_in_stage, period);
  if (tau < cy.oscillation_left) return -cy.oscillation_velocity;                          // to the left
  if (tau < cy.oscillation_left + cy.oscillation_right) return cy.oscillation_velocity;  // to the right
  return -cy.oscillation_velocity;                                                         // back to the middle
}

AnchorServo DemCycleMachine::Servo(bool shaft, double F_app) const {
  AnchorServo s;
  s.on = true, s.mass = shaft ? setup_.shaft_mass : setup_.tip_mass, s.damping = setup_.servo_damping;
  s.F_app = F_app;
  return s;
}

void DemCycleMachine::StartIncrements(bool shaft) {
  const int n = setup_.cycle.increments;
  const double F0 = shaft ? f_.F_S : f_.F_T;
  F_inc_ = ((shaft ? F_S_target_ : F_T_target_) - F0) / n;
  if (shaft) probe_.SetShaftServo(Servo(true, F0 + F_inc_));
  else probe_.SetTipServo(Servo(false, F0 + F_inc_));
  increment_ = 1;
  v_peak_ = 0.0;
  steps_in_increment_ = 0;
}

// the next force increment of SE (shaft) or TAE (tip), or the stage's end (C1, C5) after the last;
// the applied force steps by one increment from the start value, not from the measurement
void DemCycleMachine::NextIncrement(bool shaft) {
  const int n = setup_.cycle.increments;
  if (increment_ >= n) {
    Close(shaft ? "C1" : "C5");
    return;
  }
  ++increment_;
  const double F_app = (shaft ? F_S_target_ : F_T_target_) - (n - increment_) * F_inc_;
  if (shaft) probe_.SetShaftServo(Servo(true, F_app));
  else probe_.SetTipServo(Servo(false, F_app));
  v_peak_ = 0.0, steps_in_increment_ = 0;
}

// an increment has settled when the wall's velocity, having risen, falls below settle_velocity
bool DemCycleMachine::IncrementSettled(double v) {
  ++steps_in_increment_;
  v_peak_ = std::max(v_peak_, v);
  const double v_settle = setup_.cycle.settle_velocity;
  if (steps_in_increment_ < 3) return false;
  return v < v_settle && v < v_peak_ && (v_peak_ >= v_settle || v < 0.5 * v_peak_);
}

void DemCycleMachine::Begin(Stage s) {
  stage_ = s;
  t_stage_ = t_;
  u_S_start_ = probe_.pose().u_S;
  u_T_start_ = probe_.pose().u_T;
  work_at_stage_start_ = works_.total();
  const CycleSpec& cy = setup_.cycle;
  ProbeRates r;
  AnchorServo off;
  switch (s) {
    case Stage::SE:
      probe_.SetRates(r);
      if (F_S_target_ <= f_.F_S) {
        Close("C1");
        return;
      }
      StartIncrements(true);
      break;
    case Stage::TPO: {
      probe_.SetShaftServo(Servo(true, F_S_target_));
      r.v_cone = -cy.tip_velocity;
      r.v_x = OscillationVelocity(0.0);
      probe_.SetRates(r);
      break;
    }
    case Stage::TAE:
      probe_.SetShaftServo(off);  // held: rate 0
      probe_.SetRates(r);
      F_T_target_ = (setup_.Q_S_max_ip + records_.back().Q_T_end) / setup_.soil_friction;
      if (F_T_target_ <= f_.F_T) {
        Close("C5");
        return;
      }
      StartIncrements(false);
      break;
    case Stage::SC: {
      tip_held_at_limit_ = probe_.pose().u_T / setup_.dims.cone_radius >= cy.ER_T_max * (1.0 - 1e-9);
      probe_.SetTipServo(tip_held_at_limit_ ? AnchorServo{} : Servo(false, F_T_target_));
      r.v_S = -cy.contraction_velocity;
      probe_.SetRates(r);
      if (probe_.pose().u_S <= 0.0) Close("C7");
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
      if (probe_.pose().u_T <= 0.0) Close("C10");
      break;
  }
}

void DemCycleMachine::Close(const std::string& end) {
  const ProbePose& p = probe_.pose();
  StageRecord r;
  r.stage = stage_, r.cycle = 1, r.end = end;
  r.t_start = t_stage_ - t0_, r.t_end = t_ - t0_;
  r.ER_S_end = p.u_S / setup_.dims.shaft_radius, r.ER_T_end = p.u_T / setup_.dims.cone_radius;
  r.tip_advance = tip_advance(), r.shaft_advance = shaft_advance();
  r.F_S_r_end = f_.F_S, r.F_Tcyl_r_end = f_.F_T;
  r.Q_T_end = stage_ == Stage::TPO ? f_.Q_T : 0.0;
  const double dt = t_ - t_stage_;
  r.v_S_r_mean = dt > 0 ? std::abs(p.u_S - u_S_start_) / dt : 0.0;
  r.v_T_r_mean = dt > 0 ? std::abs(p.u_T - u_T_start_) / dt : 0.0;
  r.work = works_.total() - work_at_stage_start_;
  records_.push_back(r);
  const bool failure = end.rfind("C", 0) != 0;
  if (failure || stage_ == Stage::TAC || stage_ == setup_.last_stage) {
    finished_ = true;
    probe_.SetShaftServo(AnchorServo{});
    probe_.SetTipServo(AnchorServo{});
    probe_.SetRates(Still());
    return;
  }
  if (stage_ == Stage::TPO && tip_advance() < 1e-3 * 2.0 * setup_.dims.cone_radius) {
    Fail("no_advance", "the shaft anchor could not push the tip (C3 at the start of TPO)");
    return;
  }
  Begin(Stage(int(stage_) + 1));
}

void DemCycleMachine::Fail(const std::string& status, const std::string& message) {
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
    f_.F_S += a * (F_S - f_.F_S), f_.F_T += a * (F_T - f_.F_T);
    f_.Q_T += a * (Q_T - f_.Q_T), f_.Q_S += a * (Q_S - f_.Q_S), f_.F_x += a * (F_x - f_.F_x);
  }
  if (dt <= 0.0) return true;
  ++steps_;

  // works: magnitudes of each motion's power (instantaneous loads), booked as the ROM does
  const ProbePose& p = probe_.pose();
  const CycleSpec& cy = setup_.cycle;
  const double v_S = probe_.v_S(), v_T = probe_.v_T();
  const double P_S = std::abs(F_S * v_S) * dt, P_T = std::abs(F_T * v_T) * dt;
  switch (stage_) {
    case Stage::SE: works_.W_SE += P_S; break;
    case Stage::TPO:
      works_.W_SE += P_S;
      works_.W_TP += std::abs(Q_T * cy.tip_velocity) * dt;
      works_.W_TO += std::abs(F_x * OscillationVelocity(t - t_stage_)) * dt;
      break;
    case Stage::TAE: works_.W_TAE += P_T; break;
    case Stage::SC: works_.W_SC += P_S, works_.W_TAE += P_T; break;
    case Stage::SR: works_.W_SR += std::abs(Q_S * cy.retraction_velocity) * dt, works_.W_TAE += P_T; break;
    case Stage::TAC: works_.W_TAC += P_T; break;
  }
  if (setup_.record_every > 0 && (steps_ - 1) % setup_.record_every == 0) {
    DemCycleSample s;
    s.t = t - t0_, s.stage = stage_;
    s.ER_S = p.u_S / setup_.dims.shaft_radius, s.ER_T = p.u_T / setup_.dims.cone_radius;
    s.v_S = v_S, s.v_T = v_T;
    s.z_tip = surface_ - p.z_cone_point, s.z_shaft = surface_ - p.z_shaft_bottom, s.x_cone = p.x_cone;
    s.F_S_r = f_.F_S, s.F_Tcyl_r = f_.F_T, s.Q_T = f_.Q_T, s.Q_S = f_.Q_S, s.F_x = f_.F_x;
    s.W_tot = works_.total();
    samples_.push_back(s);
  }

  // the stage's criteria
  const double ER_S = p.u_S / setup_.dims.shaft_radius, ER_T = p.u_T / setup_.dims.cone_radius;
  switch (stage_) {
    case Stage::SE:
      if (ER_S > cy.ER_S_max) Close("C2");
      else if (IncrementSettled(v_S)) NextIncrement(true);
      break;
    case Stage::TPO: {
      ProbeRates r;
      r.v_cone = -cy.tip_velocity;
      r.v_x = OscillationVelocity(t - t_stage_);
      probe_.SetRates(r);
      if (ER_S > cy.ER_S_max) Close("C2");
      else if (tip_advance() >= cy.advance_max * 2.0 * setup_.dims.cone_radius) Close("C4");
      else if (setup_.probe_friction * f_.F_S < f_.Q_T) Close("C3");
      break;
    }
    case Stage::TAE:
      if (ER_T > cy.ER_T_max) Close("C6");
      else if (IncrementSettled(v_T)) NextIncrement(false);
      break;
    case Stage::SC:
    case Stage::SR:
      // the tip anchor holding its target stops at its device limit (C6)
      if (!tip_held_at_limit_ && ER_T >= cy.ER_T_max) {
        tip_held_at_limit_ = true;
        probe_.SetTipServo(AnchorServo{});
      }
      if (stage_ == Stage::SC && p.u_S <= kTiny) Close("C7");
      else if (stage_ == Stage::SR && shaft_advance() >= tip_advance()) Close("C8");
      else if (stage_ == Stage::SR && setup_.soil_friction * f_.F_T < f_.Q_S) {
        Close("anchor_slip");
        status_ = "anchor_slip";
        message_ = "the tip anchor's capacity fell below the shaft resistance (C9) in SR at t = " + FormatValue(t - t0_) + " s";
      }
      break;
    case Stage::TAC:
      if (p.u_T <= kTiny) Close("C10");
      break;
  }
  if (!finished_ && t - t_stage_ > setup_.max_stage_time)
    Fail("timeout", std::string(StageName(stage_)) + " did not end within " + FormatValue(setup_.max_stage_time) + " s");
  return !finished_;
}

// ---- peak test, wished-in-place, removal -------------------------------------------------------

namespace {
// prescribed shaft expansion with the loads recorded
class PeakDriver : public ProbeDriver {
 public:
  PeakDriver(const ProbeDimensions& d, const ProbePose& pose, double velocity, double ER_end, double filter_time, double t0)
      : probe_(d, pose, Rates(velocity), t0), R_S_(d.shaft_radius), ER_end_(ER_end), tau_(filter_time) {
    slot_ = probe_.Slot(ProbePartKind::Shaft);
  }
  const std::vector<ProbePart>& PartsAt(double t) override { return probe_.PartsAt(t); }
  bool Loads(double t, double dt, const std::vector<PartLoad>& loads) override {
    probe_.Loads(t, dt, loads);
    double F = loads[size_t(slot_)].f_radial;
    if (!started_ || dt <= 0.0) F_ = F, started_ = true;
    else F_ += (tau_ > 0 ? dt / (tau_ + dt) : 1.0) * (F - F_);
    double ER = probe_.pose().u_S / R_S_;
    if (dt > 0.0) {
      if (F_ > out.F_peak) out.F_peak = F_, out.ER_at_peak = ER;
      if (++steps_ % 20 == 0) out.ER.push_back(ER), out.F_S_r.push_back(F_);
    }
    return ER < ER_end_;
  }
  ShaftPeakTest out;

 private:
  static ProbeRates Rates(double v) {
    ProbeRates r;
    r.v_S = v;
    return r;
  }
  ProbeController probe_;
  double R_S_, ER_end_, tau_, F_ = 0.0;
  bool started_ = false;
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

ShaftPeakTest RunShaftPeakTest(const DemModel& model, DemState& state, DemWorkspace& ws, const ProbeDimensions& d,
                               const ProbePose& pose, double velocity, double ER_end, double filter_time, int threads) {
  PeakDriver drv(d, pose, velocity, ER_end, filter_time, state.time);
  DemRunOptions o;
  o.threads = threads;
  o.probe = &drv;
  o.n_steps = std::int64_t(std::ceil(ER_end * d.shaft_radius / velocity / model.dt)) + 10;
  state.forces_valid = false, state.contacts.valid = false;
  DemSummary r = DemAdvance(model, state, ws, o);
  drv.out.steps = r.steps;
  // grains jammed against the chamber wall reach the overlap limit before the force is steady: the
  // test ends there and the peak is the largest force before (reported as "overlap_limit")
  if (r.status == DemStatus::kExcessiveOverlap && drv.out.F_peak > 0.0) drv.out.status = "overlap_limit";
  else if (r.status != DemStatus::kOk && r.status != DemStatus::kStoppedByObserver) drv.out.status = r.BriefReport();
  drv.out.ER_end = drv.out.ER.empty() ? 0.0 : drv.out.ER.back();
  return drv.out;
}

std::string OverlapReport(const DemState& s, const std::vector<ProbePart>& parts) {
  std::string out;
  char buf[160];
  for (const auto& part : parts) {
    double worst = 0.0, z = 0.0;
    for (int i = 0; i < s.size(); ++i) {
      PartContact pc;
      const size_t k = size_t(i);
      if (SpherePartContact(part, s.x[k], s.y[k], s.z[k], s.radius[k], pc) && pc.delta / s.radius[k] > worst)
        worst = pc.delta / s.radius[k], z = s.z[k];
    }
    std::snprintf(buf, sizeof buf, "%s%s %.4f at z %.4f m", out.empty() ? "" : "; ", ProbePartName(part.kind), worst, z);
    out += buf;
  }
  double worst = 0.0, z = 0.0;
  const auto& c = s.contacts;
  if (c.offset.size() == size_t(s.size()) + 1)
    for (int i = 0; i < s.size(); ++i)
      for (int e = c.offset[size_t(i)]; e < c.offset[size_t(i) + 1]; ++e) {
        const size_t a = size_t(i), b = size_t(c.j[size_t(e)]);
        const double dx = s.x[a] - s.x[b], dy = s.y[a] - s.y[b], dz = s.z[a] - s.z[b];
        const double delta = s.radius[a] + s.radius[b] - std::sqrt(dx * dx + dy * dy + dz * dz);
        const double ratio = delta / std::min(s.radius[a], s.radius[b]);
        if (ratio > worst) worst = ratio, z = 0.5 * (s.z[a] + s.z[b]);
      }
  std::snprintf(buf, sizeof buf, "; grain-grain %.4f at z %.4f m", worst, z);
  return out + buf;
}

void RemoveParticles(DemState& s, const std::vector<char>& remove) {
  BURROW_ASSERT(remove.size() == size_t(s.size()), "RemoveParticles: flag count != particle count");
  size_t k = 0;
  const bool rot = !s.wx.empty();
  for (size_t i = 0; i < remove.size(); ++i) {
    if (remove[i]) continue;
    s.x[k] = s.x[i], s.y[k] = s.y[i], s.z[k] = s.z[i];
    s.vx[k] = s.vx[i], s.vy[k] = s.vy[i], s.vz[k] = s.vz[i];
    s.fx[k] = s.fx[i], s.fy[k] = s.fy[i], s.fz[k] = s.fz[i];
    s.radius[k] = s.radius[i], s.mass[k] = s.mass[i], s.id[k] = s.id[i];
    if (rot) {
      s.wx[k] = s.wx[i], s.wy[k] = s.wy[i], s.wz[k] = s.wz[i];
      s.tx[k] = s.tx[i], s.ty[k] = s.ty[i], s.tz[k] = s.tz[i];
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
