// burrow paper: the seed study's gravity table (Wang et al. 2024, Secs. 4-6) from the command line.
// The study itself (the six gravities, the comparison with data/wang2024.json, the CSVs, figure
// specs, summary and report) is study::RunPaper (src/study/paper.h); this command parses the
// options, writes the output folder, renders the figures and prints the table:
//   stdout        the comparison table, one row per (quantity, gravity), then the run time
//   stderr        one progress line per gravity, warnings
//   DIR/summary.json, DIR/report.md, DIR/*.csv, DIR/scene.toml, DIR/parameters.toml
//   DIR/*.png, *.svg, *.gp   the figures (gnuplot; skipped with --no-plots)
// docs/paper.md describes the table and the files.
#include <chrono>
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/plot.h"
#include "common/output.h"
#include "common/text.h"
#include "study/paper.h"

namespace burrow::cli {
namespace {

struct Args {
  std::string json;         ///< --json FILE ('-': stdout, then no table)
  study::PaperOptions paper;
};

void RunPaperCommand(const Args& a) {
  const study::PaperOptions& o = a.paper;
  study::PaperResult res =
      study::RunPaper(o, [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); });

  // files, then figures, then the report and the summary (which list the figures made)
  std::vector<std::string> figures;
  std::string figures_why;
  if (!o.out.empty()) {
    EnsureDirectory(o.out);
    for (const auto& f : res.files) WriteFileAtomic(o.out + "/" + f.name, f.content);
    if (o.no_plots) {
      figures_why = "not rendered (--no-plots)";
    } else {
      auto tp = std::chrono::steady_clock::now();
      for (const auto& spec : res.figures) {
        if (!Plot(o.out, spec, &figures_why)) {
          std::fprintf(stderr, "burrow: warning: figures skipped: %s\n", figures_why.c_str());
          break;
        }
        figures.push_back(spec.name);
      }
      std::fprintf(stderr, "burrow paper: %zu figures in %.1f s\n", figures.size(),
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - tp).count());
    }
  }
  const nlohmann::json summary = study::PaperSummary(res, figures);
  if (!o.out.empty()) {
    WriteFileAtomic(o.out + "/report.md", study::PaperReport(res, figures, figures_why));
    WriteFileAtomic(o.out + "/summary.json", summary.dump(2) + "\n");
  }
  if (!a.json.empty()) WriteJson(summary, a.json);
  if (a.json == "-") return;  // stdout carries the JSON only
  std::printf("burrow paper: Wang et al. (2024) gravity table, ROM with %s\n\n%s\n",
              res.uncalibrated ? "uncalibrated defaults" : ("parameters " + Join(res.param_files, ", ")).c_str(),
              res.table.c_str());
  if (res.secondary_rows > 0)
    std::printf("further published statements (%zu rows) in %s\n", res.secondary_rows,
                o.out.empty() ? "--json" : (o.out + "/summary.json").c_str());
  for (const auto& m : res.missing) std::printf("n/a: %s\n", m.c_str());
  std::printf("total wall time %.3f s; %d cycles, %.1f ms solver time per cycle\n", res.wall_time_s, res.cycles,
              1e3 * res.time_per_cycle_s);
}

}  // namespace

void AddPaperCommand(CLI::App& app) {
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "paper",
      "Reproduce the study's gravity table (1/6, 1/3, 1, 5, 10, 15 g) with the ROM against the published values");
  cmd->footer(
      "Runs the reduced-order model at the six gravities of Wang et al. (2024) with the calibrated\n"
      "parameters (data/calibrated/wang2024.toml when present, else the scene's defaults) and compares\n"
      "with data/wang2024.json. Prints the table; writes DIR/summary.json, DIR/report.md, the CSVs and\n"
      "the figures (gnuplot). See docs/paper.md.\n"
      "Examples:\n"
      "  burrow paper\n"
      "  burrow paper --out out/paper --no-plots\n"
      "  burrow paper --set rom.relaxation_length=0.02 --out out/try --json -");
  cmd->add_option("--out", args->paper.out, "output folder (default out/paper)");
  cmd->add_option("--params", args->paper.params,
                  "parameter file(s) applied after the scene, before --set (default data/calibrated/wang2024.toml "
                  "when it exists)");
  cmd->add_option("--set", args->paper.sets, "override a scene key: KEY=VALUE (repeatable; not gravity.*)");
  cmd->add_option("--scene", args->paper.scene, "scene file (default scenes/paper.toml)");
  cmd->add_flag("--no-plots", args->paper.no_plots, "do not render figures (CSV files are still written)");
  cmd->add_option("--json", args->json, "also write the summary JSON to FILE ('-' for stdout, then no table)");
  cmd->add_option("--tolerance", args->paper.tolerance,
                  "[-] relative error within which a single published number counts as reproduced (default 0.25)");
  cmd->add_option("--record-interval", args->paper.record_interval,
                  "[s] sample spacing of the TPO curves of Fig. 9 (default 5e-4); timeseries.csv keeps one per 2 ms")
      ->check(CLI::PositiveNumber);
  cmd->callback([args]() { RunPaperCommand(*args); });
}

}  // namespace burrow::cli
