// burrow export liggghts SCENE --out DIR: the scene as a LIGGGHTS 3.8 input deck for MPI runs
// (dem_reference/liggghts_deck.h), with the STL meshes of the probe, a manifest (deck.json), a
// README with the mpirun command and the cost estimate, and a Slurm job script; with --stage cycle
// the ROM of the same scene gives the estimate its stage durations.
// burrow import liggghts DIR --json FILE: the run's forces.txt and log back into burrow's summary
// (ImportLiggghtsRun, dem_reference/liggghts_results.h). docs/liggghts.md.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "cli/commands.h"
#include "common/error.h"
#include "common/output.h"
#include "common/parameter_set.h"
#include "common/scene.h"
#include "dem_reference/bed_io.h"
#include "dem_reference/liggghts_deck.h"
#include "dem_reference/liggghts_job.h"
#include "dem_reference/liggghts_results.h"
#include "rom/scene_run.h"

namespace burrow::cli {
namespace {

namespace fs = std::filesystem;
using namespace burrow::dem;

struct ExportArgs {
  std::string scene, out, bed, stage = "ip";
  std::vector<std::string> sets, params;
  int mesh_segments = 48, output_every = 0, staves = 6;
};

void RunExport(const ExportArgs& a) {
  // everything that can be wrong is checked before the first file is written
  LoadedScene loaded = LoadSceneWithParams(a.scene, a.params, a.sets);
  const Scene& sc = loaded.scene;
  BedSetup setup = MakeBedSetup(sc);
  Bed bed;
  LiggghtsExportOptions opt;
  opt.stage = a.stage;
  opt.mesh_segments = a.mesh_segments;
  opt.output_every = a.output_every;
  opt.staves = a.staves;
  if (!a.bed.empty()) {
    std::string why;
    if (!LoadBedFile(a.bed, BedFileKind::kSettledBed, setup, &bed, &why))
      throw InputError("--bed " + a.bed + ": " + why + " (a settled bed of this scene, e.g. the cache_file that "
                       "burrow dem SCENE writes into its bed_report.json)");
    opt.bed = &bed.state;
    opt.bed_surface = MeasureSettledBed(setup, bed.state).surface_height;
  }
  LiggghtsDeck deck = MakeLiggghtsDeck(sc, setup, opt);
  // the cycle's stage durations from the ROM of the same scene, with the parameter set burrow run uses
  RomStageTimes rom_times;
  if (a.stage == "cycle") {
    const ParameterSet ps = ResolveParameterSet(a.scene, a.params, false);
    const LoadedScene rom_scene = LoadSceneWithParams(a.scene, ps.files, a.sets);
    std::string source = "`burrow run " + a.scene + " --stage cycle";
    for (const auto& p : a.params) source += " --params " + p;
    for (const auto& set : a.sets) source += " --set " + set;
    source += "`, " + ParameterSetLine(ps);
    try {
      const rom::SceneRun run = rom::RunScene(rom_scene.scene, rom::RunStage::Cycle);
      source += ", status " + std::string(RunStatusName(run.run.status)) + ", ends " + FirstCycleEnds(run.run, true);
      rom_times = RomStageTimesOf(run.run, source);
    } catch (const InputError& e) {
      rom_times.source = source + "; the ROM refused the scene: " + e.what();
    }
  }
  const LiggghtsCost cost = EstimateLiggghtsCost(deck, sc.gravity.g, a.stage == "cycle" ? &rom_times : nullptr);

  nlohmann::json parts = deck.parts;
  nlohmann::json cost_parts = nlohmann::json::array();
  for (const LiggghtsCostPart& p : cost.parts)
    cost_parts.push_back({{"name", p.name},
                          {"steps", p.steps},
                          {"seconds", p.seconds},
                          {"rom_seconds", p.rom_seconds >= 0.0 ? nlohmann::json(p.rom_seconds) : nlohmann::json(nullptr)},
                          {"core_hours", p.core_hours},
                          {"basis", p.basis}});
  nlohmann::json files = nlohmann::json::array();
  for (const auto& f : deck.files) files.push_back(f.path);
  nlohmann::json manifest = {
      {"format", "burrow liggghts deck"},
      {"version", 1},
      {"scene", a.scene},
      {"title", sc.title},
      {"gravity", {{"g", sc.gravity.g}, {"N", sc.gravity.N}}},
      {"stage", a.stage},
      {"bed", a.bed.empty() ? "liggghts" : "burrow"},
      {"bed_file", a.bed},
      {"particles", deck.particles},
      {"dt", deck.dt},
      {"parts", parts},
      {"surface", deck.surface >= 0.0 ? nlohmann::json(deck.surface) : nlohmann::json(nullptr)},
      {"probe_length", deck.probe_length},
      {"ip",
       {{"velocity", deck.ip_velocity},
        {"depth", deck.ip_depth},
        {"start_above_surface", deck.start_above_surface},
        {"steps", deck.ip_steps},
        {"output_every", deck.output_every}}},
      {"settle", {{"max_steps", deck.settle_max_steps}, {"check", deck.settle_check}}},
      {"box", {{"lo", deck.box.lo}, {"hi", deck.box.hi}}},
      {"cost", {{"settle_steps_estimate", cost.settle_steps},
                {"ip_steps", cost.ip_steps},
                {"wip_settle_steps_estimate", cost.wip_settle_steps},
                {"cycle_steps_estimate", cost.cycle_steps},
                {"core_hours", cost.core_hours},
                {"ranks", cost.ranks},
                {"wall_hours", cost.wall_hours},
                {"step_core_s", cost.step_core_seconds},
                {"cycle_step_core_s", cost.cycle_step_core_seconds},
                {"rate_particle_steps_per_cpu_s", kLiggghtsRate},
                {"cycle_step_overhead_particle_steps_per_rank", kLiggghtsCycleStepOverhead},
                {"parts", cost_parts}}},
      {"files", files}};
  if (a.stage == "cycle")
    manifest["cycle"] = {{"meshes", deck.meshes},
                         {"staves", deck.staves},
                         {"chunk_steps", deck.cycle_chunk},
                         {"servo_velocity", deck.servo_velocity},
                         {"peak_expansion", deck.peak_expansion},
                         {"max_stage_chunks", deck.max_stage_chunks},
                         {"advance_limit", deck.advance_limit},
                         {"shaft_radius", sc.probe.shaft_diameter / 2.0},
                         {"cone_radius", sc.probe.cone_diameter / 2.0},
                         {"target_fraction", sc.cycle.target_fraction},
                         {"soil_friction", sc.soil.friction},
                         {"ip_install", sc.ip.install}};

  EnsureDirectory(a.out);
  // the outputs of an earlier deck in this folder would be read as this one's
  for (const char* stale : {"forces.txt", "cycle.txt", "log.liggghts", "bed_settled.data"}) {
    std::error_code ec;
    fs::remove(a.out + "/" + stale, ec);
  }
  if (!deck.parts.empty()) EnsureDirectory(a.out + "/meshes");
  for (const auto& f : deck.files) WriteFileAtomic(a.out + "/" + f.path, f.text);
  WriteFileAtomic(a.out + "/deck.json", manifest.dump(2) + "\n");
  WriteFileAtomic(a.out + "/scene.toml", SceneToToml(loaded));
  std::string cmd = "burrow export liggghts " + a.scene;
  for (const auto& p : a.params) cmd += " --params " + p;
  for (const auto& set : a.sets) cmd += " --set " + set;
  if (!a.bed.empty()) cmd += " --bed " + a.bed;
  cmd += " --stage " + a.stage + " --out " + a.out;
  WriteFileAtomic(a.out + "/README.md", DeckReadme(deck, sc, cost, cmd, a.out, !a.bed.empty()));
  WriteFileAtomic(a.out + "/job.slurm", DeckSlurmJob(deck, cost));
  std::printf("burrow export liggghts: %s -> %s (%d grains, %s bed, stage %s)\n", a.scene.c_str(), a.out.c_str(),
              deck.particles, a.bed.empty() ? "LIGGGHTS-settled" : "burrow's", a.stage.c_str());
  std::printf("  run:  cd %s && mpirun -np 2 liggghts -in in.burrow -echo none -screen /dev/null -log log.liggghts%s\n",
              a.out.c_str(), DeckRunVars(deck, cost).c_str());
  std::printf("  cost: about %.3g core-hours (%lld settling steps estimated, ", cost.core_hours,
              static_cast<long long>(cost.settle_steps));
  if (deck.wished_in_place)
    std::printf("wished in place: %lld settling steps estimated", static_cast<long long>(cost.wip_settle_steps));
  else
    std::printf("%lld IP steps", static_cast<long long>(cost.ip_steps));
  if (deck.cycle_chunk > 0) std::printf(", %lld cycle steps estimated", static_cast<long long>(cost.cycle_steps));
  std::printf("); job.slurm: %d ranks, %.3g h (README.md)\n", cost.ranks, cost.wall_hours);
}

struct ImportArgs {
  std::string dir, json, csv, log;
};

void RunImport(const ImportArgs& a) {
  const LiggghtsImport run = ImportLiggghtsRun(a.dir, a.log);
  if (!a.csv.empty()) {
    if (run.ip_csv.empty()) throw InputError("--csv: the deck has no initial penetration (stage " + run.stage + ")");
    WriteFileAtomic(a.csv, run.ip_csv);
  }
  WriteJson(run.summary, a.json);
  if (run.status != RunStatus::Ok)
    throw NumericalError(std::string("the LIGGGHTS run did not complete (") + RunStatusName(run.status) +
                         "): " + run.message);
}

}  // namespace

void AddLiggghtsCommands(CLI::App& app) {
  auto* exp = app.add_subcommand("export", "Export a scene to another engine's input (today: LIGGGHTS)");
  exp->require_subcommand(1);
  auto ea = std::make_shared<ExportArgs>();
  auto* el = exp->add_subcommand("liggghts", "The scene as a LIGGGHTS 3.8 input deck for MPI runs (docs/liggghts.md)");
  el->footer(
      "Examples:\n"
      "  burrow export liggghts scenes/paper.toml --out out/lig_paper\n"
      "  burrow dem scenes/liggghts_ip.toml --json s.json   # settles and caches the bed\n"
      "  burrow export liggghts scenes/liggghts_ip.toml --bed \"$(jq -r .bed.cache_file s.json)\" --out out/lig_ip\n"
      "Then: cd DIR && mpirun -np 2 liggghts -in in.burrow -echo none -screen /dev/null -log log.liggghts");
  el->add_option("SCENE", ea->scene, "scene file (TOML)")->required();
  el->add_option("--out", ea->out, "output folder for the deck")->required();
  el->add_option("--params", ea->params, "parameter file(s) applied after the scene, before --set");
  el->add_option("--set", ea->sets, "override a scene key: KEY=VALUE (repeatable)");
  el->add_option("--bed", ea->bed,
                 "start from this settled burrow bed (a .bed file of burrow dem's cache) instead of letting "
                 "LIGGGHTS insert and settle the grains");
  el->add_option("--stage", ea->stage,
                 "last stage of the deck: bed (insert and settle), ip (then the initial penetration), cycle (then the "
                 "six-stage cycle)")
      ->check(CLI::IsMember({"bed", "ip", "cycle"}));
  el->add_option("--staves", ea->staves, "stage cycle: staves per anchor, each a mesh moved radially (default 6)");
  el->add_option("--mesh-segments", ea->mesh_segments, "STL sectors around the probe's axis (default 48)");
  el->add_option("--output-every", ea->output_every, "force averaging interval [steps] (default: ~400 samples over the IP)");
  el->callback([ea]() { RunExport(*ea); });

  auto* imp = app.add_subcommand("import", "Read another engine's results into burrow's summary (today: LIGGGHTS)");
  imp->require_subcommand(1);
  auto ia = std::make_shared<ImportArgs>();
  auto* il = imp->add_subcommand("liggghts", "A finished run of a deck from burrow export liggghts -> summary JSON");
  il->footer("Example: burrow import liggghts out/lig_ip --json out/lig_ip/summary.json --csv out/lig_ip/ip.csv");
  il->add_option("DIR", ia->dir, "the deck's folder (deck.json, forces.txt, log.liggghts; cycle.txt for a cycle)")->required();
  il->add_option("--json", ia->json, "summary JSON file ('-' for stdout)")->required();
  il->add_option("--csv", ia->csv, "the force-depth curve (depth_m,Q_T_N,Q_S_N)");
  il->add_option("--log", ia->log, "the LIGGGHTS log (default DIR/log.liggghts)");
  il->callback([ia]() { RunImport(*ia); });
}

}  // namespace burrow::cli
