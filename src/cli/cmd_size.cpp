// burrow size: sizes a probe for a mission gravity and a target depth under a designer's limits.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "calibration/sizing.h"
#include "cli/commands.h"
#include "common/error.h"
#include "common/gravity.h"
#include "common/scene.h"

namespace burrow::cli {

void AddSizeCommand(CLI::App& app) {
  struct Args {
    std::string scene = "scenes/paper.toml", gravity = "earth", json;
    std::vector<std::string> params;
    calibration::SizingSpec spec;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("size", "Size a probe for a mission gravity and target depth");
  cmd->footer(
      "Finds shaft diameter (neck, tip and cone keep their ratio), shaft length, SE target fraction and\n"
      "shaft expansion limit that reach --depth with the least energy or the fewest cycles, within the\n"
      "limits (0 = no limit), with NLopt COBYLA on the calibrated ROM. Example:\n"
      "  burrow size --gravity moon --depth 1.0 --max-force 2000 --max-diameter 0.06 --objective energy");
  cmd->add_option("--scene", a->scene, "base scene (soil, closures; default scenes/paper.toml)");
  cmd->add_option("--params", a->params, "parameter files (default data/calibrated/wang2024.toml)");
  cmd->add_option("--gravity", a->gravity, "mission gravity: body (moon, mars, ...), N (1/6) or m/s2 (3.71m/s2)");
  cmd->add_option("--depth", a->spec.target_depth, "[m] cone-point depth to reach")->required();
  cmd->add_option("--objective", a->spec.objective, "energy (default) or cycles");
  cmd->add_option("--max-force", a->spec.limits.max_force, "[N] largest actuator force");
  cmd->add_option("--max-expansion", a->spec.limits.max_expansion, "[-] largest shaft expansion ratio");
  cmd->add_option("--max-diameter", a->spec.limits.max_diameter, "[m] largest expanded shaft diameter");
  cmd->add_option("--max-mass", a->spec.limits.max_mass, "[kg] largest probe mass");
  cmd->add_option("--energy", a->spec.limits.energy_budget, "[J] energy budget to the depth");
  cmd->add_option("--max-cycles", a->spec.max_cycles, "give up beyond this many cycles (default 2000)");
  cmd->add_option("--evaluations", a->spec.evaluations, "optimiser budget (default 300)");
  cmd->add_option("--json", a->json, "result JSON ('-' for stdout)");
  cmd->callback([a]() {
    std::vector<std::string> params = a->params;
    if (params.empty() && std::filesystem::exists("data/calibrated/wang2024.toml")) params = {"data/calibrated/wang2024.toml"};
    Gravity g = ParseGravity(a->gravity, "--gravity");
    LoadedScene l = LoadSceneWithParams(a->scene, params, {"gravity.N=" + FormatValue(g.N)});
    calibration::SizingResult r = calibration::SizeProbe(l.scene, a->spec);
    nlohmann::json cons = nlohmann::json::array();
    for (const auto& c : r.constraints)
      cons.push_back({{"name", c.name}, {"value", c.value}, {"limit", c.limit}, {"margin", c.margin}, {"binding", c.binding}});
    nlohmann::json j = {{"feasible", r.feasible}, {"message", r.message}, {"gravity", {{"g", g.g}, {"N", g.N}}},
                        {"target_depth", a->spec.target_depth}, {"objective", a->spec.objective},
                        {"design", {{"shaft_diameter", r.shaft_diameter}, {"cone_diameter", r.cone_diameter},
                                    {"shaft_length", r.shaft_length}, {"target_fraction", r.target_fraction},
                                    {"ER_S_max", r.ER_S_max}, {"mass", r.mass}}},
                        {"advance_per_cycle", r.advance_per_cycle}, {"cycles", r.cycles}, {"energy", r.energy},
                        {"constraints", cons}, {"evaluations", r.evaluations}};
    if (r.feasible) j["verification"] = ToJson(r.verification);
    if (!a->json.empty()) WriteJson(j, a->json);
    if (a->json == "-") return;
    std::printf("sizing for N = %.4g (g = %.4g m/s2), depth %.3g m, objective %s (%ld evaluations)\n", g.N, g.g,
                a->spec.target_depth, a->spec.objective.c_str(), r.evaluations);
    std::printf("  design: shaft D_S = %.4f m, d_c = %.4f m, shaft length %.4f m, target fraction %.3f, ER_S_max %.3f,"
                " mass %.3g kg\n", r.shaft_diameter, r.cone_diameter, r.shaft_length, r.target_fraction, r.ER_S_max, r.mass);
    for (const auto& c : r.constraints)
      std::printf("  %-14s value %-12.5g limit %-12.5g margin %+6.1f %%%s\n", c.name.c_str(), c.value, c.limit,
                  100 * c.margin, c.binding ? "  (binding)" : "");
    if (!r.feasible) {
      std::printf("  NO DESIGN: %s\n", r.message.c_str());
      return;
    }
    const RunSummary& v = r.verification;
    std::printf("  reaches %.3f m in %d cycles, %.4g J (%.3g cm per cycle, %.4g J/m)\n", v.depth_reached, r.cycles,
                r.energy, 100 * r.advance_per_cycle, v.energy_per_m);
    std::printf("  first cycle:");
    for (size_t i = 0; i < 6 && i < v.stages.size(); ++i)
      std::printf(" %s %s (ER_S %.3f)", StageName(v.stages[i].stage), StageEndName(v.stages[i].end), v.stages[i].ER_S_end);
    // Table 2: forces and energies ~ N at fixed geometry; the 1 g equivalent tells how the design moves
    std::printf("\n  Table 2 reading: at fixed geometry anchor forces and works scale with N, so this design needs\n"
                "  F/N = %.4g N and W/N = %.4g J per cycle per unit N; a force limit F_max is met up to N = F_max/(F/N)%s,\n"
                "  and at lower gravity the same limit leaves room for a larger anchor (more advance per cycle).\n",
                std::max(v.F_S_r_target, v.F_Tcyl_r_target) / g.N, v.work.total() / std::max(1, r.cycles) / g.N,
                a->spec.limits.max_force > 0
                    ? (" = " + FormatValue(a->spec.limits.max_force / (std::max(v.F_S_r_target, v.F_Tcyl_r_target) / g.N))).c_str()
                    : "");
    for (const auto& b : r.at_bounds) std::printf("  note: %s is at the edge of the search box\n", b.c_str());
  });
}

}  // namespace burrow::cli
