// The ensembles' statistics on committed DEM results (the compact cycle's packings at 15 g and 1 g):
// members grouped by gravity, the mean and SD of a quantity against the members' summaries read
// directly, the 95 % interval with Student's t, the Table 2 scaling and the study's value.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "study/dem_ensemble.h"

namespace burrow::study {
namespace {

std::string Data(const std::string& rel) { return std::string(BURROW_SOURCE_DIR) + "/data/dem/" + rel; }

double TargetOf(const std::string& dir) {
  return nlohmann::json::parse(std::ifstream(dir + "/summary.json"))["F_S_r_target"].get<double>();
}

const EnsembleQuantity& Q(const Ensemble& e, const std::string& name) {
  for (const auto& q : e.quantities)
    if (q.name == name) return q;
  throw std::runtime_error("no quantity " + name);
}

TEST(DemEnsemble, GroupsByGravityAndMatchesTheMembersSummaries) {
  const std::vector<std::string> dirs = {Data("N15"), Data("seeds/N15_s2"), Data("seeds/N15_s3"), Data("N1"),
                                         Data("wp/seed2"), Data("wp/seed3"), Data("wp/seed4")};
  const Dataset ds = LoadDataset(std::string(BURROW_SOURCE_DIR) + "/data/wang2024.json");
  const auto ens = SummariseEnsembles(dirs, &ds);
  ASSERT_EQ(ens.size(), 2u);  // one probe, two gravities, in order of gravity
  EXPECT_DOUBLE_EQ(ens[0].N, 1.0);
  EXPECT_DOUBLE_EQ(ens[1].N, 15.0);
  ASSERT_EQ(ens[1].members.size(), 3u);
  // F_S,r,target at 15 g: mean and sample SD of the three summaries
  double v[3], mean = 0.0;
  for (int k = 0; k < 3; ++k) mean += (v[k] = TargetOf(ens[1].members[size_t(k)])) / 3.0;
  double var = 0.0;
  for (double x : v) var += (x - mean) * (x - mean) / 2.0;
  const auto& q = Q(ens[1], "F_S_r_target");
  EXPECT_EQ(q.n, 3);
  EXPECT_NEAR(q.mean, mean, 1e-9 * mean);
  EXPECT_NEAR(q.sd, std::sqrt(var), 1e-9 * mean);
  EXPECT_NEAR(q.ci_half, 4.302652729911275 * std::sqrt(var / 3.0), 1e-6 * mean);  // t(0.975, 2)
  EXPECT_NEAR(q.scaled_mean, mean / 15.0, 1e-9 * mean);                         // a force: / N
  ASSERT_TRUE(q.published.has_value());
  EXPECT_DOUBLE_EQ(*q.published, 21000.0);
  // a velocity scales with N^(1/2)
  const auto& vs = Q(ens[1], "v_S_r_mean_SE");
  EXPECT_NEAR(vs.scaled_mean, vs.mean / std::sqrt(15.0), 1e-12);
  // the 1 g packings: the members that did not finish (wp/seed2 stops in SR on anchor_slip) are
  // counted as incomplete and give no W_tot
  EXPECT_EQ(ens[0].members.size(), 4u);
  EXPECT_LT(ens[0].complete(), 4);
  EXPECT_EQ(Q(ens[0], "W_tot").n, ens[0].complete());
  const std::string md = EnsembleMarkdown(ens, "test");
  EXPECT_NE(md.find("| F_S,r,target | N | 3 |"), std::string::npos) << md;
  const auto j = EnsembleJson(ens);
  EXPECT_EQ(j["ensembles"][1]["quantities"]["F_S_r_target"]["n"], 3);
}

// members that differ in more than the seed are not one ensemble: the reference's 1 g checks (the
// translating cone; the peak test to ER_S 0.25 without the steadiness test) are groups of their own,
// each named by its values that differ from the first one given
TEST(DemEnsemble, MembersOfOtherSettingsAreVariantsNamedByTheirValues) {
  const std::vector<std::string> dirs = {Data("reference/N1/G0.4_peak0.25_s1"), Data("reference/N1/G0.4_translate_s1")};
  const auto ens = SummariseEnsembles(dirs, nullptr);
  ASSERT_EQ(ens.size(), 2u);
  int variants = 0;
  for (const auto& e : ens) {
    ASSERT_EQ(e.members.size(), 1u);
    if (e.members[0] == dirs[0]) {
      EXPECT_EQ(e.variant, "");
      continue;
    }
    ++variants;
    // the translate member also ran its peak test to 0.25 (the default then): only the motion differs
    EXPECT_EQ(e.variant, "probe.cone_motion = translate") << e.variant;
  }
  EXPECT_EQ(variants, 1);
  for (const auto& e : ens) EXPECT_FALSE(e.superseded[0]);
  EXPECT_NE(EnsembleMarkdown(ens, "test").find("### N = 1, d_c = 35.6 mm, probe.cone_motion = translate: 1 member, 1 complete"),
            std::string::npos);
  const EnsembleCurves curves = EnsembleCurveFigures(ens);
  std::set<std::string> names;
  for (const auto& f : curves.data) EXPECT_TRUE(names.insert(f.name).second) << f.name;  // no file written twice
}

// a member whose folder holds superseded.md is listed as superseded (the reference's first members
// ran with C3 and the tip target on the filtered Q_T)
TEST(DemEnsemble, ASupersededMemberIsListedAsSuch) {
  const std::vector<std::string> dirs = {Data("reference/N15/s1"), Data("reference/N1/G0.4_s1")};
  const auto ens = SummariseEnsembles(dirs, nullptr);
  for (const auto& e : ens) {
    ASSERT_EQ(e.superseded.size(), e.members.size());
    EXPECT_EQ(e.superseded[0], std::filesystem::exists(e.members[0] + "/superseded.md")) << e.members[0];
  }
  const std::string md = EnsembleMarkdown(ens, "test");
  EXPECT_NE(md.find("reference/N15/s1 | ok (superseded: superseded.md) |"), std::string::npos) << md;
  EXPECT_EQ(md.find("G0.4_s1 | ok (superseded"), std::string::npos) << md;
  EXPECT_EQ(EnsembleJson(ens)["ensembles"][0]["superseded"].size(), 1u);
}

// The stage curves: one file per ensemble and stage force; each member's column is its own time
// series (the stage's time from its start), the mean is the members' mean at each grid time.
TEST(DemEnsemble, StageCurvesOverlayTheMembersWithTheirMean) {
  const std::vector<std::string> dirs = {Data("N15"), Data("seeds/N15_s2"), Data("seeds/N15_s3")};
  const auto ens = SummariseEnsembles(dirs, nullptr);
  const EnsembleCurves curves = EnsembleCurveFigures(ens);
  const auto& files = curves.data;
  const auto& figs = curves.figures;
  ASSERT_EQ(files.size(), 7u);  // SE F_S,r, TPO Q_T and F_x, TAE, SC, SR, TAC
  EXPECT_EQ(figs.size(), files.size());
  const auto& se = files[0];
  EXPECT_EQ(se.name, "ens_N15_d35p6_SE_F_S_r.csv");
  std::istringstream in(se.content);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header, "t_s,N15_N,N15_s2_N,N15_s3_N,mean_N,mean_minus_sd_N,mean_plus_sd_N,members_in_stage");
  // the first row: t = 0 for every member, the mean of the three
  std::getline(in, line);
  std::vector<double> v;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) v.push_back(cell.empty() ? NAN : std::stod(cell));
  ASSERT_EQ(v.size(), 8u);
  EXPECT_DOUBLE_EQ(v[0], 0.0);
  EXPECT_NEAR(v[4], (v[1] + v[2] + v[3]) / 3.0, 1e-4 * std::abs(v[4]) + 1e-9);
  EXPECT_EQ(v[7], 3.0);
  EXPECT_NE(figs[0].title.find("3 packings"), std::string::npos) << figs[0].title;
}

TEST(DemEnsemble, AFolderThatIsNoDemResultIsNamed) {
  try {
    SummariseEnsembles({std::string(BURROW_SOURCE_DIR) + "/scenes"}, nullptr);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scenes"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace burrow::study
