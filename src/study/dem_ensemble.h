// The DEM reference's ensembles (docs/dem_reference.md): `burrow dem` result folders grouped by
// gravity and probe diameter; for each numeric observable of the ROM-DEM comparison and of the
// paper table (calibration/quantities.h) the members' values, their mean, sample standard deviation and the 95 % confidence
// interval of the mean (Student t with n - 1 degrees of freedom), the same normalised to 1 g with
// the study's Table 2 factors, and the published value at that gravity (data/wang2024.json) where
// the study gives one number. Members that did not finish the cycle are listed with their status and
// enter only the quantities of the stages they completed.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/dataset.h"
#include "study/figure.h"

namespace burrow::study {

/// One observable over one ensemble.
struct EnsembleQuantity {
  std::string name, label, unit;       ///< the observable's (calibration/quantities.h)
  std::vector<std::optional<double>> values;  ///< per member, in member order; nullopt: not produced
  int n = 0;                           ///< [-] members that produce it
  double mean = 0.0, sd = 0.0;         ///< [unit] (sd 0 when n < 2)
  double ci_half = 0.0;                ///< [unit] t_{0.975, n-1} sd / sqrt(n); NaN when n < 2
  double scaled_mean = 0.0;            ///< [unit at 1 g] mean x N^-k (Table 2; k of the dimension)
  std::optional<double> published;     ///< [unit] the study's single value at this gravity
  std::string published_id;            ///< its record id
  /// [-] ci_half / |mean| (NaN when n < 2 or mean = 0)
  double RelativeHalfWidth() const;
};

/// One ensemble: the members at one gravity with one probe diameter.
struct Ensemble {
  double N = 1.0;                      ///< [-] gravity multiple
  double cone_diameter = 0.0;          ///< [m] probe.cone_diameter
  /// "" for the ensemble (the largest group at its gravity and diameter; of equal ones, the one whose
  /// first folder was given first), else the scene values in
  /// which this group of members differs from it, e.g. "probe.cone_motion = translate"
  std::string variant;
  std::vector<std::string> members;    ///< result folders
  std::vector<std::string> status;     ///< each member's summary status ("ok", ...)
  std::vector<std::string> stage_ends; ///< each member's stage ends, e.g. "SE:C1 TPO:C4 TAE:C5 ..."
  /// each member's folder holds superseded.md: it ran under cycle rules changed since (the file says
  /// which of its stages still stand); listed as such, its numbers still enter the statistics
  std::vector<bool> superseded;
  std::vector<EnsembleQuantity> quantities;
  int complete() const;                ///< [-] members that finished all six stages
};

/// Reads the result folders (each with summary.json and the resolved scene.toml), groups them by
/// gravity.N, probe.cone_diameter and every other scene value but dem.seed (and the output-only
/// dem.threads, checkpoint_every, vtk_every, record_every) and computes each group's statistics. `published`: the
/// dataset the means are set against (nullptr: none). Ensembles in order of diameter, then gravity, then their values.
/// InputError naming the folder for a missing or malformed result.
std::vector<Ensemble> SummariseEnsembles(const std::vector<std::string>& dirs, const Dataset* published);

/// The tables (markdown): per ensemble, the members and their stage ends, then one row per
/// quantity with the mean, SD, 95 % CI, half-width / mean, the Table 2-scaled mean and the study's.
std::string EnsembleMarkdown(const std::vector<Ensemble>& ensembles, const std::string& command);

/// The force-time curves of each stage overlaid across an ensemble's members (their timeseries.csv,
/// each read once) with the ensemble's band: per ensemble and stage, the stage's controlling force
/// (SE F_S,r, TPO Q_T and F_x, TAE F_Tcyl,r, SC F_S,r, SR Q_S, TAC F_Tcyl,r) against the time since
/// the stage began, each member's curve and, on a common grid (the times of the member longest in
/// the stage), the mean and mean +- SD of the members still in the stage. Data files
/// ens_N<N>_d<d_c mm>_<stage>_<force>.csv and their figures. Members without a time series are left
/// out of the curves.
struct EnsembleCurves {
  std::vector<OutputFile> data;
  std::vector<PlotSpec> figures;
};
EnsembleCurves EnsembleCurveFigures(const std::vector<Ensemble>& ensembles);

/// The same as JSON: {"ensembles": [{"N", "cone_diameter", "members", "status", "quantities": {name:
/// {"unit", "n", "mean", "sd", "ci95_half", "scaled_mean", "values", "published"}}}]} (NaN as null).
nlohmann::json EnsembleJson(const std::vector<Ensemble>& ensembles);

}  // namespace burrow::study
