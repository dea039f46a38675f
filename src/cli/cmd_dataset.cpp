// burrow dataset SUMMARY... --out FILE: a reference dataset made of run summaries (DEM or ROM
// results), in the format of data/wang2024.json, for `burrow calibrate` (dataset = "FILE").
#include <cstdio>
#include <memory>

#include "calibration/quantities.h"
#include "cli/commands.h"
#include "common/cycle.h"
#include "common/dataset.h"
#include "common/error.h"
#include "common/output.h"

namespace burrow::cli {

void AddDatasetCommand(CLI::App& app) {
  struct Args {
    std::vector<std::string> files;
    std::string out = "-";
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("dataset", "Make a reference dataset for calibration from run summaries");
  cmd->footer(
      "Each SUMMARY is a summary JSON of burrow run or burrow dem (--json), or burrow paper's\n"
      "summary.json (its levels). Example:\n"
      "  burrow run scenes/paper.toml --set gravity.N=5 --json a.json\n"
      "  burrow dataset a.json b.json --out reference.json   # then dataset = \"reference.json\"");
  cmd->add_option("SUMMARY", a->files, "summary JSON files")->required();
  cmd->add_option("--out", a->out, "dataset file ('-' for stdout)");
  cmd->callback([a]() {
    std::vector<RunSummary> runs;
    std::vector<std::string> sources;
    for (const auto& f : a->files) {
      std::vector<std::string> labels;
      std::vector<RunSummary> read = SummariesFromJsonText(ReadTextFile(f, "summary"), "summary " + f, &labels);
      for (size_t i = 0; i < read.size(); ++i) {
        runs.push_back(read[i]);
        sources.push_back(labels[i].empty() ? f : f + " " + labels[i]);
      }
    }
    nlohmann::json d = calibration::DatasetFromSummaries(runs, sources);
    ParseDataset(d.dump(), "generated dataset");  // the result must load as a dataset
    WriteJson(d, a->out);
    if (a->out != "-")
      std::fprintf(stderr, "burrow dataset: %zu observations from %zu summaries -> %s\n", d["observations"].size(),
                   runs.size(), a->out.c_str());
  });
}

}  // namespace burrow::cli
