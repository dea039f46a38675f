// burrow bench: run time against error of the ROM's cycle for a range of CVODES tolerances, each
// error taken against a tight-tolerance solution of the same scene (a work-precision study).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <sstream>

#include "calibration/quantities.h"
#include "cli/commands.h"
#include "cli/plot.h"
#include "common/error.h"
#include "common/output.h"
#include "common/scene.h"
#include "rom/cycle.h"
#include "study/rom_vs_dem.h"

namespace burrow::cli {
namespace {

// the errors of the tolerance study, in this order (F_S,r,target comes from the anchor curve alone;
// F_Tcyl,r,target = (Q_S + Q_T,end) / mu carries the tip advance of TPO)
const std::vector<std::string>& ToleranceQuantities() {
  static const std::vector<std::string> q = {"W_tot",          "advance_per_cycle", "ER_S_after_SE",
                                             "v_S_r_mean_SE", "v_S_r_mean_TPO",   "F_Tcyl_r_target"};
  return q;
}

// the run's value of each ToleranceQuantities() entry; NaN where the run does not have it
std::vector<double> Extract(const RunSummary& r) {
  std::vector<double> v;
  for (const auto& name : ToleranceQuantities())
    v.push_back(calibration::ObservableNamed(name).Value(r).value_or(std::numeric_limits<double>::quiet_NaN()));
  return v;
}

void WriteWorkPrecision(const std::string& dir, const study::WorkPrecision& wp, const std::string& reference) {
  EnsureDirectory(dir);
  for (const auto& f : study::WorkPrecisionFiles(wp)) WriteFileAtomic(dir + "/" + f.name, f.content);
  std::string why;
  if (!Plot(dir, study::WorkPrecisionFigure(reference), &why))
    std::fprintf(stderr, "burrow: warning: figure skipped: %s\n", why.c_str());
}

double Rel(double a, double ref) { return std::abs(a - ref) / std::max(std::abs(ref), 1e-300); }

}  // namespace

void AddBenchCommand(CLI::App& app) {
  struct Args {
    std::string scene = "scenes/paper.toml", out;
    std::string reference;
    std::vector<std::string> params, sets, against_dem, variants;
    int repeats = 7;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("bench", "Run time against error of the ROM cycle over CVODES tolerances");
  cmd->footer(
      "For rtol = 1e-3 .. 1e-9 runs the scene's cycle `--repeats` times, reports the median wall time\n"
      "per run and the relative error of W_tot, the advance, ER_S after SE, the SE and TPO shaft\n"
      "velocities and F_Tcyl,r,target against a tight solution (rtol = 1e-11, absolute tolerances\n"
      "1e-14 m and 1e-10 m/s). Example:\n"
      "  burrow bench --params data/calibrated/wang2024.toml --out out/bench\n"
      "With --against-dem DIR...: the ROM against DEM results instead (DIR from burrow dem --stage cycle,\n"
      "e.g. data/dem/N1): the ROM runs each DIR's scene.toml (--params, --set applied) --repeats times;\n"
      "table of each quantity, DEM and ROM value, the ROM's error, run times and speed-up\n"
      "(stdout; --out DIR: dem_comparison.md, dem_comparison.csv). Example:\n"
      "  burrow bench --against-dem data/dem/N1_6 data/dem/N1 data/dem/N15 --out out/rom_vs_dem\n"
      "With --against-dem DIR... --reference REF: the work-precision study across engines: each DEM DIR\n"
      "(e.g. the same scene at other resolutions) and the ROM on REF's scene (its defaults and each\n"
      "--variant parameter file, at rtol 1e-3, 1e-5, 1e-7) against the DEM run REF: run time and the\n"
      "relative errors of F_S,r,target, ER_S and v_S,r in SE, F_Tcyl,r,target and W_SE, the\n"
      "Pareto front (--out DIR: engines_work_precision.md, .csv, engines_pareto.csv and a log-log figure).\n"
      "  burrow bench --against-dem data/dem/wp/* --reference data/dem/wp/ps0.64 \\\n"
      "    --variant data/calibrated/dem_cycle.toml --out bench/results/engines");
  cmd->add_option("--scene", a->scene, "scene file (default scenes/paper.toml)");
  cmd->add_option("--params", a->params, "parameter file(s)");
  cmd->add_option("--set", a->sets, "override a scene key: KEY=VALUE");
  cmd->add_option("--repeats", a->repeats, "runs per tolerance (median taken; default 7)")->check(CLI::Range(1, 1000));
  cmd->add_option("--out", a->out, "output folder: work_precision.csv and a figure");
  cmd->add_option("--against-dem", a->against_dem, "DEM result folders (burrow dem --stage cycle): ROM against DEM");
  cmd->add_option("--reference", a->reference, "with --against-dem: the DEM folder the work-precision study measures errors against");
  cmd->add_option("--variant", a->variants, "with --reference: a ROM parameter file to time and measure besides the defaults (repeatable)");
  cmd->callback([a]() {
    if (!a->reference.empty() || !a->variants.empty()) {
      if (a->against_dem.empty()) throw InputError("--reference and --variant need --against-dem DIR...");
      if (a->reference.empty()) throw InputError("--variant needs --reference DIR (the DEM run errors are taken against)");
      if (!a->params.empty() || !a->sets.empty())
        throw InputError("--reference: --params and --set do not apply (the ROM runs the reference's scene; use --variant)");
      study::WorkPrecision wp = study::WorkPrecisionAcrossEngines(a->reference, a->against_dem, a->variants, a->repeats);
      std::printf("Work-precision across engines\n%s", wp.markdown.c_str());
      if (!a->out.empty()) WriteWorkPrecision(a->out, wp, a->reference);
      return;
    }
    if (!a->against_dem.empty()) {
      study::DemComparison c = study::CompareWithDem(a->against_dem, a->params, a->sets, a->repeats);
      std::printf("ROM against DEM (ROM error = (ROM - DEM) / |DEM|)\n%s", c.markdown.c_str());
      if (!a->out.empty()) {
        EnsureDirectory(a->out);
        WriteFileAtomic(a->out + "/dem_comparison.csv", c.csv);
        WriteFileAtomic(a->out + "/dem_comparison.md", "# ROM against DEM\n" + c.markdown);
      }
      return;
    }
    LoadedScene l = LoadSceneWithParams(a->scene, a->params, a->sets);
    // the reference is tight in the absolute tolerances too: at the default 1e-6 m/s the velocity
    // error would not shrink with rtol
    rom::CycleOptions ref_opt;
    ref_opt.rtol = 1e-11;
    ref_opt.atol_length = 1e-14;
    ref_opt.atol_velocity = 1e-10;
    RunSummary ref_run = rom::RunCycles(l.scene, ref_opt);
    if (ref_run.status != RunStatus::Ok)
      throw InputError("bench: the reference run (rtol 1e-11) did not complete: " + std::string(RunStatusName(ref_run.status)) + " " + ref_run.message);
    const std::vector<double> ref = Extract(ref_run);
    std::ostringstream csv;
    csv << "rtol,median_ms,steps,rhs_evals,err_W_tot,err_advance,err_ER_S_SE,err_v_SE,err_v_TPO,err_F_T_target,"
           "max_err\n";
    std::printf("scene %s at N = %g; reference rtol = 1e-11, atol 1e-14 m, 1e-10 m/s (W_tot %.6g J, advance %.6g m)\n",
                l.path.c_str(), l.scene.gravity.N, ref[0], ref[1]);
    std::printf("%8s %10s %7s %10s %10s %10s %10s %10s %10s\n", "rtol", "median[ms]", "steps", "err W_tot", "err adv",
                "err ER_S", "err v_SE", "err v_TPO", "err F_T,tg");
    for (double rtol : {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9}) {
      rom::CycleOptions o;
      o.rtol = rtol;
      std::vector<double> times;
      RunSummary r;
      for (int i = 0; i < a->repeats; ++i) {
        auto t0 = std::chrono::steady_clock::now();
        r = rom::RunCycles(l.scene, o);
        times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
      double med = times[times.size() / 2] * 1e3;
      const std::vector<double> q = Extract(r);
      // a quantity the run does not have gives a NaN error, and then a NaN largest error
      double e[6], emax = 0.0;
      for (size_t k = 0; k < 6; ++k) {
        e[k] = Rel(q[k], ref[k]);
        emax = std::isnan(e[k]) || std::isnan(emax) ? std::numeric_limits<double>::quiet_NaN() : std::max(emax, e[k]);
      }
      std::printf("%8.0e %10.3f %7ld %10.2e %10.2e %10.2e %10.2e %10.2e %10.2e%s\n", rtol, med, r.solver.steps, e[0], e[1],
                  e[2], e[3], e[4], e[5], r.status == RunStatus::Ok ? "" : ("  " + std::string(RunStatusName(r.status))).c_str());
      csv << FormatValue(rtol) << ',' << FormatValue(med) << ',' << r.solver.steps << ',' << r.solver.rhs_evals;
      for (double x : e) csv << ',' << FormatValue(std::max(x, 1e-16));
      csv << ',' << FormatValue(std::max(emax, 1e-16)) << '\n';
    }
    if (!a->out.empty()) {
      EnsureDirectory(a->out);
      WriteFileAtomic(a->out + "/work_precision.csv", csv.str());
      std::string why;
      if (!Plot(a->out, {"work_precision", "ROM cycle: run time against error (ref. rtol 1e-11)", "median run time [ms]",
                         "relative error", {{"W_tot", "work_precision.csv", "2:5", "linespoints pt 7"},
                                            {"advance", "work_precision.csv", "2:6", "linespoints pt 5"},
                                            {"v_SE", "work_precision.csv", "2:8", "linespoints pt 9"},
                                            {"v_TPO", "work_precision.csv", "2:9", "linespoints pt 11"}},
                         false, true, "set key right top"},
                &why))
        std::fprintf(stderr, "burrow: warning: figure skipped: %s\n", why.c_str());
    }
  });
}

}  // namespace burrow::cli
