// burrow dem-ensemble DIR... [--out FILE] [--json FILE] [--dataset FILE] [--figures DIR]: the DEM
// reference's ensembles (study/dem_ensemble.h, docs/dem_reference.md): the members grouped by
// gravity and probe diameter, each quantity's mean, SD and 95 % confidence interval, next to the
// study's numbers; with --figures each stage's force-time curves overlaid with the ensemble's band.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli/commands.h"
#include "cli/plot.h"
#include "common/dataset.h"
#include "common/error.h"
#include "common/output.h"
#include "study/dem_ensemble.h"

namespace burrow::cli {
namespace {

namespace fs = std::filesystem;

struct EnsembleArgs {
  std::vector<std::string> dirs;
  std::string out, json, dataset, figures;
};

// a folder with summary.json is a member; otherwise its sub-folders (recursively) that are
void CollectMembers(const fs::path& dir, std::vector<std::string>& out) {
  if (fs::exists(dir / "summary.json")) {
    out.push_back(dir.string());
    return;
  }
  std::vector<fs::path> subs;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory() && e.path().filename().string()[0] != '.') subs.push_back(e.path());
  std::sort(subs.begin(), subs.end());
  for (const auto& s : subs) CollectMembers(s, out);
}

}  // namespace

void AddDemEnsembleCommand(CLI::App& app) {
  auto a = std::make_shared<EnsembleArgs>();
  auto* cmd = app.add_subcommand("dem-ensemble", "The DEM reference's ensembles: mean, SD and 95 % confidence "
                                                 "interval of each quantity over the packings at each gravity and "
                                                 "probe diameter, next to the study's published numbers");
  cmd->footer(
      "DIR: burrow dem result folders (summary.json and scene.toml), or folders holding them. Example:\n"
      "  burrow dem-ensemble data/dem/reference --out docs/dem_reference_tables.md --json ensembles.json");
  cmd->add_option("DIR", a->dirs, "result folders, or folders of them")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--out", a->out, "the tables (markdown; default: stdout)");
  cmd->add_option("--json", a->json, "the statistics as JSON ('-' for stdout)");
  cmd->add_option("--dataset", a->dataset, "the published dataset (default: data/wang2024.json)");
  cmd->add_option("--figures", a->figures, "folder for each stage's force-time curves overlaid across the packings "
                                           "with the ensemble's mean +- SD band (CSV and figures)");
  cmd->callback([a]() {
    std::vector<std::string> members;
    for (const auto& d : a->dirs) CollectMembers(d, members);
    if (members.empty()) throw InputError("dem-ensemble: no result folder (with summary.json) under the given DIRs");
    const Dataset ds = LoadDataset(a->dataset.empty() ? DefaultDatasetPath() : a->dataset);
    const auto ensembles = study::SummariseEnsembles(members, &ds);
    std::string command = "burrow dem-ensemble";
    for (const auto& d : a->dirs) command += " " + d;
    const std::string md = study::EnsembleMarkdown(ensembles, command);
    const std::string js = study::EnsembleJson(ensembles).dump(1) + "\n";
    if (a->json == "-") std::fputs(js.c_str(), stdout);
    else if (!a->json.empty()) WriteFileAtomic(a->json, js);
    if (!a->out.empty()) WriteFileAtomic(a->out, md);
    else if (a->json != "-") std::fputs(md.c_str(), stdout);
    if (!a->figures.empty()) {
      EnsureDirectory(a->figures);
      const study::EnsembleCurves curves = study::EnsembleCurveFigures(ensembles);
      for (const auto& f : curves.data) WriteFileAtomic(a->figures + "/" + f.name, f.content);
      for (const auto& spec : curves.figures) {
        std::string why;
        if (!Plot(a->figures, spec, &why)) {
          std::fprintf(stderr, "burrow: warning: figures skipped: %s\n", why.c_str());
          break;
        }
      }
    }
  });
}

}  // namespace burrow::cli
