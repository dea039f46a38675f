#include "dem_reference/liggghts_job.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/error.h"

namespace burrow::dem {
namespace {

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string Sci(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string SlurmTime(double hours) {
  long minutes = long(std::ceil(hours * 60.0));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:00", minutes / 60, minutes % 60);
  return buf;
}

}  // namespace

RomStageTimes RomStageTimesOf(const RunSummary& rom, const std::string& source) {
  RomStageTimes t;
  t.source = source;
  for (const StageRecord& st : rom.stages)
    if (st.cycle == 1) t.seconds[int(st.stage)] = st.t_end - st.t_start;
  return t;
}

LiggghtsCost EstimateLiggghtsCost(const LiggghtsDeck& deck, double g, const RomStageTimes* rom) {
  LiggghtsCost c;
  c.ranks = std::max(2, std::min(128, int(std::lround(deck.particles / 3000.0))));
  c.step_core_seconds = double(deck.particles) / kLiggghtsRate;
  auto add = [&](const std::string& name, std::int64_t steps, double step_core_s, const std::string& basis,
                 double rom_s = -1.0) {
    c.parts.push_back({name, steps, double(steps) * deck.dt, rom_s, double(steps) * step_core_s / 3600.0, basis});
    c.core_hours += c.parts.back().core_hours;
  };
  if (deck.settle_max_steps > 0) {
    c.settle_steps = std::int64_t(3.0 * std::sqrt(2.0 * deck.cloud_height / g) / deck.dt);
    add("settling", c.settle_steps, c.step_core_seconds, "estimate: 3 free-fall times of the insertion cloud");
  }
  c.ip_steps = deck.ip_steps;
  if (c.ip_steps > 0) add("initial penetration", c.ip_steps, c.step_core_seconds, "exact");
  if (deck.wished_in_place) {
    // burrow's own settling around the DEM reference's probe (0.32 m deep) took 228,000 and 66,000
    // steps at 1 and 15 g: 0.52 and 0.59 of this free-fall time
    c.wip_settle_steps = std::min(deck.wip_settle_max_steps,
                                  std::int64_t(std::ceil(std::sqrt(2.0 * deck.ip_depth / g) / deck.dt)));
    add("wished in place: the settling around the probe", c.wip_settle_steps, c.step_core_seconds,
        "estimate: one free-fall time over ip.depth, at most dem.settle_max_steps (burrow's DEM reference settled "
        "in 0.52-0.59 of it at 1 and 15 g)");
  }
  if (deck.cycle_chunk > 0) {
    // the staves' overhead on every rank
    c.cycle_step_core_seconds = (double(deck.particles) + c.ranks * kLiggghtsCycleStepOverhead) / kLiggghtsRate;
    const std::int64_t C = deck.cycle_chunk;
    const double T = C * deck.dt;  // [s] one chunk
    c.rom_source = rom ? rom->source : "none";
    add("peak test", (deck.peak_test_chunks + 1) * C, c.cycle_step_core_seconds,
        "exact: out to ER_S " + FormatValue(deck.peak_expansion) + " and back, plus the alignment to a chunk");
    for (int k = 0; k < 6; ++k) {
      const Stage stage = Stage(k);
      const bool force_control = stage == Stage::SE || stage == Stage::TAE;
      const double t_rom = rom ? rom->seconds[k] : -1.0;
      long chunks = deck.stage_max_chunks[k];
      std::string basis;
      if (!force_control) {
        basis = "at most: constant velocity to its limit";
      } else if (t_rom >= 0.0) {
        chunks = std::min(chunks, std::max(1L, long(std::ceil(kRomDurationSafety * t_rom / T))));
        basis = FormatValue(kRomDurationSafety) + " x the ROM's duration" +
                (chunks == deck.stage_max_chunks[k] ? " (capped at the timeout)" : "");
      } else {
        basis = "the timeout (dem.max_stage_time): no ROM duration";
      }
      add(StageName(stage), chunks * C, c.cycle_step_core_seconds, basis, t_rom);
      c.cycle_steps += chunks * C;
    }
    c.cycle_steps += (deck.peak_test_chunks + 1) * C;
  }
  c.wall_hours = std::max(0.25, 2.0 * c.core_hours / c.ranks);  // 50 % parallel efficiency
  return c;
}

std::string DeckRunVars(const LiggghtsDeck& deck, const LiggghtsCost& cost) {
  if (cost.settle_steps <= deck.settle_max_steps) return "";
  return " -var settle_max_steps " + std::to_string(2 * cost.settle_steps);
}

std::string DeckReadme(const LiggghtsDeck& deck, const Scene& sc, const LiggghtsCost& cost, const std::string& cmd,
                       const std::string& out_dir, bool burrow_bed) {
  std::ostringstream r;
  const std::string vars = DeckRunVars(deck, cost);
  r << "# LIGGGHTS deck: " << sc.title << "\n\n"
    << "Written by `" << cmd << "` (every resolved scene key in scene.toml; docs/liggghts.md in burrow).\n\n"
    << "| | |\n|---|---|\n"
    << "| grains | " << deck.particles << (!burrow_bed ? " (inserted and settled by the deck)" : " (burrow's settled bed, bed.data)") << " |\n"
    << "| gravity | " << FormatValue(sc.gravity.g) << " m/s2 (N = " << FormatValue(sc.gravity.N) << ") |\n"
    << "| time step | " << FormatValue(deck.dt) << " s |\n";
  if (deck.settle_max_steps > 0)
    r << "| settling | two friction phases, each until E_kin / (M g d) < dem.settle_ke_ratio, at most "
      << deck.settle_max_steps << " steps (`-var settle_max_steps N`) |\n";
  if (deck.ip_steps > 0)
    r << "| initial penetration | " << deck.ip_steps << " steps: cone point from " << FormatValue(deck.start_above_surface)
      << " m above the surface to " << FormatValue(deck.ip_depth) << " m below at " << FormatValue(deck.ip_velocity)
      << " m/s; forces averaged every " << deck.output_every << " steps into forces.txt |\n";
  if (deck.wished_in_place)
    r << "| installation | wished in place: the closed probe stands with its cone point " << FormatValue(deck.ip_depth)
      << " m below the surface, the grains it overlaps are deleted and the bed settles around it (at most "
      << deck.wip_settle_max_steps << " steps) |\n";
  if (deck.cycle_chunk > 0)
    r << "| cycle | the peak test and one six-stage cycle, the anchors as " << deck.staves << " staves each ("
      << deck.meshes.size() << " meshes), checked every " << deck.cycle_chunk << " steps (a chunk, "
      << FormatValue(deck.cycle_chunk * deck.dt) << " s); a stage longer than " << deck.max_stage_chunks
      << " chunks stops the cycle (timeout); cycle.txt one row per chunk |\n";
  r << "\n## Run\n\n```sh\nmpirun -np 2 liggghts -in in.burrow -echo none -screen /dev/null -log log.liggghts" << vars
    << "\n```\n\n(`-np N` for N ranks; the estimate below is for " << cost.ranks << ".) "
    << "As root, OpenMPI also wants `--allow-run-as-root` (or `OMPI_ALLOW_RUN_AS_ROOT=1 "
       "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1`); on more ranks than cores add `--oversubscribe`. Use `-screen /dev/null`, "
       "not `-screen none`: LIGGGHTS 3.8 (Debian) crashes reading the STL meshes with `-screen none`. "
       "Every `index` variable at the top of in.burrow can be overridden with `-var NAME VALUE` "
       "(e.g. `-var ip_steps 500` for a short trial).";
  if (!vars.empty())
    r << " `" << vars.substr(1) << "`: the settling estimate (below) exceeds the deck's " << deck.settle_max_steps
      << " steps per phase (dem.settle_max_steps), and a phase that hits its limit stops unsettled (`burrow import "
         "liggghts` then reports status not_settled); job.slurm passes it too.";
  r << "\n\nOn a cluster: `sbatch job.slurm` in this folder (" << cost.ranks << " ranks, "
    << SlurmTime(cost.wall_hours) << "; edit the account, partition and module lines for your site). The folder "
       "must be on a file system the compute nodes share; the run writes log.liggghts"
    << (deck.wished_in_place ? "" : ", forces.txt") << (deck.cycle_chunk > 0 ? ", cycle.txt, cone_end*.stl" : "")
    << (deck.ip_steps == 0 && !deck.wished_in_place ? ", bed_settled.data" : "")
    << " into it.\n\n"
    << "## Read the results back\n\nCopy the folder back whole (or at least deck.json, log.liggghts"
    << (deck.wished_in_place ? "" : ", forces.txt") << (deck.cycle_chunk > 0 ? ", cycle.txt" : "")
    << "), then\n\n```sh\nburrow import liggghts " << out_dir << " --json summary.json"
    << (deck.wished_in_place ? "" : " --csv ip.csv") << "\n```\n\n"
    << (deck.cycle_chunk > 0
            ? "writes the summary of `burrow dem --stage cycle`: the installation, F_S,r,peak and the targets, the stage table "
              "with each stage's end criterion, the works; exit status 3 (the summary still written) when the run did "
              "not complete.\n\n"
            : "")
    << "## Cost estimate\n\n"
    << "The grains at LIGGGHTS' measured " << FormatValue(kLiggghtsRate / 1e6)
    << " M particle-steps per CPU second (one process, settled 40,000-grain bed; burrow's "
       "bench/results/liggghts_compare.md): " << Fixed(cost.step_core_seconds * 1e3, 2) << " core-ms per step.";
  if (deck.cycle_chunk > 0) {
    r << " The peak test and the stages move the anchors as staves (" << deck.meshes.size()
      << " meshes, the IP 4): each of their steps costs " << FormatValue(kLiggghtsCycleStepOverhead)
      << " particle-steps more on every rank (measured with the cost probe against the IP in the same run; "
         "burrow's liggghts_job.h), so " << Fixed(cost.cycle_step_core_seconds * 1e3, 2) << " core-ms per step on "
      << cost.ranks << " ranks (" << Fixed(cost.cycle_step_core_seconds / cost.ranks * 1e3, 2)
      << " ms of wall time per step at full efficiency)."
      << "\n\nThe stages' durations are not known before the run: **they are estimates**. SE and TAE (force "
         "control) from burrow's reduced-order model of this scene ("
      << cost.rom_source << ") times " << FormatValue(kRomDurationSafety)
      << " (the DEM's SE took up to twice the ROM's), in whole chunks, at most the timeout; TPO, SC, SR and TAC "
         "move at constant velocity to a limit they cannot pass (the advance limit, the largest expansion), so "
         "their largest duration is counted. The peak test is exact.";
  }
  r << "\n\n| part | steps | simulated [s] | ROM [s] | how | core-hours |\n|---|---|---|---|---|---|\n";
  for (const LiggghtsCostPart& p : cost.parts)
    r << "| " << p.name << " | " << p.steps << " | " << Sci(p.seconds) << " | "
      << (p.rom_seconds >= 0.0 ? Sci(p.rom_seconds) : std::string("")) << " | " << p.basis << " | "
      << Fixed(p.core_hours, 2) << " |\n";
  r << "| **total** | " << cost.settle_steps + cost.ip_steps + cost.wip_settle_steps + cost.cycle_steps << " | | | | **"
    << Fixed(cost.core_hours, 2) << "** |\n";
  r << "\nTotal about " << Fixed(cost.core_hours, 2) << " core-hours; job.slurm asks for " << cost.ranks
    << " ranks and " << SlurmTime(cost.wall_hours) << " (twice the ideal time: 50 % parallel efficiency). "
       "Dilute phases (the falling cloud) and restricted rotation cost less per particle-step than the "
       "measured settled bed.\n";
  if (deck.cycle_chunk > 0)
    r << "\n### Measure the cycle's cost on your machine\n\n"
         "`-var cycle_probe_chunks N` runs the deck through the IP, then N chunks of the peak test's expansion "
         "with every mesh, prints `burrow: cycle probe ... s per step (wall, on this run's ranks)` into "
         "log.liggghts and stops (`grep 'cycle probe' log.liggghts`). Compare it with the "
      << Fixed(cost.cycle_step_core_seconds / cost.ranks * 1e3, 2)
      << " ms per step above on the same ranks: the cycle's " << cost.cycle_steps << " steps x that x the ranks / 3600 "
         "are its core-hours on your machine. On this deck the probe comes after the whole settling and IP; "
         "burrow's small cycle deck measures the same in minutes: `burrow export liggghts scenes/liggghts_cycle.toml "
         "--stage cycle --out small && cd small && mpirun -np 2 liggghts -in in.burrow -echo none -screen /dev/null "
         "-log log.liggghts -var cycle_probe_chunks 10` (docs/liggghts.md).\n";
  return r.str();
}

std::string DeckSlurmJob(const LiggghtsDeck& deck, const LiggghtsCost& cost) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Slurm job for this LIGGGHTS deck (written by burrow export liggghts). Adapt the account,\n"
    << "# partition and module lines to your site; the time is from the README's cost estimate.\n"
    << "#SBATCH --job-name=burrow-liggghts\n"
    << "#SBATCH --ntasks=" << cost.ranks << "\n"
    << "#SBATCH --time=" << SlurmTime(cost.wall_hours) << "\n"
    << "#SBATCH --output=slurm-%j.out\n"
    << "##SBATCH --account=YOUR_ACCOUNT\n##SBATCH --partition=YOUR_PARTITION\n\n"
    << "set -euo pipefail\n"
    << "# module load liggghts openmpi   # site-specific\n"
    << "cd \"$SLURM_SUBMIT_DIR\"\n"
    << "# " << deck.particles << " grains over " << cost.ranks << " ranks\n"
    << "srun liggghts -in in.burrow -echo none -screen /dev/null -log log.liggghts" << DeckRunVars(deck, cost) << "\n"
    << "# then, with the folder back: burrow import liggghts DIR --json summary.json (README.md)\n";
  return s.str();
}


}  // namespace burrow::dem
