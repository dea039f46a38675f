// The burrowing cycle in the DEM: the stage machine of the study's six stages (Wang et
// al. 2024, sec. 3; src/common/cycle.h) on the loads the grains put on the probe's parts, as a
// ProbeDriver of the step loop. It runs the same cycle definition as the ROM (the scene's cycle.*
// keys) and produces the same stage table and works (RunSummary).
//
//   SE   shaft anchor under force control (ProbeController's servo: m du'/dt = F_app - F_S,r - c u'),
//        F_app raised in cycle.increments steps from the measured F_S,r at the start to
//        F_S,r,target = cycle.target_fraction x F_S,r,peak; an increment ends when the wall's
//        velocity falls below cycle.settle_velocity after its peak. Ends: C1 (last increment
//        settled), C2 (ER_S > ER_S_max).
//   TPO  tip, neck and cone pushed down at cycle.tip_velocity, the cone point oscillating laterally
//        (cycle.oscillation_*), the shaft's servo holding F_S,r,target. Ends: C2, C3 (mu_p F_S,r <
//        Q_T; with the oscillation, Q_T's mean over each completed period, tested as it completes:
//        PeriodMean), C4 (tip advance >= cycle.advance_max cone diameters).
//   TAE  shaft held; tip anchor under force control in increments to
//        F_Tcyl,r,target = (Q_S,max of the IP + Q_T at the end of TPO) / soil.friction. Ends: C5, C6.
//   SC   shaft contracts at cycle.contraction_velocity to its original radius (C7); the tip anchor's
//        servo holds its target (held at its device limit once ER_T reaches ER_T_max).
//   SR   shaft pulled down at cycle.retraction_velocity until it has advanced as far as the tip (C8);
//        C9 (soil.friction F_Tcyl,r < Q_S) is a failure, "anchor_slip".
//   TAC  tip anchor contracts at cycle.contraction_velocity to its original radius (C10).
// Criteria on forces use the loads low-pass filtered over `filter_time` (grain-scale noise; the
// stage table reports the filtered values; TPO's Q_T at its end is the one C3 tests). Works as the
// ROM books them (eqs. 1-6, magnitudes of the power of each motion): W_SE = int |F_S,r v_S| in SE and TPO, W_TP = int |Q_T v_p|,
// W_TO = int |F_x v_x| in TPO, W_TAE = int |F_Tcyl,r v_T| in TAE, SC, SR, W_SC = int |F_S,r v_S| in SC,
// W_SR = int |Q_S v_r|, W_TAC = int |F_Tcyl,r v_T| in TAC.
#pragma once

#include <string>
#include <vector>

#include "common/cycle.h"
#include "common/cycle_rules.h"
#include "common/scene.h"
#include "dem_reference/probe_run.h"

namespace burrow::dem {

/// Everything the machine needs besides the cycle definition. SI units.
struct DemCycleSetup {
  ProbeDimensions dims;
  ProbePose pose0;              ///< installed, closed probe at the cycle's start
  CycleSpec cycle;              ///< the scene's cycle.* (the shared cycle definition)
  double probe_friction = 0.0;  ///< [-] mu_p (C3)
  double soil_friction = 0.0;   ///< [-] mu (TAE target, C9)
  double shaft_mass = 0.0;      ///< [kg] mass of the shaft anchor's wall (servo)
  double tip_mass = 0.0;        ///< [kg] mass of the tip anchor's wall (servo)
  double servo_damping = 0.0;   ///< [N s/m] actuator damping of both servos
  double filter_time = 0.0;     ///< [s] time constant of the load filter for the criteria (0: none)
  double F_S_r_peak = 0.0;      ///< [N] from the constant-velocity expansion (MeasureShaftPeak)
  double Q_S_max_ip = 0.0;      ///< [N] largest shaft resistance of the IP (TAE target)
  double max_stage_time = 0.0;  ///< [s] a stage that has not ended by then stops the run ("timeout")
  int record_every = 0;         ///< [steps] time-series spacing (0: none)
  Stage last_stage = Stage::TAC;  ///< the machine stops after this stage (burrow dem --stage se: SE)
};


/// The cycle's stage machine as a ProbeDriver: DemAdvance until it returns kStoppedByObserver (then
/// finished() says whether the cycle ended or failed). One cycle per machine.
class DemCycleMachine : public ProbeDriver {
 public:
  /// `surface` [m]: the bed's surface height (depths are reported below it); t0 [s]: state time.
  DemCycleMachine(const DemCycleSetup& setup, double surface, double t0);

  const std::vector<ProbePart>& PartsAt(double t) override { return probe_.PartsAt(t); }
  bool Loads(double t, double dt, const std::vector<PartLoad>& loads) override;

  bool finished() const { return finished_; }
  /// Ok, or why the cycle stopped (AnchorSlip, NoAdvance, Timeout)
  RunStatus status() const { return status_; }
  const std::string& message() const { return message_; }
  Stage stage() const { return stage_; }
  int increment() const { return increment_; }
  const std::vector<StageRecord>& stages() const { return records_; }
  const Works& works() const { return works_; }
  double F_S_r_target() const { return F_S_target_; }
  double F_Tcyl_r_target() const { return F_T_target_; }
  const std::vector<CycleSample>& samples() const { return samples_; }
  const ProbeController& probe() const { return probe_; }
  /// tip advance [m] since the cycle started
  double tip_advance() const { return setup_.pose0.z_cone_point - probe_.pose().z_cone_point; }
  double shaft_advance() const { return setup_.pose0.z_shaft_bottom - probe_.pose().z_shaft_bottom; }

  /// The complete machine (its set-up, the ProbeController and every other member, listed once in
  /// Fields, dem_cycle.cpp: a new member goes there too), for the cycle's checkpoint (dem_run.h):
  /// a machine restored between two DemAdvance calls goes on as the saved one would have. Restore
  /// returns false when the bytes are truncated or inconsistent (the machine is then unusable).
  void Save(BinaryWriter& w) const;
  bool Restore(BinaryReader& r);

 private:
  template <class Io, class Self>
  static bool Fields(Io& io, Self& self);
  struct Filtered {
    double F_S = 0, F_T = 0, Q_T = 0, Q_S = 0, F_x = 0;
  };
  void Begin(Stage s);
  void Close(StageEnd end);
  void Fail(RunStatus status, const std::string& message);
  AnchorServo Servo(bool shaft, double F_app) const;  ///< force control of the shaft or tip anchor
  bool StartIncrements(bool shaft);
  void NextIncrement(bool shaft);
  double OscillationVelocity(double t_in_stage) const;
  /// [N] the Q_T that C3 and the tip target use: the filtered one, or its mean over the last
  /// completed oscillation period (PeriodMean)
  double TipResistance() const;

  DemCycleSetup setup_;
  ProbeController probe_;
  double surface_ = 0.0, t0_ = 0.0, t_ = 0.0;
  Stage stage_ = Stage::SE;
  double t_stage_ = 0.0;
  Filtered f_;
  bool filter_started_ = false;
  int slot_shaft_ = -1, slot_tip_ = -1, slot_cone_ = -1;
  // increments
  int increment_ = 0;
  ForceIncrements inc_;
  IncrementSettling settling_;
  double F_S_target_ = 0.0, F_T_target_ = 0.0;
  bool tip_held_at_limit_ = false;
  PeriodMean qt_period_;  ///< Q_T over the oscillation's periods in TPO (period 0: no oscillation)
  // stage bookkeeping
  Works works_;
  StageSnapshot stage_start_;
  std::vector<StageRecord> records_;
  std::vector<CycleSample> samples_;
  long steps_ = 0;
  bool finished_ = false;
  RunStatus status_ = RunStatus::Ok;
  std::string message_;
};

/// The constant-velocity shaft expansion that gives F_S,r,peak (sec. 3, Step I; Fig. 7's dashed
/// lines): the shaft expands at `velocity` [m/s] until its force is steady ("the value is constant for
/// further expansion") or to ER_max; the curve holds the filtered F_S,r against ER_S; peak = the
/// largest mean of the curve over `window` of ER_S (the steady value: the largest single sample
/// would add the grains' noise, 10 % of the force at 1/6 g, 1-2 % at 1 and 15 g).
/// Steady: the largest filtered force so far exceeds the largest up to `window` of ER_S earlier by
/// less than `rise` of it (the largest, not the current value: the grains' noise neither ends the
/// test early nor keeps it going), after it has once risen by more (a shaft that has not yet met
/// the load-bearing grains is not at its peak). rise = 0: no test, the expansion runs to ER_max.
struct PeakCriterion {
  double ER_max = 0.5;  ///< [-] the expansion stops here if not steady before
  double window = 0.05; ///< [-] ER_S
  double rise = 0.03;   ///< [-] relative
};
/// The peak test's curve and its steadiness (PeakCriterion), fed one filtered sample at a time.
class PeakCurve {
 public:
  explicit PeakCurve(const PeakCriterion& c) : crit_(c) {}
  /// Adds (ER_S, F_S,r) with ER_S ascending; returns whether the force is now steady.
  bool Add(double ER, double F);
  double largest() const { return largest_.empty() ? 0.0 : largest_.back(); }  ///< [N] largest sample
  double ER_at_largest() const { return ER_at_largest_; }                      ///< [-]
  /// [N] F_S,r,peak: the largest mean over `window` of ER_S (every window that starts at or after
  /// the first sample); the mean of all samples while none spans a whole window
  double peak() const;
  double ER_at_peak() const;  ///< [-] the middle of that window
  double last_rise() const { return last_rise_; }  ///< [-] see ShaftPeakTest::last_rise

 private:
  PeakCriterion crit_;
  std::vector<double> ER_, largest_, sum_;  // [-], [N] the largest force up to each sample, [N] prefix sums
  double ER_at_largest_ = 0.0, last_rise_ = 0.0;
  double peak_mean_ = 0.0, ER_at_peak_ = 0.0;  // over whole windows
  size_t window_start_ = 0;  // the first sample of the window ending at the newest (0: none whole yet)
  bool rose_ = false;
};

struct ShaftPeakTest {
  double F_peak = 0.0;               ///< [N] PeakCurve::peak
  double ER_at_peak = 0.0;           ///< [-] PeakCurve::ER_at_peak
  std::vector<double> ER, F_S_r;     ///< [-], [N] (one row per 20 steps)
  double ER_end = 0.0;               ///< [-] where the test ended
  /// [-] (largest force so far) / (largest `window` earlier) - 1 at the end (0 before one window)
  double last_rise = 0.0;
  /// "ok" (steady before ER_max), "not_steady" (reached ER_max still rising: the peak is the largest
  /// force to there), "overlap_limit" (grains reached the engine's overlap limit first: the peak is
  /// the largest force before), "interrupted" (poll said stop), or the engine's reason for stopping
  std::string status = "ok";
  std::int64_t steps = 0;
};

/// Runs the peak test on `state` (pass a copy: the test's expansion is not part of the cycle).
/// `poll`, when given, is called every 2000 steps with the ER_S and filtered F_S,r [N] reached; false
/// stops the test (status "interrupted").
ShaftPeakTest RunShaftPeakTest(const DemModel& model, DemState& state, DemWorkspace& ws, const ProbeDimensions& d,
                               const ProbePose& pose, double velocity, const PeakCriterion& criterion,
                               double filter_time, int threads,
                               const std::function<bool(double ER, double F)>& poll = {});

/// Wished-in-place probe: the grains overlapping the closed probe at `pose` are removed and the bed
/// settles around the fixed probe until E_kin / (M |g| d_mean) < ke_ratio_stop (or max_steps).
struct WishedInPlace {
  int removed = 0;            ///< [-] grains taken out
  std::int64_t steps = 0;     ///< [steps] of settling
  double ke_ratio = 0.0;      ///< [-] at the end
  bool settled = false;
  std::string status = "ok";  ///< "ok" or the engine's reason for stopping
};
WishedInPlace InstallProbeInPlace(const DemModel& model, DemState& state, DemWorkspace& ws, const ProbeDimensions& d,
                                  const ProbePose& pose, double ke_ratio_stop, std::int64_t max_steps, int threads);

/// Where the largest overlaps are (for a run stopped on the overlap limit): the largest overlap /
/// radius of a grain with each probe part and between two grains (contact list), with the height
/// of the grain, e.g. "cone 0.0501 at z 0.118 m; tip 0.012 ...; grain-grain 0.031 at z ...", then the
/// grain with the largest of them: where it is relative to the cone (distance from the cone's axis,
/// height above its base), its velocity, and each part and grain touching it.
std::string OverlapReport(const DemState& state, const std::vector<ProbePart>& parts);

/// Removes the particles whose flag is set (keeps the order of the others; contacts invalidated).
void RemoveParticles(DemState& state, const std::vector<char>& remove);

}  // namespace burrow::dem
