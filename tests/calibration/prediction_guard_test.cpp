// The shipped predictions keep their accuracy. Each error is guarded at the value measured when the
// set was shipped: a change to the model that makes any of them worse fails here, one that makes
// it better should lower the number (regenerate the table with scripts/prediction_guard_rows.py).
// - The study: the reduced-order model on the measured soil (data/calibrated/dem_reference_soil.toml,
//   element tests of the study's DEM material), the mechanisms of calibration/predictive_model.toml
//   and the five closures fitted at 1/6 and 15 g (data/calibrated/wang2024_predict.toml, from
//   `burrow calibrate calibration/paper_predict.toml`) predicts 1/3, 1, 5 and 10 g (the held-out
//   table of data/calibrated/wang2024_predict_report.md).
// - The DEM reference: the same soil, the choices of calibration/dem_reference_model.toml, each
//   gravity's bed K0 and the three closures fitted to its 15 g members
//   (data/calibrated/dem_reference_closures.toml, from `burrow calibrate calibration/dem_reference.toml`)
//   against its members (data/dem/reference/dataset.json): the fitted 15 g rows and the predicted 1 g.
// A row whose run gives no value (a failed run) counts as an error of 1.
#include <gtest/gtest.h>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "calibration/quantities.h"
#include "common/dataset.h"
#include "common/scene.h"
#include "rom/cycle.h"

namespace burrow::calibration {
namespace {

struct Guard {
  const char* quantity;
  double N;             ///< [-] gravity multiple
  const char* published;  ///< the observation's published text (identifies range or bound records)
  double error;         ///< [-] the held-out relative error when the set was shipped
};

// measured by burrow calibrate calibration/paper_predict.toml (held-out rows, in its order; printed by
// python3 scripts/prediction_guard_rows.py out/predict/calibration.json)
constexpr Guard kStudyGuards[] = {
    {"F_S_r_target", 1.0 / 3, "616 N", 0.1284},
    {"F_S_r_target", 1.0, "1600 N", 0.0031},
    {"F_S_r_target", 5.0, "7500 N", 0.0040},
    {"F_S_r_target", 10.0, "14900 N", 0.0672},
    {"ER_S_after_SE", 1.0 / 3, "0.147..0.18", 0.1800},
    {"ER_S_after_SE", 1.0 / 3, "<= 0.2", 0.0000},
    {"ER_S_after_SE", 1.0, "0.18", 0.1789},
    {"ER_S_after_SE", 1.0, "0.147..0.18", 0.0000},
    {"ER_S_after_SE", 1.0, "<= 0.2", 0.0000},
    {"ER_S_after_SE", 5.0, "0.147..0.18", 0.1228},
    {"ER_S_after_SE", 5.0, "<= 0.2", 0.0105},
    {"ER_S_after_SE", 10.0, "0.147..0.18", 0.2435},
    {"ER_S_after_SE", 10.0, "<= 0.2", 0.1192},
    {"v_S_r_mean_SE", 1.0 / 3, "0.01 m/s", 0.5134},
    {"v_S_r_mean_SE", 1.0, "0.019 m/s", 0.5069},
    {"v_S_r_mean_SE", 5.0, "0.027 m/s", 0.0276},
    {"v_S_r_mean_SE", 10.0, "0.038 m/s", 0.0641},
    {"tpo_end", 1.0 / 3, "C2", 1.0000},
    {"tpo_end", 1.0, "C2", 1.0000},
    {"tpo_end", 5.0, "C4", 0.0000},
    {"tpo_end", 10.0, "C4", 0.0000},
    {"tpo_advance", 1.0 / 3, "0.02 m", 0.7800},
    {"tpo_advance", 1.0, "0.02 m", 0.7800},
    {"tpo_advance", 5.0, "0.04 m", 0.1100},
    {"tpo_advance", 10.0, "0.04 m", 0.1100},
    {"ER_S_after_TPO", 1.0 / 3, "0.5", 0.2999},
    {"ER_S_after_TPO", 1.0, "0.5", 0.2188},
    {"ER_S_after_TPO", 5.0, "0.5", 0.1842},
    {"ER_S_after_TPO", 10.0, "0.34", 0.1986},
    {"W_TO_share", 1.0 / 3, "0.63..0.67", 0.0000},
    {"W_TO_share", 1.0 / 3, ">= 0.6", 0.0000},
    {"W_TO_share", 1.0, "0.63..0.67", 0.0291},
    {"W_TO_share", 1.0, ">= 0.6", 0.0000},
    {"W_TO_share", 5.0, "0.75..0.795", 0.0022},
    {"W_TO_share", 5.0, ">= 0.6", 0.0000},
    {"W_TO_share", 10.0, "0.75..0.795", 0.0000},
    {"W_TO_share", 10.0, ">= 0.6", 0.0000},
    {"ER_T_after_TAE", 1.0 / 3, "<= 0.5", 0.0000},
    {"ER_T_after_TAE", 1.0, "<= 0.5", 0.0000},
    {"ER_T_after_TAE", 5.0, "<= 0.5", 0.0000},
    {"ER_T_after_TAE", 10.0, "<= 0.5", 0.0000},
};

// measured by burrow calibrate calibration/dem_reference.toml (fitted rows, then held-out; printed
// by python3 scripts/prediction_guard_rows.py --fitted out/calibrate_dem_reference/calibration.json)
constexpr Guard kDemGuards[] = {
    {"F_S_r_target", 15.0, "12115.400655928002 N", 0.0421},
    {"F_S_r_target", 15.0, "9569.54506401692 N", 0.2128},
    {"ER_S_after_SE", 15.0, "0.15727868924217542", 0.0983},
    {"ER_S_after_SE", 15.0, "0.0926521390175221", 0.5306},
    {"v_S_r_mean_SE", 15.0, "0.060120790090964216 m/s", 0.0424},
    {"v_S_r_mean_SE", 15.0, "0.05549884239694966 m/s", 0.0374},
    {"tpo_end", 15.0, "C4", 0.0000},
    {"tpo_end", 15.0, "C4", 0.0000},
    {"tpo_advance", 15.0, "0.03560001586276729 m", 0.0000},
    {"tpo_advance", 15.0, "0.03560001586276729 m", 0.0000},
    {"ER_S_after_TPO", 15.0, "0.2742521245196173", 0.2542},
    {"ER_S_after_TPO", 15.0, "0.17487033416921413", 0.1697},
    {"W_tot", 15.0, "1004.1249110462398 J", 0.0031},
    {"W_tot", 15.0, "1017.3460317663519 J", 0.0160},
    {"W_TO_share", 15.0, "0.9063794306304679", 0.0324},
    {"W_TO_share", 15.0, "0.9254311755794451", 0.0111},
    {"F_S_r_target", 1.0, "868.7087348351323 N", 0.0723},
    {"ER_S_after_SE", 1.0, "0.16652342769899803", 0.2384},
    {"v_S_r_mean_SE", 1.0, "0.01232903565996341 m/s", 0.4046},
    {"tpo_end", 1.0, "C3", 1.0000},
    {"tpo_advance", 1.0, "0.017089302043016785 m", 1.0832},
    {"ER_S_after_TPO", 1.0, "0.3672870843661916", 0.4651},
    {"W_tot", 1.0, "42.01911454492579 J", 0.5886},
    {"W_TO_share", 1.0, "0.6771642062364379", 0.3814},
};

// the room left for rounding across compilers and libm versions (the cycle's events move by
// ~1e-4 under input perturbations at the rounding level, docs/model.md)
constexpr double kRoom = 0.005;

// the guarded error of one row: the observation is found by its published text; a missing model
// value is an error of 1
double RowError(const Dataset& data, const RunSummary& run, const Guard& g) {
  const Observation* obs = nullptr;
  for (const Observation* o : Find(data, g.quantity, g.N))
    if (o->PublishedText() == g.published) obs = o;
  if (!obs) ADD_FAILURE() << g.quantity << " '" << g.published << "' at N = " << g.N << " not in the dataset";
  if (!obs) return INFINITY;
  if (obs->kind == Observation::Kind::Category) {
    auto cat = ModelCategory(run, g.quantity);
    return cat ? Compare(*obs, *cat, g.N).rel_error : 1.0;
  }
  auto v = ModelValue(run, g.quantity);
  return v && std::isfinite(*v) ? Compare(*obs, *v, g.N).rel_error : 1.0;
}

struct Level {
  double N;               ///< [-]
  const char* gravity;    ///< gravity.N as set
  const char* bed_K0;     ///< soil.K0 at this gravity ("" for the scene's)
};

// runs the scene at each level and checks every guard row at it; returns the rows checked
int CheckGuards(const std::string& scene, const std::vector<std::string>& params, const std::string& dataset,
                const std::vector<Level>& levels, const Guard* guards, size_t n) {
  Dataset data = LoadDataset(dataset);
  int checked = 0;
  for (const Level& l : levels) {
    std::vector<std::string> sets = {std::string("gravity.N=") + l.gravity};
    if (*l.bed_K0) sets.push_back(std::string("soil.K0=") + l.bed_K0);
    RunSummary run = rom::RunCycles(LoadSceneWithParams(scene, params, sets).scene);
    for (size_t i = 0; i < n; ++i) {
      const Guard& g = guards[i];
      if (std::fabs(g.N - l.N) > 1e-9) continue;
      const double err = RowError(data, run, g);
      EXPECT_LE(err, g.error + kRoom) << g.quantity << " at N = " << l.N << " against " << g.published
                                      << ": error grew from " << g.error << " (run " << RunStatusName(run.status) << ")";
      ++checked;
    }
  }
  return checked;
}

TEST(PredictionGuard, HeldOutGravitiesOfTheStudyStayAsAccurateAsShipped) {
  const std::string src = BURROW_SOURCE_DIR;
  int checked = CheckGuards(src + "/scenes/paper.toml",
                            {src + "/data/calibrated/dem_reference_soil.toml", src + "/calibration/predictive_model.toml",
                             src + "/data/calibrated/wang2024_predict.toml"},
                            src + "/data/wang2024.json", {{1.0 / 3, "1/3", ""}, {1.0, "1", ""}, {5.0, "5", ""}, {10.0, "10", ""}},
                            kStudyGuards, std::size(kStudyGuards));
  EXPECT_EQ(checked, int(std::size(kStudyGuards)));
}

TEST(PredictionGuard, TheDemReferenceStaysAsAccurateAsShipped) {
  const std::string src = BURROW_SOURCE_DIR;
  // the bed K0 of calibration/dem_reference.toml's gravity settings
  int checked = CheckGuards(src + "/scenes/dem_reference.toml",
                            {src + "/data/calibrated/dem_reference_soil.toml", src + "/calibration/dem_reference_model.toml",
                             src + "/data/calibrated/dem_reference_closures.toml"},
                            src + "/data/dem/reference/dataset.json", {{15.0, "15", "0.5521"}, {1.0, "1", "0.9058"}},
                            kDemGuards, std::size(kDemGuards));
  EXPECT_EQ(checked, int(std::size(kDemGuards)));
}

}  // namespace
}  // namespace burrow::calibration
