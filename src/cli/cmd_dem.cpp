// burrow dem SCENE [--set KEY=VALUE ...] [--out DIR] [--json FILE] [--threads N] [--resume]: the
// scene with the DEM reference solver (dem_reference/, docs/dem.md). The run is a list of stages
// over one context; today the only stage is "bed" (prepare or load the settled bed and report its
// state); the probe's initial penetration and the cycle will follow it as further stages.
//
// Bed stage: the settled bed is looked up in the cache (CACHE/<key>.bed, key = hash of exactly the
// inputs that determine the bed); on a miss it is inserted and settled with checkpoints every
// dem.checkpoint_every steps in DIR/checkpoint.bed (SIGINT/SIGTERM: checkpoint, then stop; continue
// with --resume), VTK snapshots in DIR/vtk/, then stored in the cache. Outputs in DIR: bed_report.json,
// stress_profile.csv, sigma_v.gp/.png/.svg, vtk/bed_final.vtk, scene.toml.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <sstream>

#include "cli/commands.h"
#include "cli/cycle_report.h"
#include "cli/plot.h"
#include "common/error.h"
#include "common/output.h"
#include "common/scene.h"
#include "common/text.h"
#include "dem_reference/bed_io.h"
#include "dem_reference/bed_prepare.h"
#include "dem_reference/dem_cycle.h"
#include "dem_reference/liggghts_deck.h"
#include "dem_reference/probe_run.h"

namespace burrow::cli {
namespace {

namespace fs = std::filesystem;
using namespace burrow::dem;

volatile std::sig_atomic_t g_dem_stop = 0;

struct DemArgs {
  std::string scene, out = "out/dem", json, cache_dir;
  std::vector<std::string> sets, params;
  int threads = -1;
  bool resume = false, no_cache = false, no_plots = false;
  std::string stage = "bed";  // the last stage to run: bed, ip, cycle
};

// everything the stages share
struct DemContext {
  const DemArgs& args;
  LoadedScene loaded;
  BedSetup setup;
  int threads = 0;
  std::string cache_file;  // "" when the cache is off
  bool quiet = false;      // stdout carries the JSON
  Bed bed;
  std::string bed_source;  // "settled", "resumed", "cache"
  BedMeasurement meas;
  nlohmann::json summary;
  std::string status = "ok";
  std::string cycle_status;  // the cycle's own status ("ok", "anchor_slip", ...) when it ran
  bool cycle_ran = false;    // the cycle stage ran (summary.json is written, also on a failure)
  std::string report;  // the stdout table
  double wall_time = 0.0;
  // the installed probe (after the ip stage): where it is, its model and the IP's forces
  ProbeDimensions dims;
  ProbePose pose;
  std::unique_ptr<DemModel> probe_model;
  IpResult ip;
  std::int64_t probe_steps = 0;  // [steps] after the bed
};

std::string CacheDir(const DemArgs& a) {
  if (!a.cache_dir.empty()) return a.cache_dir;
  if (const char* e = std::getenv("BURROW_CACHE_DIR"); e && *e) return e;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/burrow/beds";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/burrow/beds";
  return a.out + "/.cache";
}

std::string ResumeHint(const DemArgs& a) {
  std::string cmd = "burrow dem " + a.scene;
  for (const auto& p : a.params) cmd += " --params " + p;
  for (const auto& s : a.sets) cmd += " --set " + s;
  return cmd + " --out " + a.out + " --resume";
}

// ---- stage: bed -------------------------------------------------------------------------------

// prepares (or loads) the bed; false when the run cannot continue
bool BedStage(DemContext& c) {
  const DemArgs& a = c.args;
  const std::string ckpt = a.out + "/checkpoint.bed";
  auto t0 = std::chrono::steady_clock::now();
  std::string why;
  bool have = false;
  if (a.resume) {
    if (!LoadBedFile(ckpt, BedFileKind::kCheckpoint, c.setup, &c.bed, &why))
      throw InputError("dem --resume: cannot continue from " + ckpt + ": " + why);
    std::fprintf(stderr, "dem: resuming from %s (phase %d, %lld steps done)\n", ckpt.c_str(), c.bed.phase,
                 static_cast<long long>(c.bed.steps[0] + c.bed.steps[1]));
    c.bed_source = "resumed";
  } else if (!c.cache_file.empty()) {
    if (LoadBedFile(c.cache_file, BedFileKind::kSettledBed, c.setup, &c.bed, &why)) {
      have = true;
      c.bed_source = "cache";
      std::fprintf(stderr, "dem: bed loaded from the cache %s: settling skipped\n", c.cache_file.c_str());
    } else if (fs::exists(c.cache_file)) {
      std::fprintf(stderr, "dem: cache file %s ignored (%s); settling the bed again\n", c.cache_file.c_str(),
                   why.c_str());
    }
  }
  EnsureDirectory(a.out);
  EnsureDirectory(a.out + "/vtk");
  const std::string title = "burrow dem bed, " + a.scene + ", g = " + FormatValue(c.loaded.scene.gravity.g) + " m/s2";
  if (!have) {
    if (c.bed_source.empty()) c.bed_source = "settled";
    std::fprintf(stderr, "dem: settling %d particles in %zu PRM zones (dt %.3g s, speed cap %.3g m/s, %d threads)\n",
                 c.setup.total_particles(), c.setup.zones.size(), PhaseModel(c.setup, 1).dt, c.setup.speed_cap,
                 c.threads);
    DemWorkspace ws;
    BedControl ctl;
    ctl.threads = c.threads;
    ctl.checkpoint_every = c.loaded.scene.dem.checkpoint_every;
    ctl.checkpoint = [&](const Bed& b) { SaveBedFile(ckpt, b, BedFileKind::kCheckpoint, c.setup); };
    ctl.snapshot_every = c.loaded.scene.dem.vtk_every;
    ctl.snapshot = [&](const Bed& b) {
      char name[64];
      std::snprintf(name, sizeof name, "/vtk/bed_%09lld.vtk", static_cast<long long>(b.steps[0] + b.steps[1]));
      WriteFileAtomic(a.out + name, BedToVtk(b, title));
    };
    double last = -10.0;
    auto start = std::chrono::steady_clock::now();
    ctl.progress = [&](const Bed& b) {
      double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (t - last < 2.0) return;
      last = t;
      std::fprintf(stderr, "dem: bed phase %d (friction %.3g), %lld steps, KE ratio %.3g (stop < %.3g), %.0f s\n",
                   std::min(b.phase, 2), b.phase == 1 ? c.setup.settle_friction : c.setup.friction,
                   static_cast<long long>(b.steps[0] + b.steps[1]), b.ke_ratio, c.setup.ke_ratio_stop, t);
    };
    ctl.stop = [] { return g_dem_stop != 0; };
    g_dem_stop = 0;
    std::signal(SIGINT, [](int) { g_dem_stop = 1; });
    std::signal(SIGTERM, [](int) { g_dem_stop = 1; });
    BedRun run = PrepareBed(c.setup, c.bed, ws, ctl);
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    if (run.status == BedStatus::kInterrupted) {
      std::fprintf(stderr, "dem: interrupted (%s); checkpoint %s\ndem: continue with: %s\n", run.message.c_str(),
                   ckpt.c_str(), ResumeHint(a).c_str());
      std::exit(130);
    }
    if (run.status == BedStatus::kFailed)
      throw NumericalError("dem bed: " + run.message + "; state at the failure in " + ckpt);
    if (run.status == BedStatus::kNotSettled) {
      c.status = "not_settled";
      std::fprintf(stderr, "dem: warning: %s; reporting the unsettled bed (checkpoint %s)\n", run.message.c_str(),
                   ckpt.c_str());
    } else {
      if (!c.cache_file.empty()) {
        try {
          EnsureDirectory(fs::path(c.cache_file).parent_path().string());
          SaveBedFile(c.cache_file, c.bed, BedFileKind::kSettledBed, c.setup);
          std::fprintf(stderr, "dem: settled bed stored in the cache %s\n", c.cache_file.c_str());
        } catch (const InputError& e) {
          std::fprintf(stderr, "dem: warning: bed not cached: %s\n", e.what());
        }
      }
      std::error_code ec;
      fs::remove(ckpt, ec);  // the settled bed supersedes it
    }
  }
  WriteFileAtomic(a.out + "/vtk/bed_final.vtk", BedToVtk(c.bed, title));
  c.meas = MeasureSettledBed(c.setup, c.bed.state);
  c.wall_time += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (c.status == "ok" && std::abs(c.meas.porosity - c.setup.target_porosity) > c.setup.porosity_tolerance)
    c.status = "porosity_off_target";

  // the report
  const BedSetup& su = c.setup;
  const BedMeasurement& m = c.meas;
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
  c.summary["bed"] = {
      {"status", c.status},
      {"source", c.bed_source},
      {"key", KeyHex(su.key)},
      {"cache_file", c.cache_file},
      {"particles", c.bed.state.size()},
      {"zones", zones},
      {"chamber_radius", su.chamber_radius},
      {"bed_height_nominal", su.bed_height},
      {"dt", m2.dt},
      {"rayleigh_time", m2.rayleigh_time},
      {"speed_cap", su.speed_cap},
      {"settle",
       {{"settle_friction", su.settle_friction},
        {"friction", su.friction},
        {"ke_ratio_stop", su.ke_ratio_stop},
        {"ke_ratio", c.bed.ke_ratio},
        {"settled", {c.bed.settled[0], c.bed.settled[1]}},
        {"steps", {c.bed.steps[0], c.bed.steps[1]}},
        {"wall_time_s", {c.bed.wall_time[0], c.bed.wall_time[1]}},
        {"simulated_time_s", c.bed.state.time},
        {"rebuilds", c.bed.rebuilds}}},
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
                   {"static_estimate", su.static_overlap_estimate}, {"max_while_settling", c.bed.max_overlap_ratio}}},
      {"profile", profile}};

  std::ostringstream r;
  const auto& sc = c.loaded.scene;
  r << "burrow dem: bed of " << a.scene << " at N = " << FormatValue(sc.gravity.N) << " (g = "
    << FormatNumber("%.4g", sc.gravity.g) << " m/s2): " << c.status << "\n";
  if (c.bed_source == "cache") r << "  source             cache " << c.cache_file << " (settling skipped)\n";
  else
    r << "  source             " << c.bed_source << ": phase 1 (friction " << FormatValue(su.settle_friction) << ") "
      << c.bed.steps[0] << " steps, " << FormatNumber("%.1f", c.bed.wall_time[0]) << " s; phase 2 (friction "
      << FormatValue(su.friction) << ") " << c.bed.steps[1] << " steps, " << FormatNumber("%.1f", c.bed.wall_time[1])
      << " s; simulated " << FormatNumber("%.3g", c.bed.state.time) << " s\n";
  r << "  particles          " << c.bed.state.size() << " in " << su.zones.size() << " PRM zones:";
  for (const auto& z : su.zones)
    r << " " << z.count << " x " << FormatNumber("%.3g", z.d_min * 1e3) << "-" << FormatNumber("%.3g", z.d_max * 1e3) << " mm";
  r << "\n  chamber            R_c " << FormatNumber("%.4g", su.chamber_radius) << " m, nominal bed height "
    << FormatNumber("%.4g", su.bed_height) << " m\n";
  r << "  time step          " << FormatNumber("%.3g", m2.dt) << " s (" << FormatValue(sc.dem.time_step_safety)
    << " x Rayleigh time " << FormatNumber("%.3g", m2.rayleigh_time) << " s)\n";
  r << "  porosity (core)    " << FormatNumber("%.4f", m.porosity) << " (target " << FormatValue(su.target_porosity)
    << " +- " << FormatValue(su.porosity_tolerance) << "); by zone";
  for (double n : m.zone_porosity) r << " " << (n >= 0 ? FormatNumber("%.4f", n) : std::string("-"));
  r << "; whole cross-section " << FormatNumber("%.4f", m.porosity_section);
  r << "\n  bulk density       " << FormatNumber("%.1f", m.bulk_density) << " kg/m3, surface " << FormatNumber("%.4g", m.surface_height)
    << " m (highest grain top " << FormatNumber("%.4g", m.top_height) << " m)\n";
  r << "  coordination       " << FormatNumber("%.3f", m.coordination) << " (core " << FormatNumber("%.3f", m.coordination_core)
    << ", rattlers " << FormatNumber("%.1f", 100 * m.rattler_fraction) << "%)\n";
  r << "  K0                 " << FormatNumber("%.3f", m.K0) << " (contact stress tensor, core, 0.25-0.75 h); wall/plane "
    << FormatNumber("%.3f", m.K0_wall) << "\n";
  r << "  sigma_v/rho_b g z  " << FormatNumber("%.3f", m.stress_ratio_min) << " - " << FormatNumber("%.3f", m.stress_ratio_max)
    << " (0.25-0.75 h)\n";
  r << "  overlap            mean " << FormatNumber("%.3g", 100 * m.mean_overlap_ratio) << "%, max "
    << FormatNumber("%.3g", 100 * m.max_overlap_ratio) << "% of the radius (estimate " << FormatNumber("%.3g", 100 * su.static_overlap_estimate)
    << "%)\n\n";
  r << "  z [m]    depth [m] sigma_v,plane sigma_v,tensor sigma_h,tensor sigma_r,wall rho_b g z  [Pa]\n";
  for (const auto& lv : m.levels)
    r << "  " << FormatNumber("%-8.4f", lv.z) << " " << FormatNumber("%-9.4f", lv.depth) << " " << FormatNumber("%13.4g", lv.sigma_v_plane) << " "
      << FormatNumber("%14.4g", lv.sigma_v) << " " << FormatNumber("%14.4g", lv.sigma_h) << " " << FormatNumber("%12.4g", lv.sigma_r_wall) << " "
      << FormatNumber("%11.4g", lv.rho_b_g_depth) << "\n";
  c.report += r.str();

  // files of this stage
  std::ostringstream csv;
  csv << "z_m,depth_m,sigma_v_plane_Pa,sigma_v_weight_Pa,sigma_v_tensor_Pa,sigma_h_tensor_Pa,sigma_r_wall_Pa,"
         "rho_b_g_depth_Pa\n";
  for (const auto& lv : m.levels)
    csv << FormatValue(lv.z) << ',' << FormatValue(lv.depth) << ',' << FormatValue(lv.sigma_v_plane) << ','
        << FormatValue(lv.sigma_v_weight) << ',' << FormatValue(lv.sigma_v) << ',' << FormatValue(lv.sigma_h) << ','
        << FormatValue(lv.sigma_r_wall) << ',' << FormatValue(lv.rho_b_g_depth) << '\n';
  WriteFileAtomic(a.out + "/stress_profile.csv", csv.str());
  if (!a.no_plots) {
    std::string why_plot;
    bool ok = Plot(a.out, {"sigma_v", "Vertical stress in the settled bed, N = " + FormatValue(sc.gravity.N),
                           "stress [Pa]", "depth [m]",
                           {{"sigma_v (contacts crossing z)", "stress_profile.csv", "3:2", "linespoints pt 7"},
                            {"sigma_v (stress tensor, core)", "stress_profile.csv", "5:2", "linespoints pt 5"},
                            {"sigma_h (stress tensor, core)", "stress_profile.csv", "6:2", "linespoints pt 4"},
                            {"rho_b g z", "stress_profile.csv", "8:2", "lines dt 2"}},
                           false, false, "set yrange [*:*] reverse"},
                   &why_plot);
    if (!ok) std::fprintf(stderr, "burrow: warning: figures skipped: %s\n", why_plot.c_str());
  }
  return true;
}


// ---- stage: ip (initial penetration) ----------------------------------------------------------
// The closed probe (probe.* keys, not scaled by dem.chamber_scale) is pushed down the chamber's axis
// at ip.velocity from 1 mm above the settled bed's surface until its cone point is ip.depth below
// it (depths from the bed's mean surface height). Q_T: the grains' vertical force on the cone and the tip cylinder (and the neck); Q_S: on the
// shaft (its side and its bottom shoulder). The probe's friction is probe.friction (mu_p).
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
      "ip.depth",          "dem.probe_stiffness_scale", "dem.max_overlap", "dem.settle_max_steps",
      "dem.freeze_distance", "dem.freeze_velocity"};  // the settling around the probe freezes the far field
  return keys;
}

bool WishedInPlaceStage(DemContext& c, double z_end) {
  const Scene& sc = c.loaded.scene;
  auto t0 = std::chrono::steady_clock::now();
  const int before = c.bed.state.size();
  c.pose = ClosedPose(c.dims, z_end);
  c.ip = IpResult{sc.ip.depth, 0.0, 0.0};
  const BedSetup inst = DerivedSetup(c.setup, sc, "wished_in_place/1", InstallInputKeys());
  const std::string cache =
      c.cache_file.empty() ? "" : (fs::path(c.cache_file).parent_path() / (KeyHex(inst.key) + ".installed")).string();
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
    c.bed = std::move(cached);
    install["source"] = "cache " + cache + ".bed";
    std::fprintf(stderr, "  wished in place: installed state loaded from the cache %s.bed\n", cache.c_str());
  } else {
    if (!cache.empty() && fs::exists(cache + ".bed"))
      std::fprintf(stderr, "  wished in place: cache file %s.bed ignored (%s)\n", cache.c_str(), why.c_str());
    std::fprintf(stderr, "  wished in place: settling the bed around the probe ...\n");
    DemWorkspace ws;
    WishedInPlace w = InstallProbeInPlace(*c.probe_model, c.bed.state, ws, c.dims, c.pose, sc.dem.settle_ke_ratio,
                                          sc.dem.settle_max_steps, c.threads);
    double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    install = {{"method", "wished_in_place"}, {"removed_grains", w.removed}, {"grains_before", before},
               {"settle_steps", w.steps}, {"ke_ratio", w.ke_ratio}, {"settled", w.settled},
               {"wall_time_s", wall}, {"depth", sc.ip.depth}, {"source", "settled"}};
    if (w.status != "ok") {
      c.summary["install"] = install;
      c.status = "dem_failure";
      c.summary["message"] = "wished-in-place settling stopped: " + w.status;
      return false;
    }
    if (!cache.empty() && w.settled) {
      try {
        SaveBedFile(cache + ".bed", c.bed, BedFileKind::kSettledBed, inst);
        WriteFileAtomic(cache + ".json", install.dump(1) + "\n");
      } catch (const std::exception& e) {
        std::fprintf(stderr, "dem: warning: installed state not cached: %s\n", e.what());
      }
    }
  }
  const std::int64_t steps = install.value("settle_steps", std::int64_t(0));
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  c.wall_time += wall;
  if (install["source"] == "settled") c.probe_steps += steps;
  c.summary["install"] = install;
  std::ostringstream rep;
  rep << "\nProbe wished in place at " << FormatValue(sc.ip.depth) << " m: " << install.value("removed_grains", 0)
      << " of " << install.value("grains_before", 0) << " grains removed, settled in " << steps << " steps, KE ratio "
      << FormatNumber("%.3g", install.value("ke_ratio", 0.0))
      << (install.value("settled", false) ? "" : " (not settled: dem.settle_max_steps reached)")
      << (install["source"] == "settled" ? " (" + FormatNumber("%.1f", wall) + " s)" : " (from the cache)") << "\n";
  c.report += rep.str();
  return true;
}

bool IpStage(DemContext& c) {
  const Scene& sc = c.loaded.scene;
  const DemArgs& a = c.args;
  auto t0 = std::chrono::steady_clock::now();
  // grains stiffened by dem.probe_stiffness_scale, probe friction mu_p, overlap limit dem.max_overlap
  c.probe_model = std::make_unique<DemModel>(IpModel(sc, c.setup));
  const DemModel& model = *c.probe_model;
  DemState& st = c.bed.state;
  // the bed's surface: its mean height (solid volume / ((1 - n) area)), not the highest grain
  const double surface = c.meas.surface_height;
  c.dims = DimensionsOf(sc.probe);
  const ProbeDimensions& d = c.dims;
  const double z_start = surface + 1e-3, z_end = surface - sc.ip.depth;
  if (z_end < 2.0 * model.spec.r_max)
    throw InputError("ip.depth = " + FormatValue(sc.ip.depth) + " m: the settled bed is only " + FormatValue(surface) +
                     " m deep (dem.chamber_scale x chamber.height); the cone point must stay two grains above the floor");
  if (sc.ip.install == "wished_in_place" && a.stage != "ip") return WishedInPlaceStage(c, z_end);
  ProbePose pose = ClosedPose(d, z_start);
  ProbeRates rates;
  rates.v_cone = rates.v_shaft = -sc.ip.velocity;
  ProbeController probe(d, pose, rates, st.time);
  probe.StopAtConeHeight(z_end);
  const std::int64_t n_total = std::int64_t(std::ceil((z_start - z_end) / sc.ip.velocity / model.dt)) + 10;
  probe.RecordEvery(int(std::max<std::int64_t>(1, n_total / 400)));
  DemWorkspace ws;
  DemRunOptions o;
  o.threads = c.threads;
  o.probe = &probe;
  o.n_steps = 2000;
  st.forces_valid = false;
  st.contacts.valid = false;
  std::int64_t steps = 0;
  double frozen_steps = 0.0;  // [grain steps] far-field freezing (dem.freeze_distance)
  DemSummary r;
  while (steps < n_total) {
    r = DemAdvance(model, st, ws, o);
    steps += r.steps;
    frozen_steps += r.frozen_mean * double(r.steps);
    std::fprintf(stderr, "\r  ip: depth %.4f of %.4f m, %lld steps", z_start - 1e-3 - probe.pose().z_cone_point,
                 sc.ip.depth, (long long)steps);
    if (r.status != DemStatus::kOk || g_dem_stop) break;
  }
  std::fprintf(stderr, "\n");
  c.probe_steps += steps;
  const bool reached = probe.pose().z_cone_point <= z_end + 1e-12;
  if (g_dem_stop && !reached) {
    c.status = "interrupted";
  } else if (!reached) {
    c.status = "dem_failure";
    c.summary["message"] = "initial penetration stopped: " + r.BriefReport();
  }
  // Q_T and Q_S against the cone point's depth
  const int shaft = probe.Slot(ProbePartKind::Shaft);
  auto q = [&](const std::vector<PartLoad>& L, double& QT, double& QS) {
    QT = QS = 0.0;
    for (size_t p = 0; p < L.size(); ++p) (int(p) == shaft ? QS : QT) += L[p].fz;
  };
  std::ostringstream csv;
  csv << "depth_m,Q_T_N,Q_S_N,contacts\n";
  double QT_end = 0.0, QS_max = 0.0;
  for (const auto& smp : probe.samples()) {
    double QT, QS;
    q(smp.loads, QT, QS);
    int n = 0;
    for (const auto& l : smp.loads) n += l.contacts;
    double depth = surface - smp.pose.z_cone_point;
    csv << FormatValue(depth) << ',' << FormatValue(QT) << ',' << FormatValue(QS) << ',' << n << '\n';
    QS_max = std::max(QS_max, QS);
  }
  double QS_end;
  q(probe.last_loads(), QT_end, QS_end);
  QS_max = std::max(QS_max, QS_end);
  double W = 0.0;
  for (double w : probe.work()) W += w;
  c.pose = probe.pose();
  c.ip = IpResult{surface - probe.pose().z_cone_point, QT_end, QS_max};
  c.summary["install"] = {{"method", "ip"}};
  c.summary["ip"] = {{"depth", surface - probe.pose().z_cone_point}, {"Q_T_end", QT_end}, {"Q_S_max", QS_max},
                     {"work", W}, {"steps", steps}, {"surface_height", surface},
                     {"frozen_grains_mean", steps > 0 ? frozen_steps / double(steps) : 0.0}};
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  c.summary["ip"]["wall_time_s"] = wall;
  c.wall_time += wall;
  std::ostringstream rep;
  rep << "\nInitial penetration (DEM, " << st.size() << " grains, probe d_c " << FormatValue(sc.probe.cone_diameter)
      << " m at " << FormatValue(sc.ip.velocity) << " m/s)\n"
      << "  depth reached      " << FormatNumber("%.4f", surface - probe.pose().z_cone_point) << " m of "
      << FormatValue(sc.ip.depth) << " m (" << steps << " steps, " << FormatNumber("%.1f", wall) << " s)\n"
      << "  Q_T at the end     " << FormatNumber("%.4g", QT_end) << " N\n"
      << "  Q_S max            " << FormatNumber("%.4g", QS_max) << " N\n"
      << "  work               " << FormatNumber("%.4g", W) << " J\n";
  c.report += rep.str();
  WriteFileAtomic(a.out + "/ip.csv", csv.str());
  if (!a.no_plots) {
    std::string why;
    if (!Plot(a.out, {"ip", "Initial penetration (DEM), N = " + FormatValue(sc.gravity.N), "force [N]", "depth [m]",
                      {{"Q_T (cone + tip)", "ip.csv", "2:1", "lines"}, {"Q_S (shaft)", "ip.csv", "3:1", "lines"}},
                      false, false, "set yrange [*:*] reverse"},
              &why))
      std::fprintf(stderr, "burrow: warning: figures skipped: %s\n", why.c_str());
  }
  return c.status == "ok" || c.status == "porosity_off_target";
}

// ---- stage: cycle (the six stages, dem_reference/dem_cycle.h) ------------------------------------
// The constant-velocity expansion for F_S,r,peak runs on a copy of the installed state; then the
// stage machine runs the cycle on the state itself. Outputs: summary.json (the summary of
// docs/summary.md with engine "dem"), timeseries.csv (burrow run's columns), peak_test.csv,
// figures like the study's Fig. 4 and Fig. 7.
bool CycleStage(DemContext& c) {
  const Scene& sc = c.loaded.scene;
  const DemArgs& a = c.args;
  auto t0 = std::chrono::steady_clock::now();
  const DemModel& model = *c.probe_model;
  DemState& st = c.bed.state;
  const double surface = c.meas.surface_height;
  DemWorkspace ws;

  // F_S,r,peak: constant radial velocity cycle.peak_velocity to ER_S = dem.peak_expansion
  std::fprintf(stderr, "  cycle: constant-velocity shaft expansion for F_S,r,peak ...\n");
  DemState copy = st;
  ShaftPeakTest peak = RunShaftPeakTest(model, copy, ws, c.dims, c.pose, sc.cycle.peak_velocity,
                                        sc.dem.peak_expansion, sc.dem.load_filter_time, c.threads);
  c.probe_steps += peak.steps;
  std::ostringstream pcsv;
  pcsv << "ER_S,F_S_r_N\n";
  for (size_t i = 0; i < peak.ER.size(); ++i) pcsv << FormatValue(peak.ER[i]) << ',' << FormatValue(peak.F_S_r[i]) << '\n';
  WriteFileAtomic(a.out + "/peak_test.csv", pcsv.str());
  c.summary["peak_test"] = {{"F_S_r_peak", peak.F_peak}, {"ER_at_peak", peak.ER_at_peak},
                            {"velocity", sc.cycle.peak_velocity}, {"ER_end", sc.dem.peak_expansion},
                            {"steps", peak.steps}, {"status", peak.status}, {"ER_reached", peak.ER_end}};
  if (peak.status == "overlap_limit")
    c.report += "\nwarning: the constant-velocity expansion reached the overlap limit at ER_S " + FormatNumber("%.3f", peak.ER_end) +
                " before its force was steady; F_S,r,peak is the largest force before it\n";
  else if (peak.status != "ok") {
    c.status = "dem_failure";
    c.summary["message"] = "constant-velocity shaft expansion stopped: " + peak.status;
    return false;
  }

  DemCycleSetup cs;
  cs.dims = c.dims, cs.pose0 = c.pose, cs.pose0.x_cone = 0.0;
  cs.cycle = sc.cycle;
  cs.probe_friction = sc.probe.friction, cs.soil_friction = sc.soil.friction;
  cs.shaft_mass = sc.probe.density * M_PI * c.dims.shaft_radius * c.dims.shaft_radius * c.dims.shaft_length;
  cs.tip_mass = sc.probe.density * M_PI * c.dims.cone_radius * c.dims.cone_radius * c.dims.tip_length;
  cs.servo_damping = sc.dem.servo_damping;
  cs.last_stage = a.stage == "se" ? Stage::SE : Stage::TAC;  // --stage se: the shaft expansion at depth only
  cs.filter_time = sc.dem.load_filter_time;
  cs.F_S_r_peak = peak.F_peak;
  cs.Q_S_max_ip = c.ip.Q_S_max;
  cs.max_stage_time = sc.dem.max_stage_time;
  cs.record_every = sc.dem.record_every;
  DemCycleMachine m(cs, surface, st.time);
  DemRunOptions o;
  o.threads = c.threads;
  o.probe = &m;
  o.n_steps = 2000;
  st.forces_valid = false;
  st.contacts.valid = false;
  std::int64_t steps = 0;
  const double t_cycle0 = st.time;
  DemSummary r;
  while (!m.finished()) {
    r = DemAdvance(model, st, ws, o);
    steps += r.steps;
    const ProbePose& p = m.probe().pose();
    std::fprintf(stderr, "\r  cycle: %-3s inc %2d  t %.4f s  ER_S %.3f  ER_T %.3f  tip %.2f cm  %lld steps   ",
                 StageName(m.stage()), m.increment(), st.time - t_cycle0,
                 p.u_S / c.dims.shaft_radius, p.u_T / c.dims.cone_radius, 100 * m.tip_advance(), (long long)steps);
    if ((r.status != DemStatus::kOk && r.status != DemStatus::kStoppedByObserver) || g_dem_stop) break;
  }
  std::fprintf(stderr, "\n");
  c.probe_steps += steps;
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  c.wall_time += wall;

  c.cycle_ran = true;
  RunSummary out;
  out.engine = "dem";
  out.gravity = sc.gravity;
  out.status = m.status(), out.message = m.message();
  if (!m.finished()) {
    out.status = g_dem_stop ? RunStatus::Interrupted : RunStatus::DemFailure;
    out.message = g_dem_stop ? "interrupted (SIGINT/SIGTERM) in " + std::string(StageName(m.stage()))
                             : "the DEM stopped in " + std::string(StageName(m.stage())) + ": " + r.BriefReport() +
                                   "; largest overlaps / radius: " + OverlapReport(st, m.probe().parts());
  }
  out.ip = c.ip;
  out.F_S_r_peak = peak.F_peak, out.F_S_r_target = m.F_S_r_target(), out.F_Tcyl_r_target = m.F_Tcyl_r_target();
  out.stages = m.stages();
  const bool through_tac = !m.stages().empty() && m.stages().back().stage == Stage::TAC;
  out.cycles_completed = m.finished() && m.status() == RunStatus::Ok && through_tac ? 1 : 0;
  out.advance_per_cycle = out.cycles_completed ? m.shaft_advance() : 0.0;
  out.depth_reached = surface - m.probe().pose().z_cone_point;
  out.work = m.works();
  out.energy_per_m = m.shaft_advance() > 0 ? out.work.total() / m.shaft_advance() : 0.0;
  out.solver.wall_time_s = wall;
  out.solver.steps = steps;
  nlohmann::json j = ToJson(out);
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() == "ip" && c.summary.contains("ip")) {
      for (auto jt = it.value().begin(); jt != it.value().end(); ++jt) c.summary["ip"][jt.key()] = jt.value();
    } else if (it.key() != "solver") {
      c.summary[it.key()] = it.value();
    }
  }
  c.summary["cycle_solver"] = {{"wall_time_s", wall}, {"steps", steps}, {"time_step", model.dt},
                               {"simulated_time", st.time - t_cycle0}};
  if (out.status == RunStatus::DemFailure) c.status = "dem_failure";
  else if (out.status == RunStatus::Interrupted) c.status = "interrupted";
  else if (c.status == "ok" || c.status == "porosity_off_target") c.cycle_status = RunStatusName(out.status);

  std::ostringstream ts;
  ts << kTimeSeriesHeader;
  for (const auto& x : m.samples())
    ts << FormatValue(x.t) << ",1," << StageName(x.stage) << ',' << FormatValue(x.ER_S) << ',' << FormatValue(x.ER_T)
       << ',' << FormatValue(x.v_S) << ',' << FormatValue(x.v_T) << ',' << FormatValue(x.z_tip) << ','
       << FormatValue(x.z_shaft) << ',' << FormatValue(x.F_S_r) << ',' << FormatValue(x.F_Tcyl_r) << ','
       << FormatValue(x.Q_T) << ',' << FormatValue(x.Q_S) << ',' << FormatValue(x.F_x) << ',' << FormatValue(x.W_tot)
       << '\n';
  if (sc.dem.record_every > 0) WriteFileAtomic(a.out + "/timeseries.csv", ts.str());
  std::ostringstream rep;
  rep << "\nBurrowing cycle (DEM, " << st.size() << " grains, dt " << FormatNumber("%.3g", model.dt) << " s, " << steps
      << " steps, " << FormatNumber("%.1f", wall) << " s wall)\n"
      << StageTable(out) << "\n" << WorksText(out)
      << "F_S,r,peak = " << FormatNumber("%.4g", out.F_S_r_peak) << " N (constant " << FormatValue(sc.cycle.peak_velocity)
      << " m/s to ER_S " << FormatValue(sc.dem.peak_expansion) << "), F_S,r,target = " << FormatNumber("%.4g", out.F_S_r_target)
      << " N, F_Tcyl,r,target = " << FormatNumber("%.4g", out.F_Tcyl_r_target) << " N\n"
      << "advance " << FormatNumber("%.3f", 100 * m.shaft_advance()) << " cm, status " << out.status
      << (out.message.empty() ? "" : " (" + out.message + ")") << "\n";
  c.report += rep.str();
  if (!a.no_plots) {
    std::string why;
    const std::string N = FormatValue(sc.gravity.N);
    bool ok = Plot(a.out, {"peak_test", "Constant-velocity shaft expansion (DEM, cf. Fig. 7), N = " + N, "ER_S [-]",
                           "F_S,r [N]", {{"F_S,r", "peak_test.csv", "1:2", "lines"}}}, &why);
    if (ok && sc.dem.record_every > 0)
      ok = Plot(a.out, {"forces", "Characteristic forces (DEM, cf. Fig. 4a), N = " + N, "t [s]", "force [N]",
                        {{"F_S,r", "timeseries.csv", "1:10"}, {"F_Tcyl,r", "timeseries.csv", "1:11"},
                         {"Q_T", "timeseries.csv", "1:12"}}}, &why) &&
           Plot(a.out, {"displacements", "Tip and shaft depth (DEM, cf. Fig. 4b)", "t [s]", "depth [m]",
                        {{"cone point", "timeseries.csv", "1:8"}, {"shaft bottom", "timeseries.csv", "1:9"}}}, &why) &&
           Plot(a.out, {"expansion", "Expansion ratios (DEM, cf. Fig. 4c)", "t [s]", "ER [-]",
                        {{"ER_S", "timeseries.csv", "1:4"}, {"ER_T", "timeseries.csv", "1:5"}}}, &why);
    if (!ok) std::fprintf(stderr, "burrow: warning: figures skipped: %s\n", why.c_str());
  }
  return out.status == RunStatus::Ok;
}

struct Stage {
  const char* name;
  std::function<bool(DemContext&)> run;
};

// the stages in order; the probe (IP) and the cycle follow the bed in later issues
const std::vector<Stage>& Stages() {
  static const std::vector<Stage> stages = {{"bed", BedStage}, {"ip", IpStage}, {"cycle", CycleStage}};
  return stages;
}

}  // namespace

void AddDemCommand(CLI::App& app) {
  auto a = std::make_shared<DemArgs>();
  auto* cmd = app.add_subcommand("dem", "The scene with the DEM reference solver (today: bed preparation and report)");
  cmd->footer(
      "Examples:\n"
      "  burrow dem scenes/dem_bed.toml --out out/dem_bed\n"
      "  burrow dem scenes/dem_bed.toml --set gravity.N=1/6 --out out/dem_moon --json -\n"
      "  (Ctrl-C writes a checkpoint; continue with the same command and --resume)\n"
      "The settled bed is cached (default $XDG_CACHE_HOME/burrow/beds or ~/.cache/burrow/beds; --cache-dir,\n"
      "BURROW_CACHE_DIR) under a key of exactly the inputs that determine it (docs/dem.md).");
  cmd->add_option("SCENE", a->scene, "scene file (TOML)")->required();
  cmd->add_option("--params", a->params, "parameter file(s) applied after the scene, before --set");
  cmd->add_option("--set", a->sets, "override a scene key: KEY=VALUE (repeatable)");
  cmd->add_option("--out", a->out, "output folder (default out/dem)");
  cmd->add_option("--json", a->json, "summary JSON file ('-' for stdout)");
  cmd->add_option("--threads", a->threads, "OpenMP threads (default dem.threads; 0 = all)")->check(CLI::Range(0, 1024));
  cmd->add_flag("--resume", a->resume, "continue from DIR/checkpoint.bed");
  cmd->add_option("--cache-dir", a->cache_dir, "settled-bed cache folder");
  cmd->add_flag("--no-cache", a->no_cache, "neither read nor write the bed cache");
  cmd->add_flag("--no-plots", a->no_plots, "do not render figures");
  cmd->add_option("--stage", a->stage, "last stage to run: bed (prepare and report the bed), ip (then the "
                                       "initial penetration to ip.depth, or the probe wished in place), se (then the shaft expansion at depth: "
                                       "the constant-velocity peak test and SE's force increments), cycle (one burrowing cycle)")
      ->check(CLI::IsMember({"bed", "ip", "se", "cycle"}));
  cmd->callback([a]() {
    // everything that can be wrong with the input is checked before anything is written
    DemContext c{*a, LoadSceneWithParams(a->scene, a->params, a->sets), {}};
    c.setup = MakeBedSetup(c.loaded.scene);
    c.threads = a->threads >= 0 ? a->threads : c.loaded.scene.dem.threads;
    c.quiet = a->json == "-";
    if (!a->no_cache) c.cache_file = CacheDir(*a) + "/" + KeyHex(c.setup.key) + ".bed";
    if (a->stage != "bed" && c.loaded.scene.ip.depth > 0.9 * c.setup.bed_height)
      throw InputError("ip.depth = " + FormatValue(c.loaded.scene.ip.depth) + " m: the DEM bed is " +
                       FormatValue(c.setup.bed_height) + " m high (dem.chamber_scale x chamber.height); "
                       "use ip.depth <= 0.9 x the bed height");
    if (!a->resume && fs::exists(a->out + "/checkpoint.bed"))
      throw InputError("dem: " + a->out + "/checkpoint.bed exists (an interrupted run): continue it with --resume, "
                       "or remove it, or use another --out");
    if (a->resume && !fs::exists(a->out + "/checkpoint.bed"))
      throw InputError("dem --resume: no checkpoint " + a->out + "/checkpoint.bed to continue");

    const Scene& s = c.loaded.scene;
    c.summary = {{"engine", "dem"},
                 {"gravity", {{"g", s.gravity.g}, {"N", s.gravity.N}}},
                 {"status", "ok"},
                 {"stages", nlohmann::json::array()}};
    nlohmann::json done = nlohmann::json::array();
    for (const auto& st : Stages()) {
      bool go_on = st.run(c);
      done.push_back(st.name);
      if (!go_on || a->stage == st.name || (a->stage == "se" && st.name == "cycle")) break;
    }
    // a cycle that ran to a criterion-based end reports its own status ("ok", "anchor_slip", ...)
    c.summary["status"] = c.cycle_status.empty() || c.status != "ok" ? c.status : c.cycle_status;
    c.summary["solver"] = {{"wall_time_s", c.wall_time},
                           {"threads", c.threads},
                           {"stages_run", done},
                           {"particles", c.bed.state.size()},
                           {"steps", c.bed.steps[0] + c.bed.steps[1]},
                           {"probe_steps", c.probe_steps}};
    WriteFileAtomic(a->out + "/scene.toml", SceneToToml(c.loaded));
    WriteFileAtomic(a->out + "/bed_report.json", c.summary.dump(2) + "\n");
    if (c.cycle_ran) WriteFileAtomic(a->out + "/summary.json", c.summary.dump(2) + "\n");
    if (!a->json.empty()) WriteJson(c.summary, a->json);
    if (c.quiet) std::fputs(c.report.c_str(), stderr);
    else std::fputs(c.report.c_str(), stdout);
    // the outputs above are complete and say where it stopped; the exit code says it failed
    if (c.status == "dem_failure")
      throw NumericalError(c.summary.value("message", std::string("the DEM run failed")) +
                           " (stiffer grains: raise dem.stiffness_scale; or a smaller dem.time_step_safety)");
  });
}

}  // namespace burrow::cli
