// study::RunPaper in the process (src/study/paper.cpp): the six levels, rows whose model values
// and errors follow from the levels' summaries and the published dataset, the files and figure
// specs, the summary and the report; bad options rejected before anything runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "calibration/quantities.h"
#include "common/error.h"
#include "study/paper.h"

namespace {

using namespace burrow;

study::PaperOptions Options() {
  study::PaperOptions o;
  o.scene = std::string(BURROW_SOURCE_DIR) + "/scenes/paper.toml";
  o.params = {std::string(BURROW_SOURCE_DIR) + "/data/calibrated/wang2024.toml"};
  o.no_plots = true;
  return o;
}

TEST(StudyPaper, RowsFollowFromTheLevelsAndTheDataset) {
  std::vector<std::string> progress;
  const study::PaperResult res = study::RunPaper(Options(), [&](const std::string& l) { progress.push_back(l); });
  ASSERT_EQ(res.levels.size(), 6u);
  // one line per gravity and none with a warning (the first names the data it used)
  ASSERT_EQ(progress.size(), 7u);
  EXPECT_NE(progress[0].find("shipped files from"), std::string::npos) << progress[0];
  for (const auto& line : progress) EXPECT_EQ(line.find("warning"), std::string::npos) << line;
  const std::vector<double> N = {1.0 / 6.0, 1.0 / 3.0, 1.0, 5.0, 10.0, 15.0};
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(res.levels[i].N, N[i], 1e-12);
    EXPECT_EQ(res.levels[i].run.status, burrow::RunStatus::Ok);
  }
  int value_rows = 0;
  for (const auto& row : res.rows) {
    if (row.quantity.rfind("spread_", 0) == 0) continue;
    // the row's model value is the observable's value in its level's run
    const auto& level = *std::find_if(res.levels.begin(), res.levels.end(),
                                      [&](const study::PaperLevel& L) { return L.label == row.N_text; });
    const auto& obs = calibration::ObservableNamed(row.quantity);
    if (obs.is_category()) {
      EXPECT_EQ(row.model_category, obs.Category(level.run)) << row.quantity;
      continue;
    }
    ASSERT_TRUE(row.model.has_value()) << row.quantity << " " << row.N_text << ": " << row.note;
    EXPECT_DOUBLE_EQ(*row.model, *obs.Value(level.run)) << row.quantity;
    if (row.kind != "value") continue;
    // the error against the published number
    const Observation* o = FindById(res.dataset, row.id);
    ASSERT_NE(o, nullptr) << row.id;
    EXPECT_DOUBLE_EQ(row.reference, o->value);
    EXPECT_NEAR(row.rel_error, std::abs(*row.model - o->value) / std::abs(o->value), 1e-14) << row.id;
    EXPECT_EQ(*row.within, row.rel_error <= 0.10) << row.id;  // the default tolerance
    // the shipped parameters were fitted to their targets at all six gravities
    const auto& targets = res.fit.targets;
    EXPECT_EQ(row.role, std::find(targets.begin(), targets.end(), row.quantity) != targets.end() ? "fitted" : "predicted")
        << row.id;
    ++value_rows;
  }
  EXPECT_GE(value_rows, 20);
  EXPECT_TRUE(res.fit.known);
  EXPECT_EQ(res.fit.targets.size(), 14u);
  EXPECT_EQ(res.fit.gravities.size(), 6u);
  // the summary: levels, one comparison object per row, no figures listed before they are made
  const nlohmann::json s = study::PaperSummary(res, {});
  EXPECT_EQ(s["levels"].size(), 6u);
  EXPECT_EQ(s["comparison"].size(), res.rows.size());
  EXPECT_TRUE(s["figures"].empty());
  EXPECT_EQ(s["cycles"], res.cycles);
  EXPECT_FALSE(s.contains("nulls"));
  EXPECT_TRUE(res.missing.empty());
  // the files and figure specs
  std::set<std::string> names;
  for (const auto& f : res.files) {
    names.insert(f.name);
    EXPECT_FALSE(f.content.empty()) << f.name;
  }
  for (const char* f : {"scene.toml", "parameters.toml", "levels.csv", "fig5_6_ip.csv", "fig7_anchor.csv",
                        "fig9_tpo.csv", "timeseries.csv", "published_W_tot.csv", "published_fig12.csv"})
    EXPECT_TRUE(names.count(f)) << f;
  EXPECT_EQ(res.figures.size(), 13u);  // Figs. 5a-b, 6a-b, 7a-b, 9, 12, 14a-b and three Table 2 scalings
  for (const auto& spec : res.figures)
    for (const auto& series : spec.series) EXPECT_TRUE(names.count(series.csv)) << spec.name << " " << series.csv;
  // the report names the figures made and what was not rendered
  const std::string report = study::PaperReport(res, {"fig5a_Q_T"}, "");
  EXPECT_NE(report.find("(fig5a_Q_T.png)"), std::string::npos);
  EXPECT_EQ(report.find("(fig5b_Q_T_scaled.png)"), std::string::npos);
  EXPECT_NE(study::PaperReport(res, {}, "not rendered (--no-plots)").find("Figures not rendered (--no-plots)."),
            std::string::npos);
  EXPECT_NE(res.command.find("--no-plots"), std::string::npos);
}

TEST(StudyPaper, BadOptionsAreRejectedBeforeAnyRun) {
  study::PaperOptions o = Options();
  o.sets = {"gravity.N=5"};
  int lines = 0;
  EXPECT_THROW(study::RunPaper(o, [&](const std::string&) { ++lines; }), InputError);
  o = Options();
  o.tolerance = -1.0;
  EXPECT_THROW(study::RunPaper(o, [&](const std::string&) { ++lines; }), InputError);
  o = Options();
  o.params = {"/no/such/file.toml"};
  EXPECT_THROW(study::RunPaper(o, [&](const std::string&) { ++lines; }), InputError);
  EXPECT_EQ(lines, 0);
}

}  // namespace
