// burrow scale: the study's Table 2 as a command. Maps a summary JSON, or one quantity, from one
// gravity to another (F, W by N; v by N^(1/2); L, ER unchanged; derived dimensions follow).
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "common/cycle.h"
#include "common/error.h"
#include "common/gravity.h"
#include "common/output.h"
#include "common/scaling.h"
#include "common/text.h"

namespace burrow::cli {

void AddScaleCommand(CLI::App& app) {
  struct Args {
    std::string summary, to, from, quantity, json = "-";
    double value = 0.0;
    bool has_value = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("scale", "Map results between gravities with the study's Table 2 scaling");
  cmd->footer(
      "Examples:\n"
      "  burrow scale out/summary.json --to moon --json moon.json\n"
      "  burrow scale --quantity force --value 1600 --from 1 --to 5\n"
      "Gravity: a body (moon, mars, earth, ...), a multiple of 9.81 m/s2 (5, 1/6, 5g) or 3.71m/s2.");
  cmd->add_option("SUMMARY", args->summary, "summary JSON from burrow run/dem/paper (scaled whole)");
  cmd->add_option("--to", args->to, "target gravity")->required();
  cmd->add_option("--from", args->from, "source gravity (single-quantity mode)");
  cmd->add_option("--quantity", args->quantity, "dimension of --value: " + Join(DimensionNames(), ", "));
  auto* value = cmd->add_option("--value", args->value, "value in SI units (single-quantity mode)");
  cmd->add_option("--json", args->json, "output file for the scaled summary ('-' for stdout)");
  cmd->callback([args, value]() {
    Gravity to = ParseGravity(args->to, "--to");
    if (!args->summary.empty()) {
      if (!args->quantity.empty() || value->count() || !args->from.empty())
        throw InputError("give either SUMMARY or --quantity/--value/--from, not both");
      nlohmann::json in = SummaryJsonFromText(ReadTextFile(args->summary, "summary"), "summary " + args->summary);
      WriteJson(ScaleSummary(in, to.N), args->json);
      return;
    }
    if (args->quantity.empty() || !value->count() || args->from.empty())
      throw InputError("single-quantity mode needs --quantity, --value and --from (or give a SUMMARY file)");
    if (!std::isfinite(args->value)) throw InputError("--value = " + FormatValue(args->value) + ": must be finite");
    Gravity from = ParseGravity(args->from, "--from");
    Dimension d = ParseDimension(args->quantity);
    double scaled = ScaleQuantity(args->value, d, from.N, to.N);
    std::printf("%s %s at N = %s -> %s at N = %s (factor %s = (N_to/N_from)^%s)\n", args->quantity.c_str(),
                FormatValue(args->value).c_str(), FormatValue(from.N).c_str(), FormatValue(scaled).c_str(),
                FormatValue(to.N).c_str(), FormatValue(ScaleQuantity(1.0, d, from.N, to.N)).c_str(),
                FormatValue(ScalingExponent(d)).c_str());
  });
}

}  // namespace burrow::cli
