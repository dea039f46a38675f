#include "dem_reference/dem_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "common/error.h"
#include "common/output.h"
#include "common/params.h"
#include "common/text.h"
#include "dem_reference/bed_io.h"
#include "dem_reference/binary_io.h"
#include "dem_reference/liggghts_deck.h"
#include "dem_reference/probe_run.h"

namespace burrow::dem {
namespace {

namespace fs = std::filesystem;

// the bed is good enough for the probe's stages to go on
bool BedUsable(RunStatus status) { return status == RunStatus::Ok || status == RunStatus::PorosityOffTarget; }
// the peak test's own words (ShaftPeakTest::status)
bool PeakOk(const std::string& s) { return s == "ok" || s == "not_steady"; }
bool PeakOverlapLimited(const std::string& s) { return s == "overlap_limit"; }

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string Printf(const char* fmt, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

// everything the stages share
struct Context {
  const Scene& scene;
  const BedSetup& setup;
  const DemRunnerOptions& opt;
  DemRunResult& res;
  RunStatus status = RunStatus::Ok;
  std::optional<RunStatus> cycle_status;  // the cycle's own status when it ran to a criterion-based end
  bool stopped = false;
  // the installed probe (after the ip stage): where it is, its model and the IP's forces
  ProbeDimensions dims;
  ProbePose pose;
  std::unique_ptr<DemModel> probe_model;
  IpResult ip;
  std::int64_t probe_steps = 0;  // [steps] after the bed

  // the stop request, latched: once asked, the run stays stopped
  bool Stop() {
    if (!stopped && opt.stop && opt.stop()) stopped = true;
    return stopped;
  }
  void Report(DemProgress::Kind kind, DemStage stage, std::string text) const {
    if (opt.progress) opt.progress(DemProgress{kind, stage, std::move(text)});
  }
  void Note(DemStage stage, std::string text) const { Report(DemProgress::Kind::kNote, stage, std::move(text)); }
};

// ---- stage: bed -------------------------------------------------------------------------------------

nlohmann::json SettleJson(const BedSetup& su, const Bed& bed) {
  return {{"settle_friction", su.settle_friction},
          {"friction", su.friction},
          {"ke_ratio_stop", su.ke_ratio_stop},
          {"ke_ratio", bed.ke_ratio},
          {"settled", {bed.settled[0], bed.settled[1]}},
          {"steps", {bed.steps[0], bed.steps[1]}},
          {"wall_time_s", {bed.wall_time[0], bed.wall_time[1]}},
          {"simulated_time_s", bed.state.time},
          {"rebuilds", bed.rebuilds}};
}

// prepares (or loads) the bed; false when the run cannot continue
bool BedStage(Context& c) {
  const DemRunnerOptions& o = c.opt;
  DemRunResult& res = c.res;
  Bed& bed = res.bed;
  const BedSetup& su = c.setup;
  const std::string& ckpt = o.checkpoint_file;
  auto t0 = std::chrono::steady_clock::now();
  std::string why;
  bool have = false;
  // dem.prepare_gravity, dem.prepare_stiffness_scale: the assembly is prepared under its own gravity
  // and stiffness (and cached under that key, shared by every gravity and stiffness), then taken to
  // equilibrium under the scene's (cached under su's key)
  const bool equilibrate = su.prepare_g > 0.0;
  const BedSetup prep = equilibrate ? PreparationSetup(c.scene) : su;
  const std::string prep_cache = !equilibrate || o.cache_file.empty()
                                     ? o.cache_file
                                     : (fs::path(o.cache_file).parent_path() / (KeyHex(prep.key) + ".bed")).string();
  const std::string record_file = o.cache_file.empty() ? "" : fs::path(o.cache_file).replace_extension(".json").string();
  nlohmann::json equilibration;
  if (equilibrate && !o.resume && !o.cache_file.empty() &&
      LoadBedFile(o.cache_file, BedFileKind::kSettledBed, su, &bed, &why)) {
    try {
      equilibration = nlohmann::json::parse(ReadTextFile(record_file, "equilibration record"));
      equilibration["source"] = "cache " + o.cache_file;
      have = true;
      res.bed_source = "cache";
      c.Note(DemStage::kBed, Printf("dem: bed equilibrated under g = %.4g m/s2 loaded from the cache %s: settling skipped",
                                    c.scene.gravity.g, o.cache_file.c_str()));
    } catch (const std::exception& e) {
      c.Note(DemStage::kBed, std::string("dem: equilibrated bed's record unreadable (") + e.what() + "): equilibrating again");
    }
  }
  if (!have) {
    if (o.resume) {
      if (ckpt.empty() || !LoadBedFile(ckpt, BedFileKind::kCheckpoint, prep, &bed, &why))
        throw InputError("dem --resume: cannot continue from " + ckpt + ": " + why);
      c.Note(DemStage::kBed, Printf("dem: resuming from %s (phase %d, %lld steps done)", ckpt.c_str(), bed.phase,
                                    static_cast<long long>(bed.steps[0] + bed.steps[1])));
      res.bed_source = "resumed";
    } else if (!prep_cache.empty()) {
      if (LoadBedFile(prep_cache, BedFileKind::kSettledBed, prep, &bed, &why)) {
        have = true;
        res.bed_source = "cache";
        c.Note(DemStage::kBed, "dem: bed loaded from the cache " + prep_cache + ": settling skipped");
      } else if (fs::exists(prep_cache)) {
        c.Note(DemStage::kBed, "dem: cache file " + prep_cache + " ignored (" + why + "); settling the bed again");
      }
    }
    if (!have) {
      if (res.bed_source.empty()) res.bed_source = "settled";
      c.Note(DemStage::kBed, Printf("dem: settling %d particles in %zu PRM zones (dt %.3g s, speed cap %.3g m/s, %d threads)",
                                    prep.total_particles(), prep.zones.size(), PhaseModel(prep, 1).dt, prep.speed_cap,
                                    res.threads));
      DemWorkspace ws;
      BedControl ctl;
      ctl.threads = res.threads;
      ctl.checkpoint_every = c.scene.dem.checkpoint_every;
      if (!ckpt.empty()) ctl.checkpoint = [&](const Bed& b) { SaveBedFile(ckpt, b, BedFileKind::kCheckpoint, prep); };
      ctl.snapshot_every = c.scene.dem.vtk_every;
      ctl.snapshot = o.snapshot;
      auto start = std::chrono::steady_clock::now();
      ctl.progress = [&](const Bed& b) {
        if (!o.progress) return;
        c.Report(DemProgress::Kind::kStatus, DemStage::kBed,
                 Printf("dem: bed phase %d (friction %.3g), %lld steps, KE ratio %.3g (stop < %.3g), %.0f s",
                        std::min(b.phase, 2), b.phase == 1 ? prep.settle_friction : prep.friction,
                        static_cast<long long>(b.steps[0] + b.steps[1]), b.ke_ratio, prep.ke_ratio_stop, Since(start)));
      };
      ctl.stop = [&] { return c.Stop(); };
      BedRun run = PrepareBed(prep, bed, ws, ctl);
      res.bed_status = run.status;
      res.bed_message = run.message;
      if (run.status == BedStatus::kInterrupted) {
        c.status = RunStatus::Interrupted;
        res.wall_time_s += Since(t0);
        res.json["message"] = "interrupted (SIGINT/SIGTERM) while settling the bed: " + run.message +
                                 (ckpt.empty() ? std::string() : "; checkpoint " + ckpt);
        res.json["bed"] = {{"status", RunStatusName(RunStatus::Interrupted)},       {"source", res.bed_source},
                              {"key", KeyHex(prep.key)},        {"cache_file", prep_cache},
                              {"checkpoint", ckpt},           {"particles", bed.state.size()},
                              {"settle", SettleJson(prep, bed)}};
        return false;
      }
      if (run.status == BedStatus::kFailed)
        throw NumericalError("dem bed: " + run.message + "; state at the failure in " + ckpt);
      if (run.status == BedStatus::kNotSettled) {
        c.status = RunStatus::NotSettled;
        c.Note(DemStage::kBed, "dem: warning: " + run.message + "; reporting the unsettled bed (checkpoint " + ckpt + ")");
      } else {
        if (!prep_cache.empty()) {
          try {
            EnsureDirectory(fs::path(prep_cache).parent_path().string());
            SaveBedFile(prep_cache, bed, BedFileKind::kSettledBed, prep);
            c.Note(DemStage::kBed, "dem: settled bed stored in the cache " + prep_cache);
          } catch (const InputError& e) {
            c.Note(DemStage::kBed, std::string("dem: warning: bed not cached: ") + e.what());
          }
        }
        std::error_code ec;
        if (!ckpt.empty()) fs::remove(ckpt, ec);  // the settled bed supersedes it
      }
    }
    if (equilibrate && BedUsable(c.status)) {
      c.Note(DemStage::kBed, Printf("dem: taking the bed prepared under g = %.4g m/s2 with G x %.4g to equilibrium under "
                                    "g = %.4g m/s2 with G x %.4g ...",
                                    su.prepare_g, prep.stiffness_scale, c.scene.gravity.g, su.stiffness_scale));
      DemWorkspace ws;
      BedControl ctl;
      ctl.threads = res.threads;
      ctl.stop = [&] { return c.Stop(); };
      ctl.equilibrium_progress = [&](const Equilibration& e) {
        c.Report(DemProgress::Kind::kStatus, DemStage::kBed,
                 Printf("dem: equilibrium under g = %.4g m/s2: %lld steps, KE ratio %.3g (stop < %.3g), unbalanced force %.3g "
                        "(stop < %.3g), %.0f s",
                        c.scene.gravity.g, static_cast<long long>(e.steps), e.ke_ratio, su.ke_ratio_stop, e.unbalanced_force,
                        kEquilibriumForceRatio, Since(t0)));
      };
      Equilibration e = EquilibrateBed(su, bed, ws, ctl);
      c.Report(DemProgress::Kind::kStatusEnd, DemStage::kBed, "");
      res.bed.max_overlap_ratio = std::max(res.bed.max_overlap_ratio, e.max_overlap_ratio);
      equilibration = {{"prepare_gravity_N", c.scene.dem.prepare_gravity}, {"prepare_g", su.prepare_g},
                       {"prepare_stiffness_scale", prep.stiffness_scale},
                       {"prepared_key", KeyHex(prep.key)}, {"steps", e.steps}, {"ke_ratio", e.ke_ratio},
                       {"unbalanced_force", e.unbalanced_force}, {"settled", e.status == BedStatus::kSettled}, {"wall_time_s", e.wall_time},
                       {"max_overlap", e.max_overlap_ratio}, {"source", "equilibrated"}};
      if (e.status == BedStatus::kFailed) throw NumericalError("dem bed: " + e.message);
      if (e.status == BedStatus::kInterrupted) {
        c.status = RunStatus::Interrupted;
        res.wall_time_s += Since(t0);
        res.json["message"] = "interrupted (SIGINT/SIGTERM) while taking the bed to equilibrium under g = " +
                              FormatValue(c.scene.gravity.g) + " m/s2 (the prepared bed is cached: run again)";
        res.json["bed"] = {{"status", RunStatusName(RunStatus::Interrupted)}, {"source", res.bed_source},
                           {"key", KeyHex(su.key)}, {"equilibration", equilibration}};
        return false;
      }
      if (e.status == BedStatus::kNotSettled) {
        c.status = RunStatus::NotSettled;
        c.Note(DemStage::kBed, "dem: warning: " + e.message);
      } else if (!o.cache_file.empty()) {
        try {
          SaveBedFile(o.cache_file, bed, BedFileKind::kSettledBed, su);
          WriteFileAtomic(record_file, equilibration.dump(1) + "\n");
          c.Note(DemStage::kBed, "dem: equilibrated bed stored in the cache " + o.cache_file);
        } catch (const InputError& e2) {
          c.Note(DemStage::kBed, std::string("dem: warning: equilibrated bed not cached: ") + e2.what());
        }
      }
    }
  }
  if (o.bed_ready) o.bed_ready(bed);
  res.bed_measurement = MeasureSettledBed(su, bed.state);
  res.bed_measured = true;
  res.wall_time_s += Since(t0);
  const BedMeasurement& m = res.bed_measurement;
  if (c.status == RunStatus::Ok && std::abs(m.porosity - su.target_porosity) > su.porosity_tolerance)
    c.status = RunStatus::PorosityOffTarget;

  DemModel m2 = PhaseModel(su, 2);
  nlohmann::json zones = nlohmann::json::array();
  for (size_t k = 0; k < su.zones.size(); ++k) {
    const PrmZone& z = su.zones[k];
    nlohmann::json zj = {{"r_inner", z.r_inner}, {"r_outer", z.r_outer}, {"d_min", z.d_min}, {"d_max", z.d_max},
                         {"count", z.count}};
    if (k < m.zone_porosity.size() && m.zone_porosity[k] >= 0.0) zj["porosity"] = m.zone_porosity[k];
    else zj["porosity"] = nullptr;
    zones.push_back(zj);
  }
  nlohmann::json profile = nlohmann::json::array();
  for (const auto& lv : m.levels)
    profile.push_back({{"z", lv.z}, {"depth", lv.depth}, {"sigma_v_plane", lv.sigma_v_plane},
                       {"sigma_v_weight", lv.sigma_v_weight}, {"sigma_v", lv.sigma_v}, {"sigma_h", lv.sigma_h},
                       {"sigma_r_wall", lv.sigma_r_wall}, {"rho_b_g_depth", lv.rho_b_g_depth}});
  res.json["bed"] = {
      {"status", RunStatusName(c.status)},
      {"source", res.bed_source},
      {"key", KeyHex(su.key)},
      {"cache_file", o.cache_file},
      {"particles", bed.state.size()},
      {"zones", zones},
      {"chamber_radius", su.chamber_radius},
      {"bed_height_nominal", su.bed_height},
      {"dt", m2.dt},
      {"rayleigh_time", m2.rayleigh_time},
      {"speed_cap", su.speed_cap},
      {"settle", SettleJson(su, bed)},
      {"equilibration", equilibration.is_null() ? nlohmann::json(nullptr) : equilibration},
      {"porosity", m.porosity},
      {"porosity_section", m.porosity_section},
      {"target_porosity", su.target_porosity},
      {"porosity_tolerance", su.porosity_tolerance},
      {"bulk_density", m.bulk_density},
      {"surface_height", m.surface_height},
      {"top_height", m.top_height},
      {"coordination", m.coordination},
      {"coordination_core", m.coordination_core},
      {"rattler_fraction", m.rattler_fraction},
      {"K0", m.K0},
      {"K0_method", "contact stress tensor (Love-Weber) in the core, mean of sigma_h / sigma_v over slabs in [0.25 h, 0.75 h]"},
      {"K0_wall", m.K0_wall},
      {"sigma_v_over_rho_b_g_depth", {{"min", m.stress_ratio_min}, {"max", m.stress_ratio_max}}},
      {"overlap", {{"mean", m.mean_overlap_ratio}, {"max", m.max_overlap_ratio},
                   {"static_estimate", su.static_overlap_estimate}, {"max_while_settling", bed.max_overlap_ratio}}},
      {"profile", profile}};
  return true;
}

// ---- stage: ip (initial penetration) ------------------------------------------------------------------
// The closed probe (probe.* keys, not scaled by dem.chamber_scale) is pushed down the chamber's axis
// at ip.velocity from 1 mm above the settled bed's surface until its cone point is ip.depth below it
// (depths from the bed's mean surface height). Q_T: the grains' vertical force on the cone, the tip
// cylinder and the neck; Q_S: on the shaft (its side and its bottom shoulder). The probe's friction
// is probe.friction (mu_p).

// the closed probe with its cone point at height z [m]
ProbePose ClosedPose(const ProbeDimensions& d, double z) {
  ProbePose pose;
  pose.z_cone_point = z;
  pose.z_shaft_bottom = z + ConeHeight(d) + d.tip_length + d.neck_length;
  return pose;
}

// wished-in-place installation (ip.install = "wished_in_place"): no IP. The installed state
// is cached next to the bed (CACHE/<key>.installed.bed, key = the bed's inputs plus the keys below;
// what the settling reported in <key>.installed.json), so a cycle run again skips the settling.
const std::vector<std::string>& InstallInputKeys() {
  static const std::vector<std::string> keys = {
      "probe.cone_angle", "probe.cone_diameter", "probe.density",        "probe.friction",
      "probe.neck_length", "probe.shaft_diameter", "probe.shaft_length", "probe.tip_length",
      "probe.cone_motion",  // (the tilting cone's ball joint is part of the closed probe)
      "ip.depth",          "dem.probe_stiffness_scale", "dem.max_overlap", "dem.settle_max_steps",
      "dem.freeze_distance", "dem.freeze_velocity"};  // the settling around the probe freezes the far field
  return keys;
}

bool WishedInPlaceStage(Context& c, double z_end) {
  const Scene& sc = c.scene;
  DemRunResult& res = c.res;
  auto t0 = std::chrono::steady_clock::now();
  const int before = res.bed.state.size();
  c.pose = ClosedPose(c.dims, z_end);
  c.ip = IpResult{sc.ip.depth, 0.0, 0.0};
  const BedSetup inst = DerivedSetup(c.setup, sc, "wished_in_place/1", InstallInputKeys());
  const std::string& cache_file = c.opt.cache_file;
  const std::string cache =
      cache_file.empty() ? "" : (fs::path(cache_file).parent_path() / (KeyHex(inst.key) + ".installed")).string();
  nlohmann::json install;
  std::string why;
  Bed cached;
  auto load = [&] {
    if (cache.empty() || !LoadBedFile(cache + ".bed", BedFileKind::kSettledBed, inst, &cached, &why)) return false;
    try {
      install = nlohmann::json::parse(ReadTextFile(cache + ".json", "installation record"));
      return install.is_object();
    } catch (const std::exception& e) {
      why = e.what();
      return false;
    }
  };
  if (load()) {
    res.bed = std::move(cached);
    install["source"] = "cache " + cache + ".bed";
    c.Note(DemStage::kIp, "  wished in place: installed state loaded from the cache " + cache + ".bed");
  } else {
    if (!cache.empty() && fs::exists(cache + ".bed"))
      c.Note(DemStage::kIp, "  wished in place: cache file " + cache + ".bed ignored (" + why + ")");
    c.Note(DemStage::kIp, "  wished in place: settling the bed around the probe ...");
    DemWorkspace ws;
    WishedInPlace w = InstallProbeInPlace(*c.probe_model, res.bed.state, ws, c.dims, c.pose, sc.dem.settle_ke_ratio,
                                          sc.dem.settle_max_steps, res.threads);
    install = {{"method", "wished_in_place"}, {"removed_grains", w.removed}, {"grains_before", before},
               {"settle_steps", w.steps}, {"ke_ratio", w.ke_ratio}, {"settled", w.settled},
               {"wall_time_s", Since(t0)}, {"depth", sc.ip.depth}, {"source", "settled"}};
    if (w.status != "ok") {
      res.json["install"] = install;
      c.status = RunStatus::DemFailure;
      res.json["message"] = "wished-in-place settling stopped: " + w.status;
      return false;
    }
    if (!cache.empty() && w.settled) {
      try {
        SaveBedFile(cache + ".bed", res.bed, BedFileKind::kSettledBed, inst);
        WriteFileAtomic(cache + ".json", install.dump(1) + "\n");
      } catch (const std::exception& e) {
        c.Note(DemStage::kIp, std::string("dem: warning: installed state not cached: ") + e.what());
      }
    }
  }
  const std::int64_t steps = install.value("settle_steps", std::int64_t(0));
  const double wall = Since(t0);
  res.wall_time_s += wall;
  res.installed_in_place = true;
  res.install_wall_time_s = wall;
  if (install["source"] == "settled") c.probe_steps += steps;
  res.json["install"] = install;
  // the settling cannot be stopped half-way; a stop asked meanwhile ends the run here
  if (c.Stop()) {
    c.status = RunStatus::Interrupted;
    res.json["message"] = "interrupted (SIGINT/SIGTERM) after the probe was wished in place";
    return false;
  }
  return true;
}

bool IpStage(Context& c) {
  const Scene& sc = c.scene;
  DemRunResult& res = c.res;
  auto t0 = std::chrono::steady_clock::now();
  // grains stiffened by dem.probe_stiffness_scale, probe friction mu_p, overlap limit dem.max_overlap
  c.probe_model = std::make_unique<DemModel>(IpModel(sc, c.setup));
  const DemModel& model = *c.probe_model;
  res.probe_dt = model.dt;
  DemState& st = res.bed.state;
  // the bed's surface: its mean height (solid volume / ((1 - n) area)), not the highest grain
  const double surface = res.bed_measurement.surface_height;
  c.dims = DimensionsOf(sc.probe);
  const ProbeDimensions& d = c.dims;
  const double z_start = surface + 1e-3, z_end = surface - sc.ip.depth;
  if (z_end < 2.0 * model.spec.r_max)
    throw InputError("ip.depth = " + FormatValue(sc.ip.depth) + " m: the settled bed is only " + FormatValue(surface) +
                     " m deep (dem.chamber_scale x chamber.height); the cone point must stay two grains above the floor");
  if (sc.ip.install == "wished_in_place" && c.opt.last_stage != DemStage::kIp) return WishedInPlaceStage(c, z_end);
  ProbePose pose = ClosedPose(d, z_start);
  ProbeRates rates;
  rates.v_cone = rates.v_shaft = -sc.ip.velocity;
  ProbeController probe(d, pose, rates, st.time);
  probe.StopAtConeHeight(z_end);
  const std::int64_t n_total = std::int64_t(std::ceil((z_start - z_end) / sc.ip.velocity / model.dt)) + 10;
  probe.RecordEvery(int(std::max<std::int64_t>(1, n_total / 400)));
  DemWorkspace ws;
  DemRunOptions o;
  o.threads = res.threads;
  o.probe = &probe;
  o.n_steps = 2000;
  st.forces_valid = false;
  st.contacts.valid = false;
  std::int64_t steps = 0;
  double frozen_steps = 0.0;  // [grain steps] far-field freezing (dem.freeze_distance)
  DemSummary r;
  while (steps < n_total && !c.Stop()) {
    r = DemAdvance(model, st, ws, o);
    steps += r.steps;
    frozen_steps += r.frozen_mean * double(r.steps);
    c.Report(DemProgress::Kind::kStatus, DemStage::kIp,
             Printf("  ip: depth %.4f of %.4f m, %lld steps", z_start - 1e-3 - probe.pose().z_cone_point, sc.ip.depth,
                    (long long)steps));
    if (r.status != DemStatus::kOk) break;
  }
  c.Report(DemProgress::Kind::kStatusEnd, DemStage::kIp, "");
  c.probe_steps += steps;
  const bool reached = probe.pose().z_cone_point <= z_end + 1e-12;
  if (c.stopped && !reached) {
    c.status = RunStatus::Interrupted;
    res.json["message"] = "interrupted (SIGINT/SIGTERM) in the initial penetration at depth " +
                             FormatNumber("%.4f", surface - probe.pose().z_cone_point) + " m";
  } else if (!reached) {
    c.status = RunStatus::DemFailure;
    res.json["message"] = "initial penetration stopped: " + r.BriefReport();
  }
  // Q_T and Q_S against the cone point's depth
  const int shaft = probe.Slot(ProbePartKind::Shaft);
  auto q = [&](const std::vector<PartLoad>& L, double& QT, double& QS) {
    QT = QS = 0.0;
    for (size_t p = 0; p < L.size(); ++p) (int(p) == shaft ? QS : QT) += L[p].fz;
  };
  double QT_end = 0.0, QS_max = 0.0;
  for (const auto& smp : probe.samples()) {
    IpCurvePoint pt;
    q(smp.loads, pt.Q_T, pt.Q_S);
    for (const auto& l : smp.loads) pt.contacts += l.contacts;
    pt.depth = surface - smp.pose.z_cone_point;
    res.ip_curve.push_back(pt);
    QS_max = std::max(QS_max, pt.Q_S);
  }
  double QS_end;
  q(probe.last_loads(), QT_end, QS_end);
  QS_max = std::max(QS_max, QS_end);
  double W = 0.0;
  for (double w : probe.work()) W += w;
  c.pose = probe.pose();
  c.ip = IpResult{surface - probe.pose().z_cone_point, QT_end, QS_max};
  res.ip_ran = true;
  res.ip_work = W;
  res.ip_steps = steps;
  res.json["install"] = {{"method", "ip"}};
  res.json["ip"] = {{"depth", surface - probe.pose().z_cone_point}, {"Q_T_end", QT_end}, {"Q_S_max", QS_max},
                       {"work", W}, {"steps", steps}, {"surface_height", surface},
                       {"frozen_grains_mean", steps > 0 ? frozen_steps / double(steps) : 0.0}};
  const double wall = Since(t0);
  res.json["ip"]["wall_time_s"] = wall;
  res.ip_wall_time_s = wall;
  res.wall_time_s += wall;
  return BedUsable(c.status);
}

// ---- stage: cycle (the six stages, dem_cycle.h) --------------------------------------------------------
// The constant-velocity expansion for F_S,r,peak runs on a copy of the installed state; then the stage
// machine runs the cycle (or SE only) on the state itself, in chunks of kCycleChunk steps, with a
// checkpoint every dem.checkpoint_every steps (rounded up to whole chunks) and when stopped.

constexpr std::int64_t kCycleChunk = 2000;  // [steps] between stop polls, progress and checkpoints

// the cycle's own counters, over every session of a run continued from checkpoints
struct CycleRun {
  double t0 = 0.0;           // [s] state time at the cycle's start
  std::int64_t steps = 0;    // [steps] of the machine so far
  double wall_time_s = 0.0;  // [s] of the stage (peak test included) in the sessions before this one
};

// the machine's set-up from the scene, the installed probe and the peak test
DemCycleSetup CycleSetup(const Context& c) {
  const Scene& sc = c.scene;
  DemCycleSetup cs;
  cs.dims = c.dims;
  cs.pose0 = c.pose;
  cs.pose0.x_cone = 0.0;
  cs.cycle = sc.cycle;
  cs.probe_friction = sc.probe.friction;
  cs.soil_friction = sc.soil.friction;
  cs.shaft_mass = sc.probe.density * M_PI * c.dims.shaft_radius * c.dims.shaft_radius * c.dims.shaft_length;
  cs.tip_mass = sc.probe.density * M_PI * c.dims.cone_radius * c.dims.cone_radius * c.dims.tip_length;
  cs.servo_damping = sc.dem.servo_damping;
  cs.last_stage = c.opt.last_stage == DemStage::kSe ? Stage::SE : Stage::TAC;  // se: the shaft expansion at depth only
  cs.filter_time = sc.dem.load_filter_time;
  cs.F_S_r_peak = c.res.peak.F_peak;
  cs.Q_S_max_ip = c.ip.Q_S_max;
  cs.max_stage_time = sc.dem.max_stage_time;
  cs.record_every = sc.dem.record_every;
  return cs;
}

// ---- the cycle's checkpoint ---------------------------------------------------------------------------
// File layout (options.cycle_checkpoint_file): magic "BURRCYC\0", u32 format version, u32 the run's
// last stage (DemStage), u64 key and the inputs text (CycleCheckpointSetup), the bed with its state
// (EncodeBed, checked with the same key), the run so far (RunFields), the workspace's carried
// members (CarriedFields, engine.h), the stage machine (DemCycleMachine::Save) and a trailing u64
// FNV-1a checksum of everything before it.

constexpr char kCycleMagic[8] = {'B', 'U', 'R', 'R', 'C', 'Y', 'C', '\0'};
constexpr std::uint32_t kCycleFileVersion = 1;

// the keys (besides the bed's) that determine a cycle run: every key of the parameter table with a
// value, except those that change no result (the title, the threads, the checkpoint and snapshot
// spacing). The gravity group has no value of its own: the bed's inputs hold the resolved g.
const std::vector<std::string>& CycleInputKeys() {
  static const std::vector<std::string> keys = [] {
    const std::vector<std::string> skip = {"title", "dem.threads", "dem.checkpoint_every", "dem.vtk_every"};
    const std::vector<std::string>& bed = BedInputKeys();
    std::vector<std::string> k;
    for (const ParamDef& p : SceneParams()) {
      const bool has_value = p.real || p.integer || p.text || p.list;
      if (has_value && std::find(skip.begin(), skip.end(), p.key) == skip.end() &&
          std::find(bed.begin(), bed.end(), p.key) == bed.end())
        k.push_back(p.key);
    }
    return k;
  }();
  return keys;
}

BedSetup CycleCheckpointSetup(const Context& c) { return DerivedSetup(c.setup, c.scene, "cycle/1", CycleInputKeys()); }

bool JsonField(BinaryWriter& w, const nlohmann::json& j) { return w.Field(nlohmann::json::to_cbor(j)); }
bool JsonField(BinaryReader& r, nlohmann::json& j) {
  std::vector<std::uint8_t> bytes;
  if (!r.Field(bytes)) return false;
  j = nlohmann::json::from_cbor(bytes, true, false);  // CBOR: every double exactly, NaN included
  return !j.is_discarded();
}

// everything the stages before the machine produced and the cycle's counters, in one list for the
// save and the restore (C, R, Run const when saving). Not in it: the bed (EncodeBed), the probe's
// model and the machine's set-up (rebuilt from the scene and these), the stop latch.
template <class Io, class C, class R, class Run>
bool RunFields(Io& io, C& c, R& res, Run& run) {
  auto& m = res.bed_measurement;
  auto& pk = res.peak;
  auto text = [](auto& io, auto& s) { return io.Field(s); };
  return io.Field(c.status) && io.Field(c.dims) && io.Field(c.pose) && io.Field(c.ip) && io.Field(c.probe_steps) &&
         JsonField(io, res.json) && io.Items(res.stages_run, text) && io.Field(res.wall_time_s) &&
         // the bed
         io.Field(res.bed_source) && io.Field(res.bed_status) && io.Field(res.bed_message) &&
         io.Field(res.bed_measured) && io.Field(m.surface_height) && io.Field(m.top_height) && io.Field(m.porosity) &&
         io.Field(m.porosity_section) && io.Field(m.zone_porosity) && io.Field(m.bulk_density) &&
         io.Field(m.coordination) && io.Field(m.coordination_core) && io.Field(m.rattler_fraction) &&
         io.Field(m.mean_overlap_ratio) && io.Field(m.max_overlap_ratio) && io.Field(m.levels) && io.Field(m.K0) &&
         io.Field(m.K0_wall) && io.Field(m.stress_ratio_min) && io.Field(m.stress_ratio_max) &&
         // the probe's installation
         io.Field(res.ip_ran) && io.Field(res.ip_curve) && io.Field(res.ip_work) && io.Field(res.ip_steps) &&
         io.Field(res.ip_wall_time_s) && io.Field(res.installed_in_place) && io.Field(res.install_wall_time_s) &&
         // the peak test
         io.Field(res.peak_ran) && io.Field(pk.F_peak) && io.Field(pk.ER_at_peak) && io.Field(pk.ER) &&
         io.Field(pk.F_S_r) && io.Field(pk.ER_end) && io.Field(pk.status) && io.Field(pk.steps) &&
         // the cycle
         io.Field(run.t0) && io.Field(run.steps) && io.Field(run.wall_time_s);
}

std::string EncodeCycleCheckpoint(const Context& c, const BedSetup& key, const CycleRun& run, const DemWorkspace& ws,
                                  const DemCycleMachine& m) {
  BinaryWriter w;
  w.str().append(kCycleMagic, 8);
  w.Put(kCycleFileVersion);
  w.Put(std::uint32_t(c.opt.last_stage));
  w.Put(key.key);
  w.PutStr(key.inputs);
  w.PutStr(EncodeBed(c.res.bed, BedFileKind::kCheckpoint, key.key, key.inputs));
  RunFields(w, c, c.res, run);
  CarriedFields(w, ws);
  BinaryWriter machine;
  m.Save(machine);
  w.PutStr(machine.str());
  w.Put(Fnv1a(w.str().data(), w.str().size()));
  return std::move(w.str());
}

// Reads the cycle's checkpoint into the context, the result, the counters and the workspace, and
// returns the machine's bytes (for DemCycleMachine::Restore). Throws InputError naming the file and
// why it cannot be continued (missing, corrupt, another format, made from other inputs).
std::string LoadCycleCheckpoint(Context& c, const BedSetup& key, CycleRun& run, DemWorkspace& ws) {
  const std::string& path = c.opt.cycle_checkpoint_file;
  auto fail = [&](const std::string& why) {
    throw InputError("dem --resume: cannot continue the cycle from " + path + ": " + why);
  };
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("no file " + path);
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string b = buf.str();
  if (b.size() < 8 + 4 + 4 + 8 + 8 || std::memcmp(b.data(), kCycleMagic, 8) != 0)
    fail("not a burrow cycle checkpoint");
  std::uint64_t stored;
  std::memcpy(&stored, b.data() + b.size() - 8, 8);
  if (stored != Fnv1a(b.data(), b.size() - 8)) fail("checksum mismatch (corrupt or truncated file)");
  BinaryReader r(b, b.size() - 8);
  char magic[8];
  std::uint32_t version = 0, last = 0;
  std::uint64_t file_key = 0;
  std::string file_inputs, bed;
  r.Get(magic), r.Get(version), r.Get(last), r.Get(file_key);
  if (version != kCycleFileVersion)
    fail("format version " + std::to_string(version) + ", this burrow reads " + std::to_string(kCycleFileVersion));
  if (last != std::uint32_t(c.opt.last_stage)) {
    const char* made = last <= std::uint32_t(DemStage::kCycle) ? DemStageName(DemStage(last)) : "?";
    fail(std::string("made by a run to the stage ") + made + ", this run's last stage is " +
         DemStageName(c.opt.last_stage));
  }
  if (!r.GetStr(file_inputs)) fail("truncated header");
  if (file_key != key.key || file_inputs != key.inputs)
    fail("made from different inputs: " + FirstDifference(file_inputs, key.inputs));
  std::string why, machine;
  if (!r.GetStr(bed) || !DecodeBed(bed, BedFileKind::kCheckpoint, key.key, key.inputs, &c.res.bed, &why))
    fail("the bed: " + (why.empty() ? std::string("truncated") : why));
  if (!RunFields(r, c, c.res, run) || !CarriedFields(r, ws) || !r.GetStr(machine) || !r.AtEnd())
    fail("truncated or malformed body");
  if (!ws.part_hit.empty() && ws.part_hit.size() != size_t(c.res.bed.state.size()))
    fail("inconsistent probe contact flags");
  return machine;
}

// Runs the machine until it ends or the run is stopped, and reports the cycle (summary, JSON, time
// series). The cycle's checkpoint is written every dem.checkpoint_every steps and when stopped,
// and removed once the machine is done with it (the cycle ended, or the DEM failed).
bool RunCycle(Context& c, DemCycleMachine& m, DemWorkspace& ws, CycleRun& run,
              std::chrono::steady_clock::time_point t0) {
  const Scene& sc = c.scene;
  DemRunResult& res = c.res;
  const DemModel& model = *c.probe_model;
  DemState& st = res.bed.state;
  const double surface = res.bed_measurement.surface_height;
  const ShaftPeakTest& peak = res.peak;
  const std::string& ckpt = c.opt.cycle_checkpoint_file;
  const BedSetup key = CycleCheckpointSetup(c);
  auto checkpoint = [&] {
    CycleRun now = run;
    now.wall_time_s += Since(t0);
    WriteFileAtomic(ckpt, EncodeCycleCheckpoint(c, key, now, ws, m));
  };
  DemRunOptions o;
  o.threads = res.threads;
  o.probe = &m;
  o.n_steps = kCycleChunk;
  const std::int64_t every = sc.dem.checkpoint_every;
  std::int64_t last_checkpoint = run.steps;
  DemSummary r;
  while (!m.finished() && !c.Stop()) {
    r = DemAdvance(model, st, ws, o);
    run.steps += r.steps;
    const bool dem_ok = r.status == DemStatus::kOk || r.status == DemStatus::kStoppedByObserver;
    if (!ckpt.empty() && every > 0 && dem_ok && !m.finished() && run.steps - last_checkpoint >= every) {
      checkpoint();
      last_checkpoint = run.steps;
    }
    const ProbePose& p = m.probe().pose();
    c.Report(DemProgress::Kind::kStatus, DemStage::kCycle,
             Printf("  cycle: %-3s inc %2d  t %.4f s  ER_S %.3f  ER_T %.3f  tip %.2f cm  %lld steps   ",
                    StageName(m.stage()), m.increment(), st.time - run.t0, p.u_S / c.dims.shaft_radius,
                    p.u_T / c.dims.cone_radius, 100 * m.tip_advance(), (long long)run.steps));
    if (!dem_ok) break;
  }
  c.Report(DemProgress::Kind::kStatusEnd, DemStage::kCycle, "");
  std::error_code ec;
  if (!ckpt.empty() && !m.finished() && c.stopped) {
    checkpoint();
    res.cycle_checkpoint = ckpt;
  } else if (!ckpt.empty()) {
    fs::remove(ckpt, ec);  // the cycle ended: nothing to continue
  }
  const std::int64_t steps = run.steps;
  c.probe_steps += steps;
  const double wall = run.wall_time_s + Since(t0);
  res.wall_time_s += wall;

  res.cycle_ran = true;
  RunSummary& out = res.summary;
  out.engine = "dem";
  out.gravity = sc.gravity;
  out.status = m.status();
  out.message = m.message();
  if (!m.finished()) {
    out.status = c.stopped ? RunStatus::Interrupted : RunStatus::DemFailure;
    out.message = c.stopped ? "interrupted (SIGINT/SIGTERM) in " + std::string(StageName(m.stage()))
                            : "the DEM stopped in " + std::string(StageName(m.stage())) + ": " + r.BriefReport() +
                                  "; largest overlaps / radius: " + OverlapReport(st, m.probe().parts());
  }
  out.ip = c.ip;
  out.F_S_r_peak = peak.F_peak;
  out.F_S_r_target = m.F_S_r_target();
  out.F_Tcyl_r_target = m.F_Tcyl_r_target();
  out.stages = m.stages();
  const bool through_tac = !m.stages().empty() && m.stages().back().stage == Stage::TAC;
  out.cycles_completed = m.finished() && m.status() == RunStatus::Ok && through_tac ? 1 : 0;
  out.advance_per_cycle = out.cycles_completed ? m.shaft_advance() : 0.0;
  out.depth_reached = surface - m.probe().pose().z_cone_point;
  out.work = m.works();
  out.energy_per_m = m.shaft_advance() > 0 ? out.work.total() / m.shaft_advance() : 0.0;
  out.solver.wall_time_s = wall;
  out.solver.steps = steps;
  res.shaft_advance = m.shaft_advance();
  res.samples = m.samples();
  res.cycle_steps = steps;
  res.cycle_wall_time_s = wall;
  nlohmann::json j = ToJson(out);
  nlohmann::json& s = res.json;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() == "ip" && s.contains("ip")) {
      for (auto jt = it.value().begin(); jt != it.value().end(); ++jt) s["ip"][jt.key()] = jt.value();
    } else if (it.key() != "solver") {
      s[it.key()] = it.value();
    }
  }
  s["cycle_solver"] = {{"wall_time_s", wall}, {"steps", steps}, {"time_step", model.dt},
                       {"simulated_time", st.time - run.t0}};
  if (out.status == RunStatus::DemFailure) c.status = RunStatus::DemFailure;
  else if (out.status == RunStatus::Interrupted) c.status = RunStatus::Interrupted;
  else if (BedUsable(c.status)) c.cycle_status = out.status;
  return out.status == RunStatus::Ok;
}

bool CycleStage(Context& c) {
  const Scene& sc = c.scene;
  DemRunResult& res = c.res;
  auto t0 = std::chrono::steady_clock::now();
  const DemModel& model = *c.probe_model;
  DemState& st = res.bed.state;
  const double surface = res.bed_measurement.surface_height;
  DemWorkspace ws;

  // F_S,r,peak: constant radial velocity cycle.peak_velocity until the force is steady
  c.Note(DemStage::kCycle, "  cycle: constant-velocity shaft expansion for F_S,r,peak ...");
  DemState copy = st;
  PeakCriterion crit;
  crit.ER_max = sc.dem.peak_expansion;
  crit.window = sc.dem.peak_steady_window;
  crit.rise = sc.dem.peak_steady_rise;
  auto peak_t0 = std::chrono::steady_clock::now();
  res.peak = RunShaftPeakTest(model, copy, ws, c.dims, c.pose, sc.cycle.peak_velocity, crit, sc.dem.load_filter_time,
                              res.threads, [&](double ER, double F) {
                                c.Report(DemProgress::Kind::kStatus, DemStage::kCycle,
                                         Printf("  cycle: peak test  ER_S %.3f  F_S,r %.4g N  %.0f s", ER, F, Since(peak_t0)));
                                return !c.Stop();
                              });
  c.Report(DemProgress::Kind::kStatusEnd, DemStage::kCycle, "");
  res.peak_ran = true;
  const ShaftPeakTest& peak = res.peak;
  c.probe_steps += peak.steps;
  // the largest single (filtered) sample beside the peak, the largest mean over the steady window
  const double largest_sample = peak.F_S_r.empty() ? 0.0 : *std::max_element(peak.F_S_r.begin(), peak.F_S_r.end());
  res.json["peak_test"] = {{"F_S_r_peak", peak.F_peak}, {"ER_at_peak", peak.ER_at_peak},
                              {"F_S_r_largest_sample", largest_sample},
                              {"velocity", sc.cycle.peak_velocity}, {"ER_end", sc.dem.peak_expansion},
                              {"steady_window", crit.window}, {"steady_rise", crit.rise}, {"last_rise", peak.last_rise},
                              {"steps", peak.steps}, {"status", peak.status}, {"ER_reached", peak.ER_end}};
  if (peak.status == "interrupted") {
    c.status = RunStatus::Interrupted;
    res.json["message"] = "interrupted (SIGINT/SIGTERM) in the constant-velocity peak test (not checkpointed: the next "
                          "run starts it again)";
    return false;
  }
  if (!PeakOk(peak.status) && !PeakOverlapLimited(peak.status)) {
    c.status = RunStatus::DemFailure;
    res.json["message"] = "constant-velocity shaft expansion stopped: " + peak.status;
    return false;
  }

  DemCycleMachine m(CycleSetup(c), surface, st.time);
  st.forces_valid = false;
  st.contacts.valid = false;
  CycleRun run;
  run.t0 = st.time;
  return RunCycle(c, m, ws, run, t0);
}

// the cycle continued from options.cycle_checkpoint_file (instead of every stage before it)
bool ResumedCycleStage(Context& c) {
  auto t0 = std::chrono::steady_clock::now();
  DemRunResult& res = c.res;
  const std::string& path = c.opt.cycle_checkpoint_file;
  CycleRun run;
  DemWorkspace ws;
  const std::string machine = LoadCycleCheckpoint(c, CycleCheckpointSetup(c), run, ws);
  c.probe_model = std::make_unique<DemModel>(IpModel(c.scene, c.setup));
  res.probe_dt = c.probe_model->dt;
  res.cycle_resumed = true;
  DemCycleMachine m(CycleSetup(c), res.bed_measurement.surface_height, run.t0);
  BinaryReader r(machine);
  if (!m.Restore(r) || !r.AtEnd())
    throw InputError("dem --resume: cannot continue the cycle from " + path + ": malformed stage machine");
  // the state's contact list goes on as it was (a rebuild here would change the steps after it)
  AdoptContactList(*c.probe_model, res.bed.state, ws);
  c.Note(DemStage::kCycle, Printf("dem: resuming the cycle from %s (%s, %lld steps done)", path.c_str(),
                                  StageName(m.stage()), static_cast<long long>(run.steps)));
  return RunCycle(c, m, ws, run, t0);
}

}  // namespace

const char* DemStageName(DemStage s) {
  switch (s) {
    case DemStage::kBed: return "bed";
    case DemStage::kIp: return "ip";
    case DemStage::kSe: return "se";
    case DemStage::kCycle: return "cycle";
  }
  return "?";
}

DemStage ParseDemStage(const std::string& name) {
  for (DemStage s : {DemStage::kBed, DemStage::kIp, DemStage::kSe, DemStage::kCycle})
    if (name == DemStageName(s)) return s;
  throw InputError("dem stage \"" + name + "\": must be bed, ip, se or cycle");
}

bool IsInterrupted(RunStatus status) { return status == RunStatus::Interrupted; }
bool IsDemFailure(RunStatus status) { return status == RunStatus::DemFailure; }

void CheckDemStages(const Scene& scene, const BedSetup& setup, DemStage last_stage) {
  if (last_stage != DemStage::kBed && scene.ip.depth > 0.9 * setup.bed_height)
    throw InputError("ip.depth = " + FormatValue(scene.ip.depth) + " m: the DEM bed is " + FormatValue(setup.bed_height) +
                     " m high (dem.chamber_scale x chamber.height); use ip.depth <= 0.9 x the bed height");
}

DemRunResult RunDemStages(const Scene& scene, const BedSetup& setup, const DemRunnerOptions& options) {
  DemRunResult res;
  res.threads = options.threads;
  res.json = {{"engine", "dem"},
                 {"gravity", {{"g", scene.gravity.g}, {"N", scene.gravity.N}}},
                 {"status", RunStatusName(RunStatus::Ok)},
                 {"stages", nlohmann::json::array()}};
  Context c{scene, setup, options, res};
  // the stages in order; the se stage is the cycle's machine stopped after SE
  struct StageFn {
    const char* name;
    DemStage last;  // the last stage for which this one still runs
    bool (*run)(Context&);
  };
  static const StageFn stages[] = {
      {"bed", DemStage::kBed, BedStage}, {"ip", DemStage::kIp, IpStage}, {"cycle", DemStage::kSe, CycleStage}};
  const std::string& cycle_ckpt = options.cycle_checkpoint_file;
  if (options.resume && !cycle_ckpt.empty() && fs::exists(cycle_ckpt)) {
    // the checkpoint holds what the stages before the cycle produced
    ResumedCycleStage(c);
    res.stages_run.push_back("cycle");
  } else {
    for (const StageFn& st : stages) {
      if (int(options.last_stage) < int(st.last)) break;
      // a stop asked between stages ends the run before the next one
      if (!res.stages_run.empty() && c.Stop()) {
        c.status = RunStatus::Interrupted;
        res.json["message"] = std::string("interrupted (SIGINT/SIGTERM) before the ") + st.name + " stage";
        break;
      }
      const bool go_on = st.run(c);
      res.stages_run.push_back(st.name);
      if (!go_on) break;
    }
  }
  // a cycle that ran to a criterion-based end reports its own status ("ok", "anchor_slip", ...)
  res.status = !c.cycle_status || c.status != RunStatus::Ok ? c.status : *c.cycle_status;
  res.json["status"] = RunStatusName(res.status);
  if (!res.cycle_ran) {
    res.summary.engine = "dem";
    res.summary.gravity = scene.gravity;
    res.summary.status = res.status;
    res.summary.message = res.json.value("message", std::string());
    res.summary.ip = c.ip;
  }
  res.json["solver"] = {{"wall_time_s", res.wall_time_s},
                           {"threads", res.threads},
                           {"stages_run", res.stages_run},
                           {"particles", res.bed.state.size()},
                           {"steps", res.bed.steps[0] + res.bed.steps[1]},
                           {"probe_steps", c.probe_steps}};
  return res;
}

}  // namespace burrow::dem
