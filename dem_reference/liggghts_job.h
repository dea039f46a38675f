// What comes with a LIGGGHTS deck besides its input files: the cost estimate, the README with the
// mpirun command and the cost table, and a Slurm job (burrow export liggghts; docs/liggghts.md).
#pragma once

#include <cstdint>
#include <string>

#include "common/scene.h"
#include "dem_reference/liggghts_deck.h"

namespace burrow::dem {

// [particle-steps per CPU second] LIGGGHTS 3.8 measured on this project's 2-core machine, one
// process on a settled 40,000-grain bed with free rotation (bench/results/liggghts_compare.md,
// "CPU time per step"). The basis of every cost estimate.
constexpr double kLiggghtsRate = 2.94e6;

/// The deck's cost on LIGGGHTS at kLiggghtsRate.
struct LiggghtsCost {
  std::int64_t settle_steps = 0, ip_steps = 0;  ///< [steps] settling (estimate), initial penetration (exact)
  double core_hours = 0.0;                      ///< [h]
  int ranks = 2;                                ///< [-] MPI ranks the job asks for (~3,000 grains each)
  double wall_hours = 0.0;                      ///< [h] at 50 % parallel efficiency
};

/// Settling: three free-fall times of the insertion cloud's height at gravity g [m/s2] (what
/// burrow's compact beds took, within a factor 2); the initial penetration: the deck's steps.
LiggghtsCost EstimateLiggghtsCost(const LiggghtsDeck& deck, double g);

/// README.md of the deck folder: what it holds, how to run it and read it back, its cost. `cmd` is
/// the export command that wrote it, `out_dir` the folder, `burrow_bed` whether the bed is burrow's.
std::string DeckReadme(const LiggghtsDeck& deck, const Scene& scene, const LiggghtsCost& cost, const std::string& cmd,
                       const std::string& out_dir, bool burrow_bed);

/// job.slurm: the deck as a Slurm job with the ranks and time of the cost estimate.
std::string DeckSlurmJob(const LiggghtsDeck& deck, const LiggghtsCost& cost);

}  // namespace burrow::dem
