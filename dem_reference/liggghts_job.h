// What comes with a LIGGGHTS deck besides its input files: the cost estimate, the README with the
// mpirun command, the Slurm job, the import and the cost table, and the Slurm job itself (burrow
// export liggghts; docs/liggghts.md). A cycle deck's estimate counts the peak test (exact) and each
// stage (SE and TAE from the ROM's durations of the same scene, the others to their limits).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/cycle.h"
#include "common/scene.h"
#include "dem_reference/liggghts_deck.h"

namespace burrow::dem {

// [particle-steps per CPU second] LIGGGHTS 3.8 measured on this project's 2-core machine, one
// process on a settled 40,000-grain bed with free rotation (bench/results/liggghts_compare.md,
// "CPU time per step"). The grains' cost of every step of every deck.
constexpr double kLiggghtsRate = 2.94e6;

// [particle-steps per step and rank] the cycle deck's extra work per step (the staves' meshes and
// their motion, the chunk means' force reads, each a reduction over the ranks), in the grains' units
// of kLiggghtsRate, on every rank (the ranks wait for the reductions). Measured with the cost probe
// (-var cycle_probe_chunks 12) on scenes/liggghts_cycle.toml with burrow's settled bed, mpirun -np 2
// on this 2-core machine (2026-12-18, load 4-5 from two DEM jobs and a build), against the IP's
// runs with the probe in the grains in the same LIGGGHTS run, so that the load cancels: 6 staves
// (14 meshes) 9.95 ms per step against the IP's 4.81 ms (+1.07 IP steps), 12 staves (26 meshes)
// 8.90 against 4.19 ms (+1.12); chunk means scatter 2-8x from chunk to chunk, and the overhead did not
// grow with the meshes within that scatter, so it is one per step, not one per mesh: 1.1 x the IP
// step's 3,344 grains / 2 ranks.
constexpr double kLiggghtsCycleStepOverhead = 1840.0;
// [-] the factor on the ROM's duration of a force-controlled stage (SE, TAE): the DEM's SE took up to
// twice the ROM's (docs/rom_vs_dem.md: -51 % at 1/6 g, +96 % the other way on the G x 1 reference)
constexpr double kRomDurationSafety = 3.0;

/// The six stages' simulated durations from burrow's reduced-order model of the deck's scene: the
/// basis of the force-controlled stages' estimates. The caller runs the ROM (dem does not depend on it).
struct RomStageTimes {
  std::array<double, 6> seconds{-1.0, -1.0, -1.0, -1.0, -1.0, -1.0};  ///< [s] SE..TAC of the first cycle; < 0: not reached
  std::string source;  ///< the run they come from (scene, parameter set, status), for the README
};

/// The first cycle's stage durations of a ROM run (`source` as given).
RomStageTimes RomStageTimesOf(const RunSummary& rom, const std::string& source);

/// One part of a deck's run in the cost estimate.
struct LiggghtsCostPart {
  std::string name;               ///< "settling", "initial penetration" (or the wished-in-place settling), "peak test", "SE" .. "TAC"
  std::int64_t steps = 0;         ///< [steps]
  double seconds = 0.0;           ///< [s] simulated time (steps x dt)
  double rom_seconds = -1.0;      ///< [s] the ROM's duration of the stage (< 0: none)
  double core_hours = 0.0;        ///< [h]
  std::string basis;              ///< how the steps were found
};

/// The deck's cost on LIGGGHTS: kLiggghtsRate for the grains of every step, and for the cycle's
/// steps (peak test and stages, the anchors as staves) kLiggghtsCycleStepOverhead more on every rank.
struct LiggghtsCost {
  std::vector<LiggghtsCostPart> parts;          ///< in the order the deck runs them
  std::int64_t settle_steps = 0, ip_steps = 0;  ///< [steps] settling (estimate), initial penetration (exact)
  std::int64_t wip_settle_steps = 0;            ///< [steps] the settling around a wished-in-place probe (estimate)
  std::int64_t cycle_steps = 0;                 ///< [steps] peak test and the six stages (estimate)
  double step_core_seconds = 0.0;               ///< [core-s] per settling or IP step
  double cycle_step_core_seconds = 0.0;         ///< [core-s] per cycle step on `ranks` ranks
  double core_hours = 0.0;                      ///< [h]
  int ranks = 2;                                ///< [-] MPI ranks the job asks for (~3,000 grains each)
  double wall_hours = 0.0;                      ///< [h] at 50 % parallel efficiency
  std::string rom_source;                       ///< the ROM run behind the stage estimates ("" without a cycle)
};

/// Settling: three free-fall times of the insertion cloud's height at gravity g [m/s2] (what
/// burrow's compact beds took, within a factor 2); the initial penetration: the deck's steps. A
/// cycle deck adds the peak test (exact) and each stage: SE and TAE kRomDurationSafety x the ROM's
/// duration in whole chunks, at most the timeout; TPO, SC, SR, TAC the chunks to the limit they move
/// to at constant velocity (LiggghtsCycleDeck::stage_max_chunks). A stage `rom` has no duration for
/// (or no `rom`) counts its largest number of chunks.
LiggghtsCost EstimateLiggghtsCost(const LiggghtsDeck& deck, double g, const RomStageTimes* rom = nullptr);

/// The `-var` overrides the deck needs to run as estimated (" -var settle_max_steps N" when the
/// settling estimate exceeds the deck's limit per phase; "" otherwise).
std::string DeckRunVars(const LiggghtsDeck& deck, const LiggghtsCost& cost);

/// README.md of the deck folder: what it holds, how to run it and read it back, its cost. `cmd` is
/// the export command that wrote it, `out_dir` the folder, `burrow_bed` whether the bed is burrow's.
std::string DeckReadme(const LiggghtsDeck& deck, const Scene& scene, const LiggghtsCost& cost, const std::string& cmd,
                       const std::string& out_dir, bool burrow_bed);

/// job.slurm: the deck as a Slurm job with the ranks and time of the cost estimate.
std::string DeckSlurmJob(const LiggghtsDeck& deck, const LiggghtsCost& cost);

}  // namespace burrow::dem
