// burrow scale: the study's Table 2 as a command. Maps a summary JSON, or one quantity, from one
// gravity to another (F, W by N; v by N^(1/2); L, ER unchanged; derived dimensions follow).
// --check runs the ROM at both gravities and sets the scaled values against the direct run.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "common/cycle.h"
#include "common/error.h"
#include "common/gravity.h"
#include "common/output.h"
#include "common/scaling.h"
#include "common/scene.h"
#include "common/text.h"
#include "study/scaling_check.h"

namespace burrow::cli {
namespace {

// the caveat printed with every scaled result
constexpr const char* kFirstOrder =
    "note: Table 2 scaling is first order: it holds exactly only when the soil's stiffness and strength\n"
    "      scale with gravity as assumed (stress ~ N, constant friction and dilation angles, stiffness ~ N);\n"
    "      with G ~ p^n_G (n_G < 1) or a stress-dependent dilatancy it is an estimate (check it: --check)\n";

std::string Cell(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

}  // namespace

void AddScaleCommand(CLI::App& app) {
  struct Args {
    std::string summary, to, from, quantity, json = "-", scene = "scenes/paper.toml";
    std::vector<std::string> params = {"data/calibrated/wang2024.toml"}, sets;
    double value = 0.0;
    bool check = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("scale", "Map results between gravities with the study's Table 2 scaling");
  cmd->footer(
      "Examples:\n"
      "  burrow scale out/summary.json --to moon --json moon.json\n"
      "  burrow scale --quantity force --value 1600 --from 1 --to 5\n"
      "  burrow scale --check --from moon --to mars   (the ROM run at both: scaled against direct)\n"
      "Gravity: a body (moon, mars, earth, ...), a multiple of 9.81 m/s2 (5, 1/6, 5g) or 3.71m/s2.");
  cmd->add_option("SUMMARY", args->summary, "summary JSON from burrow run/dem/paper (scaled whole)");
  cmd->add_option("--to", args->to, "target gravity")->required();
  cmd->add_option("--from", args->from, "source gravity (single-quantity mode)");
  cmd->add_option("--quantity", args->quantity, "dimension of --value: " + Join(DimensionNames(), ", "));
  auto* value = cmd->add_option("--value", args->value, "value in SI units (single-quantity mode)");
  auto* json = cmd->add_option("--json", args->json, "output file for the scaled summary ('-' for stdout); with --check: the comparison");
  cmd->add_flag("--check", args->check,
                "run the ROM at --from and --to and print each quantity scaled and run directly, with the difference");
  auto* scene = cmd->add_option("--scene", args->scene, "--check: scene (default scenes/paper.toml)");
  auto* params = cmd->add_option("--params", args->params,
                                 "--check: parameter file(s) (default data/calibrated/wang2024.toml)");
  auto* sets = cmd->add_option("--set", args->sets, "--check: override a scene key, KEY=VALUE (repeatable)");
  cmd->callback([args, value, json, scene, params, sets]() {
    Gravity to = ParseGravity(args->to, "--to");
    if (args->check) {
      if (!args->summary.empty() || !args->quantity.empty() || value->count())
        throw InputError("--check runs the ROM at --from and --to: give --from (and --scene/--params), not SUMMARY, --quantity or --value");
      if (args->from.empty()) throw InputError("--check needs --from (the source gravity)");
      Gravity from = ParseGravity(args->from, "--from");
      LoadedScene l = LoadSceneWithParams(args->scene, args->params, args->sets);
      study::ScalingCheck c = study::CheckScaling(l.scene, from.N, to.N);
      if (json->count()) {  // the comparison as JSON; '-': stdout carries the JSON only
        WriteJson(study::ToJson(c), args->json);
        if (args->json == "-") return;
      }
      std::printf("Table 2 scaling against the ROM run directly: %s at N = %s -> N = %s\n", args->scene.c_str(),
                  Cell(c.N_from).c_str(), Cell(c.N_to).c_str());
      std::printf("  runs: N = %s %s, N = %s %s\n", Cell(c.N_from).c_str(), RunStatusName(c.status_from),
                  Cell(c.N_to).c_str(), RunStatusName(c.status_to));
      std::printf("  %-24s %-5s %11s %11s %11s %11s %8s\n", "quantity", "unit", "at N_from", "scaled", "run at N_to",
                  "difference", "rel. [%]");
      for (const auto& r : c.rows) {
        char rel[16] = "-";
        if (std::isfinite(r.relative)) std::snprintf(rel, sizeof rel, "%+.1f", 100 * r.relative);
        std::printf("  %-24s %-5s %11s %11s %11s %11s %8s\n", r.label.c_str(), r.unit.c_str(), Cell(r.at_from).c_str(),
                    Cell(r.scaled).c_str(), Cell(r.direct).c_str(), Cell(r.difference).c_str(), rel);
      }
      std::printf("%s", kFirstOrder);
      return;
    }
    if (scene->count() || params->count() || sets->count())
      throw InputError("--scene, --params and --set are for --check only");
    if (!args->summary.empty()) {
      if (!args->quantity.empty() || value->count() || !args->from.empty())
        throw InputError("give either SUMMARY or --quantity/--value/--from, not both");
      nlohmann::json in = SummaryJsonFromText(ReadTextFile(args->summary, "summary"), "summary " + args->summary);
      WriteJson(ScaleSummary(in, to.N), args->json);
      std::fprintf(args->json == "-" ? stderr : stdout, "%s", kFirstOrder);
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
    std::printf("%s", kFirstOrder);
  });
}

}  // namespace burrow::cli
