// The paper comparison's rows (src/study/comparison.cpp) from a small hand-written dataset and
// hand-built summaries: relative and signed errors, within-tolerance, ranges, categories,
// model-only rows, the spreads of the Table 2-normalised values, and the table text.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "common/dataset.h"
#include "study/comparison.h"
#include "summaries.h"

namespace {

using namespace burrow;
using study::ComparisonRow;
using study::PaperLevel;

const std::vector<double> kN = {1.0 / 6.0, 1.0 / 3.0, 1.0, 5.0, 10.0, 15.0};
const std::vector<std::string> kLabels = {"1/6", "1/3", "1", "5", "10", "15"};

Dataset MakeDataset() {
  return ParseDataset(R"({
    "citation": "test",
    "observations": [
      {"id": "F@1", "quantity": "F_S_r_target", "N": 1, "value": 2000, "unit": "N", "source": "s"},
      {"id": "ER@1", "quantity": "ER_S_after_SE", "N": 1, "range": [1.15, 1.2], "unit": "-", "source": "s"},
      {"id": "ERb@1", "quantity": "ER_S_after_SE", "N": 1, "bound": {"max": 2}, "unit": "-", "source": "s"},
      {"id": "tpo@1", "quantity": "tpo_end", "N": 1, "category": "C2", "unit": "", "source": "s"},
      {"id": "se@1", "quantity": "se_end", "N": 1, "category": "C1", "unit": "", "source": "s"},
      {"id": "spread_forces@all", "quantity": "spread_forces", "N": [0.16666666666666666, 0.3333333333333333, 1, 5, 10, 15],
       "value": 0.25, "unit": "-", "source": "s"},
      {"id": "spread_ip_forces@all", "quantity": "spread_ip_forces",
       "N": [0.16666666666666666, 0.3333333333333333, 1, 5, 10, 15], "bound": {"max": 0.08}, "unit": "-", "source": "s"},
      {"id": "spread_energy@all", "quantity": "spread_energy", "N": [0.16666666666666666, 0.3333333333333333, 1, 5, 10, 15],
       "value": 0.33, "unit": "-", "source": "s"},
      {"id": "W@1/6", "quantity": "W_tot", "N": 0.16666666666666666, "value": 10, "unit": "J", "source": "s"},
      {"id": "W@15", "quantity": "W_tot", "N": 15, "value": 1200, "unit": "J", "source": "s"}
    ]})",
                      "test dataset");
}

PaperLevel Level(size_t i) {
  PaperLevel L;
  L.label = kLabels[i];
  L.N = kN[i];
  L.run = burrow_test::MakeRun(false);
  L.run.gravity = GravityFromN(kN[i]);
  return L;
}

TEST(Comparison, ValueRowHasTheRelativeErrorAgainstThePublishedNumber) {
  const Dataset ds = MakeDataset();
  PaperLevel L = Level(2);
  L.run.F_S_r_target = 1500.0;  // published 2000 N: -25 %
  ComparisonRow row = study::RowFor("F_S_r_target", L, study::FindSorted(ds, "F_S_r_target", 1.0).at(0), 0.3);
  EXPECT_EQ(row.kind, "value");
  EXPECT_EQ(row.id, "F@1");
  EXPECT_DOUBLE_EQ(*row.model, 1500.0);
  EXPECT_DOUBLE_EQ(row.reference, 2000.0);
  EXPECT_DOUBLE_EQ(row.rel_error, 0.25);
  EXPECT_DOUBLE_EQ(row.signed_error, -0.25);
  EXPECT_EQ(row.within, true);
  row = study::RowFor("F_S_r_target", L, study::FindSorted(ds, "F_S_r_target", 1.0).at(0), 0.2);
  EXPECT_EQ(row.within, false);
  auto json = study::RowJson(row);
  EXPECT_DOUBLE_EQ(json["rel_error"].get<double>(), 0.25);
  EXPECT_EQ(json["published"], 2000.0);
  EXPECT_EQ(json["within"], false);
  // the table says it as a percentage
  auto cells = study::TableCells({row}, true);
  ASSERT_EQ(cells.size(), 1u);
  EXPECT_EQ(cells[0].error, "-25.0%");
  EXPECT_EQ(cells[0].within, "NO");
  EXPECT_EQ(cells[0].published, "2000");
}

TEST(Comparison, RangeBoundAndCategoryRows) {
  const Dataset ds = MakeDataset();
  PaperLevel L = Level(2);  // ER_S after SE = 1.1 (summaries.h), below the range [1.15, 1.2]
  auto obs = study::FindSorted(ds, "ER_S_after_SE", 1.0);
  ASSERT_EQ(obs.size(), 2u);
  EXPECT_EQ(obs[0]->id, "ER@1");  // the range is more specific than the bound
  ComparisonRow range = study::RowFor("ER_S_after_SE", L, obs[0], 0.25);
  EXPECT_DOUBLE_EQ(range.reference, 1.15);  // the nearest admissible number
  EXPECT_NEAR(range.rel_error, 0.05 / 1.15, 1e-12);
  EXPECT_NEAR(range.signed_error, -0.05 / 1.15, 1e-12);
  EXPECT_EQ(range.within, false);
  EXPECT_EQ(study::TableCells({range}, true).at(0).error, "-4.3% outside");
  ComparisonRow bound = study::RowFor("ER_S_after_SE", L, obs[1], 0.25);
  EXPECT_EQ(bound.within, true);
  EXPECT_DOUBLE_EQ(bound.rel_error, 0.0);
  // the model's TPO ended on C4; the paper says C2
  ComparisonRow tpo = study::RowFor("tpo_end", L, study::FindSorted(ds, "tpo_end", 1.0).at(0), 0.25);
  EXPECT_TRUE(tpo.is_category);
  EXPECT_EQ(tpo.model_category.value_or(""), "C4");
  EXPECT_DOUBLE_EQ(tpo.rel_error, 1.0);
  EXPECT_EQ(tpo.within, false);
  EXPECT_EQ(study::TableCells({tpo}, true).at(0).error, "MISMATCH");
  ComparisonRow se = study::RowFor("se_end", L, study::FindSorted(ds, "se_end", 1.0).at(0), 0.25);
  EXPECT_DOUBLE_EQ(se.rel_error, 0.0);
  EXPECT_EQ(se.within, true);
}

TEST(Comparison, ModelOnlyAndMissingValues) {
  PaperLevel L = Level(2);
  ComparisonRow row = study::RowFor("W_tot", L, nullptr, 0.25);
  EXPECT_EQ(row.kind, "none");
  EXPECT_DOUBLE_EQ(*row.model, 50.0);
  EXPECT_TRUE(std::isnan(row.rel_error));
  EXPECT_FALSE(row.within.has_value());
  EXPECT_EQ(study::TableCells({row}, true).at(0).error, "model only");
  // a run that stopped in TPO: no TAE value, and the note says why
  L.run.stages.resize(2);
  L.run.cycles_completed = 0;
  L.run.status = burrow::RunStatus::AnchorSlip;
  row = study::RowFor("ER_T_after_TAE", L, nullptr, 0.25);
  EXPECT_FALSE(row.model.has_value());
  EXPECT_EQ(row.note, "model value does not exist: no cycle completed (status anchor_slip)");
  EXPECT_TRUE(study::RowJson(row)["model"].is_null());
}

TEST(Comparison, SpreadsOfTheNormalisedValues) {
  const Dataset ds = MakeDataset();
  // F_S,r,target = 1000 N x N x f_i: the Table 2-normalised values are 1000 f_i
  const std::vector<double> f = {1.0, 0.9, 0.8, 1.0, 1.1, 1.2};
  // Q_T / N spread 0.05, Q_S / N spread 0.1: the IP spread is the larger
  const std::vector<double> qt = {1.0, 1.0, 0.95, 1.0, 1.0, 1.0}, qs = {1.0, 0.9, 1.0, 1.0, 1.0, 1.0};
  std::vector<PaperLevel> levels;
  for (size_t i = 0; i < kN.size(); ++i) {
    PaperLevel L = Level(i);
    L.run.F_S_r_target = 1000.0 * kN[i] * f[i];
    L.run.ip.Q_T_end = 500.0 * kN[i] * qt[i];
    L.run.ip.Q_S_max = 40.0 * kN[i] * qs[i];
    L.run.work = Works{50.0 * kN[i], 0, 0, 0, 0, 0, 0};  // W_tot / N the same everywhere
    levels.push_back(L);
  }
  std::vector<ComparisonRow> rows = study::SpreadRows(ds, levels, 0.25);
  ASSERT_EQ(rows.size(), 3u);  // dataset order of the definitions: IP forces, forces, energy
  const ComparisonRow &ip = rows[0], &forces = rows[1], &energy = rows[2];
  EXPECT_EQ(ip.quantity, "spread_ip_forces");
  EXPECT_NEAR(*ip.model, 0.1, 1e-12);
  EXPECT_EQ(ip.within, false);  // bound <= 0.08
  EXPECT_EQ(ip.N_text, "all");
  EXPECT_EQ(forces.quantity, "spread_forces");
  EXPECT_NEAR(*forces.model, (1.2 - 0.8) / 1.2, 1e-12);
  EXPECT_NEAR(forces.signed_error, ((1.2 - 0.8) / 1.2 - 0.25) / 0.25, 1e-12);
  EXPECT_EQ(forces.within, false);  // +33 %
  EXPECT_NEAR(*energy.model, 0.0, 1e-12);
  EXPECT_NEAR(energy.rel_error, 1.0, 1e-12);
  // the published spread of W_tot / N from its two single values: 60 and 80 J at 1 g
  int n = 0;
  EXPECT_NEAR(study::PublishedSpread(ds, "W_tot", Dimension::Energy, &n), (80.0 - 60.0) / 80.0, 1e-12);
  EXPECT_EQ(n, 2);
  // a level without a completed cycle: no energy spread, and the note says why
  levels[3].run.cycles_completed = 0;
  rows = study::SpreadRows(ds, levels, 0.25);
  EXPECT_FALSE(rows[2].model.has_value());
  EXPECT_NE(rows[2].note.find("no cycle completed"), std::string::npos) << rows[2].note;
  EXPECT_TRUE(rows[1].model.has_value());
}

TEST(Comparison, BuildRowsMarksTheMostSpecificStatementPrimary) {
  const Dataset ds = MakeDataset();
  std::vector<PaperLevel> levels;
  for (size_t i = 0; i < kN.size(); ++i) levels.push_back(Level(i));
  std::vector<ComparisonRow> rows = study::BuildRows(ds, levels, 0.25);
  int er_rows = 0;
  for (const auto& r : rows) {
    if (r.quantity != "ER_S_after_SE" || r.N_text != "1") continue;
    ++er_rows;
    EXPECT_EQ(r.primary, r.id == "ER@1") << r.id;
  }
  EXPECT_EQ(er_rows, 2);
  // 23 paper observables at 6 levels, one extra statement (the bound), 3 spreads
  EXPECT_EQ(rows.size(), 23u * 6u + 1u + 3u);
  const std::string table = study::TextTable(study::TableCells(rows, true));
  EXPECT_NE(table.find("F_S_r_target          N     1    2000           1600        -20.0%           yes"),
            std::string::npos)
      << table;
}

// each compared row's role from the parameters' calibration record: a target at a fitted gravity
// is fitted, a target at a held-out gravity or a quantity that was no target is predicted, rows
// without a published statement have none; without a record no row has one
TEST(Comparison, RowsAreFittedOrPredictedByTheCalibrationRecord) {
  const Dataset ds = MakeDataset();
  std::vector<PaperLevel> levels;
  for (size_t i = 0; i < kN.size(); ++i) levels.push_back(Level(i));
  CalibrationRecord rec;
  rec.spec = "calibration/x.toml";
  rec.targets = "F_S_r_target, ER_S_after_SE, spread_forces";
  rec.gravities = "1/6, 15";
  const study::FitRecord fit = study::FitRecordOf(rec);
  ASSERT_TRUE(fit.known);
  ASSERT_EQ(fit.gravities.size(), 2u);
  EXPECT_NEAR(fit.gravities[0], 1.0 / 6.0, 1e-15);
  EXPECT_TRUE(fit.Fitted("F_S_r_target", nlohmann::json(1.0 / 6.0)));
  EXPECT_FALSE(fit.Fitted("F_S_r_target", nlohmann::json(1.0)));                // held out
  EXPECT_FALSE(fit.Fitted("W_tot", nlohmann::json(15.0)));                      // no target
  EXPECT_TRUE(fit.Fitted("ER_S_after_SE", nlohmann::json::array({1.0, 15.0})));  // across gravities, one fitted
  EXPECT_TRUE(fit.Fitted("spread_forces", nlohmann::json::array({1.0})));
  int fitted = 0, predicted = 0;
  for (const auto& r : study::BuildRows(ds, levels, 0.25, fit)) {
    if (r.kind == "none") {
      EXPECT_EQ(r.role, "") << r.quantity;
      continue;
    }
    EXPECT_EQ(r.role, fit.Fitted(r.quantity, r.N) ? "fitted" : "predicted") << r.quantity << " " << r.N_text;
    (r.role == "fitted" ? fitted : predicted)++;
  }
  EXPECT_GT(fitted, 0);
  EXPECT_GT(predicted, 0);
  for (const auto& r : study::BuildRows(ds, levels, 0.25)) EXPECT_EQ(r.role, "");  // no record
  EXPECT_FALSE(study::FitRecordOf(CalibrationRecord{}).known);
}

TEST(Comparison, FmtSaysWhatIsNotANumber) {
  EXPECT_EQ(study::Fmt(NAN), "n/a");
  EXPECT_EQ(study::Fmt(INFINITY), "inf");
  EXPECT_EQ(study::Fmt(1234.5678), "1235");
  EXPECT_EQ(study::SpreadOf({2.0, 4.0, 3.0}), 0.5);
}

}  // namespace
