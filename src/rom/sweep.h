// Design-space sweeps of the ROM: a design (full grid, Latin hypercube, Sobol sequence) over scene
// parameters, each point one run of the cycle; points run in parallel and results stream out as
// they finish, so an interrupted sweep resumes without redoing or losing any point.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "common/cycle.h"
#include "common/scene.h"

namespace burrow::rom {

struct SweepParameter {
  std::string key;          ///< scene key (docs/scenes.md), a continuous or integer parameter
  double lower = 0.0;       ///< [scene-file unit]
  double upper = 0.0;       ///< [scene-file unit]
  bool log = false;         ///< spacing in log space (lower > 0)
  int count = 5;            ///< grid only: values per parameter (>= 1)
};

struct SweepSpec {
  std::string path;                        ///< the sweep file
  std::string scene;                       ///< base scene
  std::vector<std::string> params_files;   ///< parameter files applied to the scene first
  std::string design = "grid";             ///< "grid", "lhs", "sobol"
  int points = 64;                         ///< lhs / sobol: number of points
  unsigned seed = 1;                       ///< lhs: random seed; sobol: skip = seed - 1 points
  std::vector<SweepParameter> parameters;
};

/// Reads and validates a sweep file (unknown keys are errors with a suggestion; keys and bounds
/// are checked against the scene parameter table).
SweepSpec LoadSweepSpec(const std::string& path);

/// The design: one vector of scene-file values per point, in a fixed order (reproducible).
std::vector<std::vector<double>> SweepDesign(const SweepSpec& spec);

/// The scene of one point (base + the point's values), validated; throws InputError for a point
/// whose combination is inconsistent (the sweep records it as a failed row).
Scene SweepPointScene(const Scene& base, const SweepSpec& spec, const std::vector<double>& values);

/// The names of the scalar outputs of a row, and their values for one run.
const std::vector<std::string>& SweepOutputNames();
std::vector<std::string> SweepOutputs(const RunSummary& run);

/// The Pareto front of a sweep's points for the two design goals, a long advance per cycle and a
/// low energy per metre: the indices of the points no other point beats in both (at least as good
/// in one, better in the other), sorted by advance. Points with a non-finite or non-positive value
/// take no part.
std::vector<size_t> ParetoFront(const std::vector<double>& advance_per_cycle, const std::vector<double>& energy_per_m);

/// The reason word of a row that is not "ok", for counting: its status ("anchor_slip",
/// "no_advance", ...), or for an invalid point (a scene SweepPointScene refused) "invalid_point: "
/// and the first scene key its message names ("invalid_point: probe.shaft_length").
std::string SweepFailureReason(const std::string& status, const std::string& message);

}  // namespace burrow::rom
