// burrow calibrate CALIB --out DIR: NLopt calibration of the ROM's parameters against reference
// data, with held-out validation. Writes the calibrated parameter file (loadable with --params),
// a report, the objective's history, the residuals before and after, the sensitivity analysis
// and figures. Ctrl-C (SIGINT, SIGTERM) stops at the next evaluation: the best point so far is
// written with status "interrupted" and the exit status is 130.
#include <chrono>
#include <cstdio>
#include <memory>
#include <sstream>

#include "calibration/calibrate.h"
#include "cli/commands.h"
#include "cli/interrupt.h"
#include "cli/plot.h"
#include "common/dataset.h"
#include "common/error.h"
#include "common/output.h"

namespace burrow::cli {
namespace {

std::string ResidualTable(const std::vector<calibration::Residual>& before, const std::vector<calibration::Residual>& after) {
  std::ostringstream t;
  t << "| quantity | N | published | model before | error before | model after | error after | within |\n"
       "|---|---|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < after.size(); ++i) {
    const auto& a = after[i];
    const auto& b = before[i];
    auto err = [](const calibration::Residual& r) {
      if (!std::isfinite(r.rel_error)) return std::string("failed");
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.1f %%", 100 * r.rel_error);
      return std::string(buf);
    };
    char N[32];
    std::snprintf(N, sizeof N, "%.4g", a.N);
    t << "| " << a.quantity << " | " << N << " | " << a.published << " | " << b.model_text << " | " << err(b) << " | "
      << a.model_text << " | " << err(a) << " | " << (a.within ? "yes" : "no") << " |\n";
  }
  return t.str();
}

/// "k of n rows within" for a table's caption.
std::string WithinCount(const std::vector<calibration::Residual>& rs) {
  size_t k = 0;
  for (const auto& r : rs) k += r.within ? 1 : 0;
  return std::to_string(k) + " of " + std::to_string(rs.size()) + " rows within";
}

}  // namespace

void AddCalibrateCommand(CLI::App& app) {
  struct Args {
    std::string calib, out = "out/calibrate", dataset;
    bool no_plots = false, leave_one_out = false;
    long global = -1, local = -1;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("calibrate", "Calibrate the ROM's parameters with NLopt against reference data");
  cmd->footer(
      "The calibration file names the scene, the parameters (keys of the scene table with bounds), the\n"
      "targets (dataset quantities with relative uncertainties), the gravities to fit and to hold out,\n"
      "and the optimiser (docs/calibration.md). Example:\n"
      "  burrow calibrate calibration/paper.toml --out out/calibrate\n"
      "  burrow run scenes/paper.toml --params out/calibrate/parameters.toml");
  cmd->add_option("CALIB", args->calib, "calibration file (TOML)")->required();
  cmd->add_option("--out", args->out, "output folder (default out/calibrate)");
  cmd->add_option("--dataset", args->dataset, "fit this dataset instead of the file's (e.g. more runs of the same reference)");
  cmd->add_option("--global-evaluations", args->global, "override the global stage's budget");
  cmd->add_option("--local-evaluations", args->local, "override the local stage's budget");
  cmd->add_flag("--no-plots", args->no_plots, "do not render figures");
  cmd->add_flag("--leave-one-out", args->leave_one_out,
                "leave-one-gravity-out validation: fit all gravities but one, predict it, for each");
  cmd->callback([args]() {
    InterruptScope interrupt;  // one handler for the whole command (both modes)
    calibration::CalibrationSpec spec = calibration::LoadCalibrationSpec(args->calib);
    if (!args->dataset.empty()) spec.dataset = args->dataset;
    if (args->global >= 0) spec.optimizer.global_evaluations = args->global;
    if (args->local >= 0) spec.optimizer.local_evaluations = args->local;
    LoadedScene base = LoadSceneWithParams(spec.scene, spec.params_files);
    Dataset dataset = LoadDataset(spec.dataset.empty() ? DefaultDatasetPath() : spec.dataset);
    EnsureDirectory(args->out);  // fail early on an unwritable folder, before minutes of work

    if (args->leave_one_out) {
      if (spec.gravities.size() < 3) throw InputError("--leave-one-out needs at least three gravities in the file");
      std::ostringstream rep;
      rep << "# Leave-one-gravity-out validation\n\nCommand: `burrow calibrate " << args->calib << " --leave-one-out --out "
          << args->out << "`. Each fold fits all gravities but one with the file's optimiser ("
          << spec.optimizer.global_evaluations << " + " << spec.optimizer.local_evaluations
          << " evaluations) and predicts the one left out.\n\n";
      nlohmann::json folds = nlohmann::json::array();
      bool interrupted = false;
      for (size_t k = 0; k < spec.gravities.size() && !interrupted; ++k) {
        calibration::CalibrationSpec fold = spec;
        fold.gravities.erase(fold.gravities.begin() + static_cast<long>(k));
        fold.validate = {spec.gravities[k]};
        // a target the dataset has only at the left-out gravity cannot be fitted in this fold
        std::vector<calibration::Target> kept;
        std::string dropped;
        for (const auto& t : fold.targets) {
          bool has = false;
          for (double g : fold.gravities) has = has || !Find(dataset, t.quantity, g).empty();
          if (has) kept.push_back(t);
          else dropped += (dropped.empty() ? "" : ", ") + t.quantity;
        }
        fold.targets = kept;
        if (!dropped.empty()) rep << "(fold without N = " << spec.gravities[k] << ": not fitted, only published there: " << dropped << ")\n\n";
        std::fprintf(stderr, "calibrate: fold %zu/%zu, leaving out N = %g\n", k + 1, spec.gravities.size(), spec.gravities[k]);
        calibration::CalibrationResult r = calibration::Calibrate(fold, base.scene, dataset, {}, interrupt.stop());
        interrupted = r.interrupted;
        char title[160];
        std::snprintf(title, sizeof title, "## N = %.4g left out (fit objective %.4g, %ld evaluations, %.0f s%s)\n\n",
                      spec.gravities[k], r.objective_after, r.evaluations, r.wall_time_s,
                      r.interrupted ? ", INTERRUPTED: best point so far" : "");
        rep << title << ResidualTable(r.validation_before, r.validation_after) << "\n";
        folds.push_back({{"N", spec.gravities[k]}, {"objective_after", r.objective_after},
                         {"validation", calibration::ResidualsJson(r.validation_after)}, {"interrupted", r.interrupted}});
      }
      if (interrupted) rep << "INTERRUPTED after " << folds.size() << " of " << spec.gravities.size() << " folds.\n";
      WriteFileAtomic(args->out + "/leave_one_out.md", rep.str());
      WriteFileAtomic(args->out + "/leave_one_out.json",
                      nlohmann::json{{"status", interrupted ? "interrupted" : "ok"}, {"folds", folds}}.dump(2) + "\n");
      std::printf("%s", rep.str().c_str());
      if (interrupted) throw Interrupted("leave-one-out validation stopped after " + std::to_string(folds.size()) + " of " +
                                         std::to_string(spec.gravities.size()) + " folds");
      return;
    }

    auto t0 = std::chrono::steady_clock::now();
    double last_print = -10.0;
    std::ostringstream history;
    history << calibration::kHistoryCsvHeader;
    auto progress = [&](const calibration::HistoryPoint& h) {
      history << calibration::HistoryCsvRow(h);
      double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (t - last_print >= 2.0) {
        std::fprintf(stderr, "calibrate: %s stage, %ld evaluations, best objective %.6g, %.0f s (%.1f eval/s)\n",
                     h.stage.c_str(), h.evaluation, h.best, t, h.evaluation / std::max(t, 1e-9));
        last_print = t;
      }
    };
    // Ctrl-C / SIGTERM: stop at the next evaluation and write the best point so far
    calibration::CalibrationResult r = calibration::Calibrate(spec, base.scene, dataset, progress, interrupt.stop());
    if (r.interrupted) std::fprintf(stderr, "calibrate: interrupted; writing the best point so far\n");

    // everything is built before anything is written
    std::string params = calibration::ParametersToml(spec, r);
    std::ostringstream rep;
    rep << "# Calibration report\n\n"
        << "Command: `burrow calibrate " << args->calib << (args->dataset.empty() ? "" : " --dataset " + args->dataset)
        << " --out " << args->out << "`\n\n"
        << "Scene `" << spec.scene << "`, dataset `" << (spec.dataset.empty() ? DefaultDatasetPath() : spec.dataset)
        << "`, optimiser " << spec.optimizer.global << " (" << spec.optimizer.global_evaluations << ") + "
        << spec.optimizer.local << " (" << spec.optimizer.local_evaluations << "), seed " << spec.optimizer.seed << ".";
    if (!spec.gravity_settings.empty()) {
      rep << " Scene values by gravity:";
      for (size_t i = 0; i < spec.gravity_settings.size(); ++i)
        rep << (i ? "," : "") << " " << spec.gravity_settings[i].key << " = " << FormatValue(spec.gravity_settings[i].value)
            << " at N = " << FormatValue(spec.gravity_settings[i].N);
      rep << ".";
    }
    rep << "\n\nObjective " << FormatValue(r.objective_before) << " -> " << FormatValue(r.objective_after) << " in "
        << r.evaluations << " evaluations" << (r.interrupted ? " (INTERRUPTED: best point so far)" : "") << " (" << r.failed_runs << " failed model runs, counted as penalties), "
        << FormatValue(std::round(r.wall_time_s * 10) / 10) << " s. Termination: " << r.termination << "\n\n"
        << "## Parameters\n\n| key | unit | start | calibrated | std error | search range | identifiable |\n|---|---|---|---|---|---|---|\n";
    for (const auto& p : r.parameters)
      rep << "| `" << p.key << "` | " << p.unit << " | " << FormatValue(p.start) << " | " << FormatValue(p.value) << " | "
          << (std::isfinite(p.std_error) ? FormatValue(p.std_error) : "-") << " | " << FormatValue(p.lower) << " .. "
          << FormatValue(p.upper) << " | " << (p.identifiable ? "yes" : "no") << " |\n";
    rep << "\n## Sensitivity (Jacobian of the residuals, unit cube)\n\nSingular values:";
    for (double s : r.sensitivity.singular_values) rep << " " << FormatValue(s);
    rep << "; condition number " << FormatValue(r.sensitivity.condition) << ".\n\n";
    for (const auto& note : r.sensitivity.notes) rep << "- " << note << "\n";
    rep << "\n`within`: a single published number reproduced within " << FormatValue(100 * kValueTolerance)
        << " %, a published range or bound held (up to the cycle's event accuracy), a stage end matched.\n";
    rep << "\n## Fitted gravities\n\n" << WithinCount(r.after) << " (in-sample).\n\n" << ResidualTable(r.before, r.after);
    if (!r.validation_after.empty())
      rep << "\n## Held-out gravities (predicted, not fitted)\n\n" << WithinCount(r.validation_after) << ".\n\n"
          << ResidualTable(r.validation_before, r.validation_after);
    rep << "\n![objective history](history.png)\n";

    nlohmann::json j = calibration::CalibrationJson(args->calib, r);

    WriteFileAtomic(args->out + "/parameters.toml", params);
    WriteFileAtomic(args->out + "/report.md", rep.str());
    WriteFileAtomic(args->out + "/calibration.json", j.dump(2) + "\n");
    WriteFileAtomic(args->out + "/history.csv", history.str());
    if (!args->no_plots) {
      std::string why;
      if (!Plot(args->out, {"history", "Calibration objective", "evaluation", "objective",
                            {{"objective", "history.csv", "1:3", "points pt 7 ps 0.4"}, {"best so far", "history.csv", "1:4"}},
                            false, true}, &why))
        std::fprintf(stderr, "burrow: warning: figures skipped: %s\n", why.c_str());
    }
    std::printf("%s", rep.str().c_str());
    std::printf("\nwrote %s/parameters.toml, report.md, calibration.json, history.csv\n", args->out.c_str());
    if (r.interrupted) throw Interrupted("calibration stopped after " + std::to_string(r.evaluations) +
                                         " evaluations; the best point so far is written");
  });
}

}  // namespace burrow::cli
