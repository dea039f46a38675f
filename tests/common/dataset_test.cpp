// Tests for the published dataset (data/wang2024.json) and its loader (src/common/dataset.h):
// the shipped file loads, covers every reported quantity at every gravity the paper reports it
// for, uses SI units, holds plausible numbers and the trends the paper states; the loader rejects
// bad files with messages naming the file, the record and the field; Compare() handles each kind.
#include "common/dataset.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "common/error.h"
#include "common/output.h"

namespace burrow {
namespace {

using ::testing::HasSubstr;
using Kind = Observation::Kind;

const std::string kDataDir = std::string(BURROW_SOURCE_DIR) + "/data";
const std::string kDatasetPath = kDataDir + "/wang2024.json";

constexpr double kSixth = 1.0 / 6.0;
constexpr double kThird = 1.0 / 3.0;
const std::vector<double> kAll = {kSixth, kThird, 1.0, 5.0, 10.0, 15.0};
const std::vector<double> kLow = {kSixth, kThird, 1.0};
const std::vector<double> kHigh = {5.0, 10.0, 15.0};

const Dataset& Shipped() {
  static const Dataset ds = LoadDataset(kDatasetPath);
  return ds;
}

std::string NText(double n) {
  std::ostringstream s;
  s << n;
  return s.str();
}

/// The one record of `quantity` of `kind` that applies at N (fails the test if none or several).
const Observation* One(const std::string& quantity, double N, Kind kind) {
  std::vector<const Observation*> hits;
  for (const Observation* o : Find(Shipped(), quantity, N))
    if (o->kind == kind) hits.push_back(o);
  EXPECT_EQ(hits.size(), 1u) << quantity << " (" << KindName(kind) << ") at N = " << NText(N);
  return hits.size() == 1 ? hits[0] : nullptr;
}

// ---------------------------------------------------------------------------------------------
// the shipped dataset

TEST(ShippedDataset, Loads) {
  const Dataset& ds = Shipped();
  EXPECT_EQ(ds.name, "wang2024");
  EXPECT_THAT(ds.citation, HasSubstr("Gravity effects on a bio-inspired self-burrowing probe in granular soils"));
  EXPECT_THAT(ds.citation, HasSubstr("Wang"));
  EXPECT_FALSE(ds.description.empty());
  EXPECT_FALSE(ds.units.empty());
  EXPECT_GE(ds.observations.size(), 50u);
  EXPECT_TRUE(ds.setup.is_object());
  EXPECT_FALSE(ds.setup.empty());
  EXPECT_TRUE(ds.claims.is_array());
  EXPECT_FALSE(ds.claims.empty());
}

TEST(ShippedDataset, DefaultPathFindsTheShippedFile) {
  const char* old = std::getenv("BURROW_DATA_DIR");
  std::string saved = old ? old : "";
  unsetenv("BURROW_DATA_DIR");
  std::string path = DefaultDatasetPath();
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  EXPECT_TRUE(std::filesystem::equivalent(path, kDatasetPath)) << path;
  EXPECT_EQ(LoadDataset(path).observations.size(), Shipped().observations.size());

  setenv("BURROW_DATA_DIR", "/some/other/dir", 1);
  EXPECT_EQ(DefaultDataDir(), "/some/other/dir");
  EXPECT_EQ(DefaultDatasetPath(), "/some/other/dir/wang2024.json");
  if (old) {
    setenv("BURROW_DATA_DIR", saved.c_str(), 1);
  } else {
    unsetenv("BURROW_DATA_DIR");
  }
}

TEST(ShippedDataset, IdsUniqueAndRecordsComplete) {
  std::set<std::string> ids;
  for (const Observation& o : Shipped().observations) {
    EXPECT_TRUE(ids.insert(o.id).second) << "duplicate id " << o.id;
    EXPECT_FALSE(o.quantity.empty()) << o.id;
    EXPECT_FALSE(o.N.empty()) << o.id;
    // every source names a section and quotes the paper
    EXPECT_THAT(o.source, ::testing::ContainsRegex("^(Sec\\.|Table)")) << o.id;
    EXPECT_THAT(o.source, HasSubstr("'")) << o.id;
    // ids carry their quantity
    EXPECT_EQ(o.id.rfind(o.quantity, 0), 0u) << o.id;
    for (double n : o.N) {
      bool known = std::any_of(kAll.begin(), kAll.end(), [n](double g) { return std::fabs(g - n) < 1e-12; });
      EXPECT_TRUE(known) << o.id << ": N = " << NText(n) << " is not one of the six simulated gravities";
    }
  }
}

// every quantity the paper reports, at every gravity it reports it for
TEST(ShippedDataset, CoversEveryReportedQuantityAndGravity) {
  struct Need {
    std::string quantity;
    std::vector<double> N;
    Kind kind;
  };
  const std::vector<Need> needs = {
      {"ip_velocity", kAll, Kind::Value},
      {"ip_depth", kAll, Kind::Value},
      {"spread_ip_forces", kAll, Kind::Bound},
      {"se_end", kAll, Kind::Category},
      {"F_S_r_target", kAll, Kind::Value},
      {"ER_S_after_SE", {1.0}, Kind::Value},
      {"ER_S_after_SE", kAll, Kind::Range},
      {"ER_S_after_SE", kAll, Kind::Bound},
      {"v_S_r_mean_SE", kAll, Kind::Value},
      {"tpo_advance", kAll, Kind::Value},
      {"tpo_duration", kAll, Kind::Value},
      {"ER_S_after_TPO", kAll, Kind::Value},
      {"tpo_end", kAll, Kind::Category},
      {"v_S_r_mean_TPO", kAll, Kind::Value},
      {"tae_end", {1.0}, Kind::Category},
      {"ER_T_increase_TAE", {1.0}, Kind::Value},
      {"ER_T_after_TAE", kAll, Kind::Bound},
      {"ER_T_increase_SC", {1.0}, Kind::Value},
      {"advance_per_cycle", {1.0}, Kind::Value},
      {"advance_3_cycles", {1.0}, Kind::Value},
      {"W_tot", {kSixth, 15.0}, Kind::Value},
      {"W_TO_share", kAll, Kind::Range},
      {"W_TO_share", kAll, Kind::Bound},
      {"W_SE_share", kAll, Kind::Range},
      {"W_TO_plus_W_SE_share", kAll, Kind::Bound},
      {"spread_forces", kAll, Kind::Value},
      {"spread_velocities", kAll, Kind::Value},
      {"spread_energy", kAll, Kind::Value},
  };
  std::set<std::string> needed;
  for (const Need& need : needs) {
    needed.insert(need.quantity);
    for (double n : need.N) One(need.quantity, n, need.kind);
  }
  // and no quantity in the file that this list forgets
  for (const std::string& q : Quantities(Shipped())) EXPECT_TRUE(needed.count(q)) << "untested quantity " << q;
  // W_tot is given in the text at 1/6 g and 15 g only
  EXPECT_EQ(FindAll(Shipped(), "W_tot").size(), 2u);
}

TEST(ShippedDataset, PublishedNumbersAsInThePaper) {
  auto values = [](const std::string& q) {
    std::vector<double> out;
    for (double n : kAll)
      if (const Observation* o = One(q, n, Kind::Value)) out.push_back(o->value);
    return out;
  };
  // Sec. 4.2: 0.264, 0.616, 1.6, 7.5, 14.9, 21 kN
  EXPECT_EQ(values("F_S_r_target"), (std::vector<double>{264, 616, 1600, 7500, 14900, 21000}));
  // Sec. 4.2: 0.008, 0.01, 0.019, 0.027, 0.038, 0.037 m/s
  EXPECT_EQ(values("v_S_r_mean_SE"), (std::vector<double>{0.008, 0.01, 0.019, 0.027, 0.038, 0.037}));
  // Sec. 4.3: 0.0176, 0.0195, 0.0181, 0.0084, 0.0046, 0.004 m/s
  EXPECT_EQ(values("v_S_r_mean_TPO"), (std::vector<double>{0.0176, 0.0195, 0.0181, 0.0084, 0.0046, 0.004}));
  // Sec. 4.3: low gravity 50 % (C2); 5, 10, 15 g: 50 %, 34 %, 32 %
  EXPECT_EQ(values("ER_S_after_TPO"), (std::vector<double>{0.5, 0.5, 0.5, 0.5, 0.34, 0.32}));
  EXPECT_EQ(values("tpo_advance"), (std::vector<double>{0.02, 0.02, 0.02, 0.04, 0.04, 0.04}));
  EXPECT_EQ(values("tpo_duration"), (std::vector<double>{0.4, 0.4, 0.4, 0.8, 0.8, 0.8}));
  EXPECT_EQ(One("W_tot", kSixth, Kind::Value)->value, 10.14);
  EXPECT_EQ(One("W_tot", 15.0, Kind::Value)->value, 1341.26);

  const Observation* er_se = One("ER_S_after_SE", 5.0, Kind::Range);
  EXPECT_EQ(er_se->lo, 0.147);
  EXPECT_EQ(er_se->hi, 0.18);
  for (double n : kLow) EXPECT_EQ(One("tpo_end", n, Kind::Category)->category, "C2");
  for (double n : kHigh) EXPECT_EQ(One("tpo_end", n, Kind::Category)->category, "C4");
  for (double n : kAll) EXPECT_EQ(One("se_end", n, Kind::Category)->category, "C1");
  const Observation* to_low = One("W_TO_share", 1.0, Kind::Range);
  const Observation* to_high = One("W_TO_share", 10.0, Kind::Range);
  const Observation* se_low = One("W_SE_share", kThird, Kind::Range);
  const Observation* se_high = One("W_SE_share", 15.0, Kind::Range);
  EXPECT_EQ(std::make_pair(to_low->lo, to_low->hi), std::make_pair(0.63, 0.67));
  EXPECT_EQ(std::make_pair(to_high->lo, to_high->hi), std::make_pair(0.75, 0.795));
  EXPECT_EQ(std::make_pair(se_low->lo, se_low->hi), std::make_pair(0.25, 0.29));
  EXPECT_EQ(std::make_pair(se_high->lo, se_high->hi), std::make_pair(0.087, 0.15));
  EXPECT_EQ(One("W_TO_plus_W_SE_share", 5.0, Kind::Bound)->lo, 0.9);
  EXPECT_EQ(One("spread_forces", 1.0, Kind::Value)->value, 0.22);
  EXPECT_EQ(One("spread_velocities", 1.0, Kind::Value)->value, 0.40);
  EXPECT_EQ(One("spread_energy", 1.0, Kind::Value)->value, 0.33);
  EXPECT_EQ(One("advance_3_cycles", 1.0, Kind::Value)->value, 0.095);
}

TEST(ShippedDataset, UnitsAreTheExpectedSIOnes) {
  const std::map<std::string, std::string> unit = {
      {"ip_velocity", "m/s"},      {"ip_depth", "m"},           {"spread_ip_forces", "-"},
      {"se_end", ""},              {"F_S_r_target", "N"},       {"ER_S_after_SE", "-"},
      {"v_S_r_mean_SE", "m/s"},    {"tpo_advance", "m"},        {"tpo_duration", "s"},
      {"ER_S_after_TPO", "-"},     {"tpo_end", ""},             {"v_S_r_mean_TPO", "m/s"},
      {"tae_end", ""},             {"ER_T_increase_TAE", "-"},  {"ER_T_after_TAE", "-"},
      {"ER_T_increase_SC", "-"},   {"advance_per_cycle", "m"},  {"advance_3_cycles", "m"},
      {"W_tot", "J"},              {"W_TO_share", "-"},         {"W_SE_share", "-"},
      {"W_TO_plus_W_SE_share", "-"}, {"spread_forces", "-"},    {"spread_velocities", "-"},
      {"spread_energy", "-"},
  };
  for (const Observation& o : Shipped().observations) {
    auto it = unit.find(o.quantity);
    ASSERT_NE(it, unit.end()) << o.id << ": no expected unit for quantity " << o.quantity;
    EXPECT_EQ(o.unit, it->second) << o.id;
    EXPECT_EQ(o.kind == Kind::Category, o.unit.empty()) << o.id << ": categorical records, and only they, have unit \"\"";
  }
}

TEST(ShippedDataset, ValuesArePhysicallyPlausible) {
  // [lo, hi] admissible per unit: forces 100 N..100 kN, ratios 0..1, velocities 0..1 m/s
  const std::map<std::string, std::pair<double, double>> plausible = {
      {"N", {100.0, 1e5}}, {"-", {0.0, 1.0}}, {"m/s", {0.0, 1.0}},
      {"m", {0.0, 0.7}},   {"s", {0.0, 10.0}}, {"J", {0.1, 1e5}},
  };
  for (const Observation& o : Shipped().observations) {
    if (o.kind == Kind::Category) {
      EXPECT_THAT(o.category, ::testing::MatchesRegex("C[0-9]+")) << o.id;
      continue;
    }
    auto it = plausible.find(o.unit);
    ASSERT_NE(it, plausible.end()) << o.id << ": unit " << o.unit;
    auto [lo, hi] = it->second;
    for (double x : {o.value, o.lo, o.hi}) {
      if (!std::isfinite(x)) continue;  // unset value or the open side of a bound
      EXPECT_GT(x, lo) << o.id;
      EXPECT_LE(x, hi) << o.id;
    }
  }
}

// the trends and group contrasts in "claims", where the dataset holds numbers for them
TEST(ShippedDataset, StatedTrendsHoldInTheData) {
  const Dataset& ds = Shipped();
  int checked = 0;
  for (const auto& claim : ds.claims) {
    ASSERT_TRUE(claim.contains("id") && claim.contains("quantity") && claim.contains("kind") && claim.contains("source")) << claim.dump();
    const std::string kind = claim["kind"];
    const std::string q = claim["quantity"];
    if (kind == "increasing" || kind == "decreasing") {
      std::vector<std::pair<double, double>> pts;  // (N, value) of single-gravity values
      for (const Observation* o : FindAll(ds, q))
        if (o->kind == Kind::Value && o->N.size() == 1) pts.emplace_back(o->N[0], o->value);
      std::sort(pts.begin(), pts.end());
      if (pts.size() < 2) continue;  // the text gives no numbers (e.g. Q_T during IP)
      ++checked;
      std::set<std::pair<double, double>> exceptions;
      if (claim.contains("exceptions"))
        for (const auto& e : claim["exceptions"]) exceptions.emplace(e[0].get<double>(), e[1].get<double>());
      for (std::size_t i = 1; i < pts.size(); ++i) {
        if (exceptions.count({pts[i - 1].first, pts[i].first})) continue;
        if (kind == "increasing") {
          EXPECT_GT(pts[i].second, pts[i - 1].second) << claim["id"] << " between N = " << pts[i - 1].first << " and " << pts[i].first;
        } else {
          EXPECT_LT(pts[i].second, pts[i - 1].second) << claim["id"] << " between N = " << pts[i - 1].first << " and " << pts[i].first;
        }
      }
      // the overall trend holds even across an exception
      if (kind == "increasing") {
        EXPECT_GT(pts.back().second, pts.front().second) << claim["id"];
      }
    } else if (kind == "high_gt_low" || kind == "high_lt_low") {
      // compare the span of all high-gravity numbers with the span of all low-gravity numbers
      double low_min = INFINITY, low_max = -INFINITY, high_min = INFINITY, high_max = -INFINITY;
      for (double n : kAll) {
        for (const Observation* o : Find(ds, q, n)) {
          if (o->kind != Kind::Value && o->kind != Kind::Range) continue;
          double a = o->kind == Kind::Value ? o->value : o->lo;
          double b = o->kind == Kind::Value ? o->value : o->hi;
          if (n <= 1.0) {
            low_min = std::min(low_min, a);
            low_max = std::max(low_max, b);
          } else {
            high_min = std::min(high_min, a);
            high_max = std::max(high_max, b);
          }
        }
      }
      ASSERT_TRUE(std::isfinite(low_min) && std::isfinite(high_min)) << claim["id"];
      ++checked;
      if (kind == "high_gt_low") {
        EXPECT_GT(high_min, low_max) << claim["id"];
      } else {
        EXPECT_LT(high_max, low_min) << claim["id"];
      }
    } else {
      EXPECT_EQ(kind, "qualitative") << claim["id"];
    }
  }
  // F_S_r_target, v_S_r_mean_SE, W_tot increasing; tpo_advance, W_TO_share, W_SE_share,
  // v_S_r_mean_TPO group contrasts
  EXPECT_EQ(checked, 7);
}

// numbers that the paper ties together must agree with each other and with the set-up
TEST(ShippedDataset, ConsistentWithTheSetup) {
  const Dataset& ds = Shipped();
  const auto& setup = ds.setup;
  double d_c = setup["probe"]["neck_diameter"]["value"];
  double v_p = setup["control"]["tip_penetration_velocity"]["value"];
  double er_limit = setup["control"]["ER_S_limit"]["value"];
  EXPECT_EQ(d_c, 0.0356);
  EXPECT_EQ(v_p, 0.05);
  EXPECT_EQ(er_limit, 0.5);
  for (double n : kAll) {
    // Sec. 4.3: duration = advance / v_p
    double adv = One("tpo_advance", n, Kind::Value)->value;
    EXPECT_NEAR(One("tpo_duration", n, Kind::Value)->value, adv / v_p, 1e-12) << n;
    // C2 ends TPO at the ER_S limit; C4 ends it once the advance exceeds one cone diameter
    const std::string end = One("tpo_end", n, Kind::Category)->category;
    double er = One("ER_S_after_TPO", n, Kind::Value)->value;
    EXPECT_LE(er, er_limit) << n;
    if (end == "C2") {
      EXPECT_EQ(er, er_limit) << n;
    }
    if (end == "C4") {
      EXPECT_GT(adv, d_c) << n;
    }
    // SE ends at C1 below the limit; the 1 g value lies in the stated range
    EXPECT_LT(One("ER_S_after_SE", n, Kind::Range)->hi, er_limit);
  }
  const Observation* er1 = One("ER_S_after_SE", 1.0, Kind::Value);
  EXPECT_TRUE(Compare(*One("ER_S_after_SE", 1.0, Kind::Range), er1->value).within);
  EXPECT_TRUE(Compare(*One("ER_S_after_SE", 1.0, Kind::Bound), er1->value).within);
  // the ip records repeat the set-up's control values
  EXPECT_EQ(One("ip_depth", 5.0, Kind::Value)->value, setup["control"]["ip_depth"]["value"].get<double>());
  EXPECT_EQ(One("ip_velocity", 5.0, Kind::Value)->value, setup["control"]["ip_velocity"]["value"].get<double>());
  // gravity groups as used by the group records
  auto as_vec = [](const nlohmann::json& j) { return j.get<std::vector<double>>(); };
  EXPECT_EQ(as_vec(ds.gravity_groups["low"]), FindById(ds, "tpo_advance@low")->N);
  EXPECT_EQ(as_vec(ds.gravity_groups["high"]), FindById(ds, "tpo_advance@high")->N);
  EXPECT_EQ(as_vec(ds.gravity_groups["all"]), as_vec(setup["gravity"]["levels_N"]["list"]));
}

// every set-up entry carries a unit and a source, and its numbers are finite
TEST(ShippedDataset, SetupEntriesHaveUnitsAndSources) {
  int leaves = 0;
  std::function<void(const nlohmann::json&, const std::string&)> walk = [&](const nlohmann::json& j, const std::string& where) {
    ASSERT_TRUE(j.is_object()) << where;
    if (j.contains("source")) {
      ++leaves;
      EXPECT_TRUE(j["source"].is_string() && !j["source"].get<std::string>().empty()) << where;
      ASSERT_TRUE(j.contains("unit") && j["unit"].is_string()) << where;
      int kinds = 0;
      for (const char* k : {"value", "range", "bound", "category", "list", "list_text", "exponent_of_N"}) kinds += j.contains(k);
      EXPECT_EQ(kinds, 1) << where;
      std::function<void(const nlohmann::json&)> finite = [&](const nlohmann::json& v) {
        if (v.is_number()) {
          EXPECT_TRUE(std::isfinite(v.get<double>())) << where;
        }
        if (v.is_structured())
          for (const auto& e : v) finite(e);
      };
      finite(j);
      return;
    }
    for (auto it = j.begin(); it != j.end(); ++it) walk(it.value(), where + "." + it.key());
  };
  walk(Shipped().setup, "setup");
  EXPECT_GE(leaves, 60);
  const auto& s = Shipped().setup;
  // spot checks against Sec. 2 and Table 1
  EXPECT_EQ(s["chamber"]["diameter"]["value"].get<double>(), 0.7);
  EXPECT_EQ(s["chamber"]["height"]["value"].get<double>(), 0.7);
  EXPECT_EQ(s["prm"]["particle_count"]["value"].get<double>(), 104320);
  EXPECT_EQ(s["prm"]["scaling_factors"]["list"].get<std::vector<double>>(), (std::vector<double>{35, 53, 79, 95, 113}));
  EXPECT_EQ(s["contact"]["sand"]["G"]["value"].get<double>(), 32e9);
  EXPECT_EQ(s["contact"]["sand"]["mu"]["value"].get<double>(), 0.275);
  EXPECT_EQ(s["contact"]["sand"]["density"]["value"].get<double>(), 2650);
  EXPECT_EQ(s["contact"]["probe"]["G"]["value"].get<double>(), 74e9);
  EXPECT_EQ(s["contact"]["probe"]["density"]["value"].get<double>(), 8050);
  EXPECT_EQ(s["probe"]["shaft_diameter"]["value"].get<double>(), 0.0374);
  EXPECT_NEAR(s["probe"]["cone_apex_angle"]["value"].get<double>(), M_PI / 3.0, 1e-15);
  EXPECT_EQ(s["scaling_table2"]["v"]["exponent_of_N"].get<double>(), 0.5);
}

// data/README.md lists every observation once
TEST(ShippedDataset, ReadmeTableMatchesTheJson) {
  std::string readme = ReadTextFile(kDataDir + "/README.md", "readme");
  std::istringstream in(readme);
  std::string line;
  std::vector<std::string> rows;
  bool in_table = false;  // rows of the table under "## Observations"
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) in_table = line == "## Observations";
    if (in_table && line.rfind("| `", 0) == 0) rows.push_back(line.substr(3, line.find('`', 3) - 3));
  }
  ASSERT_EQ(rows.size(), Shipped().observations.size());
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(rows[i], Shipped().observations[i].id) << "row " << i;
  EXPECT_THAT(readme, HasSubstr(std::to_string(Shipped().observations.size()) + " observations"));
}

// ---------------------------------------------------------------------------------------------
// Find and Compare

TEST(DatasetFind, MatchesGravityWithRelativeTolerance) {
  const Dataset& ds = Shipped();
  ASSERT_EQ(Find(ds, "F_S_r_target", 1.0 / 6.0).size(), 1u);
  EXPECT_EQ(Find(ds, "F_S_r_target", 1.0 / 6.0)[0]->value, 264);
  EXPECT_EQ(Find(ds, "F_S_r_target", 0.1666667).size(), 1u);  // within 1e-6
  EXPECT_TRUE(Find(ds, "F_S_r_target", 0.167).empty());
  EXPECT_TRUE(Find(ds, "F_S_r_target", 2.0).empty());
  EXPECT_TRUE(Find(ds, "no_such_quantity", 1.0).empty());
  // group records count at each of their gravities
  auto at10 = Find(ds, "tpo_advance", 10.0);
  ASSERT_EQ(at10.size(), 1u);
  EXPECT_EQ(at10[0]->id, "tpo_advance@high");
  EXPECT_EQ(Find(ds, "ER_S_after_SE", 1.0).size(), 3u);  // value, range and bound
  EXPECT_EQ(FindById(ds, "F_S_r_target@N=5")->value, 7500);
  EXPECT_EQ(FindById(ds, "nope"), nullptr);
}

Observation MakeObs(Kind kind) {
  Observation o;
  o.id = "q@N=5";
  o.quantity = "q";
  o.unit = "N";
  o.source = "test";
  o.N = {5.0};
  o.kind = kind;
  return o;
}

TEST(DatasetCompare, Value) {
  Observation o = MakeObs(Kind::Value);
  o.value = 200.0;
  Comparison c = Compare(o, 220.0);
  EXPECT_EQ(c.id, "q@N=5");
  EXPECT_EQ(c.quantity, "q");
  EXPECT_EQ(c.N, 5.0);
  EXPECT_EQ(c.published_text, "200 N");
  EXPECT_EQ(c.published, 200.0);
  EXPECT_EQ(c.model, 220.0);
  EXPECT_NEAR(c.rel_error, 0.1, 1e-12);
  EXPECT_FALSE(c.within);
  EXPECT_TRUE(Compare(o, 220.0, 5.0, 0.15).within);
  EXPECT_FALSE(Compare(o, 220.0, 5.0, 0.05).within);
  EXPECT_TRUE(Compare(o, 200.0).within);
  EXPECT_NEAR(Compare(o, 180.0).rel_error, 0.1, 1e-12);
  EXPECT_EQ(Compare(o, 1.0, 7.0).N, 7.0);
  o.value = 0.0;
  EXPECT_TRUE(std::isinf(Compare(o, 1.0).rel_error));
  EXPECT_EQ(Compare(o, 0.0).rel_error, 0.0);
}

TEST(DatasetCompare, Range) {
  Observation o = MakeObs(Kind::Range);
  o.unit = "-";
  o.lo = 0.2;
  o.hi = 0.4;
  o.N = {5.0, 10.0};
  Comparison inside = Compare(o, 0.3);
  EXPECT_EQ(inside.published_text, "0.2..0.4");
  EXPECT_TRUE(std::isnan(inside.N));  // group record, no gravity given
  EXPECT_EQ(inside.rel_error, 0.0);
  EXPECT_EQ(inside.published, 0.3);
  EXPECT_TRUE(inside.within);
  EXPECT_TRUE(Compare(o, 0.2).within);
  EXPECT_TRUE(Compare(o, 0.4).within);
  Comparison below = Compare(o, 0.1, 10.0);
  EXPECT_EQ(below.N, 10.0);
  EXPECT_EQ(below.published, 0.2);
  EXPECT_NEAR(below.rel_error, 0.5, 1e-12);
  EXPECT_FALSE(below.within);
  Comparison above = Compare(o, 0.5);
  EXPECT_EQ(above.published, 0.4);
  EXPECT_NEAR(above.rel_error, 0.25, 1e-12);
  EXPECT_FALSE(above.within);
  EXPECT_TRUE(Compare(o, 0.5, 5.0, 0.3).within);
}

TEST(DatasetCompare, Bound) {
  Observation max = MakeObs(Kind::Bound);
  max.unit = "-";
  max.hi = 0.5;
  EXPECT_EQ(max.PublishedText(), "<= 0.5");
  EXPECT_TRUE(Compare(max, 0.1).within);
  EXPECT_EQ(Compare(max, 0.1).rel_error, 0.0);
  EXPECT_TRUE(Compare(max, -3.0).within);
  Comparison over = Compare(max, 0.6);
  EXPECT_FALSE(over.within);
  EXPECT_EQ(over.published, 0.5);
  EXPECT_NEAR(over.rel_error, 0.2, 1e-12);

  Observation min = MakeObs(Kind::Bound);
  min.unit = "m";
  min.lo = 0.9;
  EXPECT_EQ(min.PublishedText(), ">= 0.9 m");
  EXPECT_TRUE(Compare(min, 0.95).within);
  EXPECT_TRUE(Compare(min, 1e6).within);
  Comparison under = Compare(min, 0.45);
  EXPECT_FALSE(under.within);
  EXPECT_EQ(under.published, 0.9);
  EXPECT_NEAR(under.rel_error, 0.5, 1e-12);
}

TEST(DatasetCompare, Category) {
  Observation o = MakeObs(Kind::Category);
  o.unit = "";
  o.category = "C2";
  Comparison same = Compare(o, "C2");
  EXPECT_TRUE(same.within);
  EXPECT_EQ(same.rel_error, 0.0);
  EXPECT_EQ(same.published_text, "C2");
  EXPECT_EQ(same.N, 5.0);
  EXPECT_TRUE(std::isnan(same.published));
  Comparison other = Compare(o, std::string("C4"), 10.0);
  EXPECT_FALSE(other.within);
  EXPECT_EQ(other.rel_error, 1.0);
  EXPECT_EQ(other.N, 10.0);
}

TEST(DatasetCompare, RejectsMismatchedKindsAndBadNumbers) {
  Observation cat = MakeObs(Kind::Category);
  cat.category = "C2";
  EXPECT_THROW(Compare(cat, 2.0), InputError);
  Observation val = MakeObs(Kind::Value);
  val.value = 1.0;
  EXPECT_THROW(Compare(val, "C2"), InputError);
  EXPECT_THROW(Compare(val, NAN), InputError);
  EXPECT_THROW(Compare(val, INFINITY), InputError);
  EXPECT_THROW(Compare(val, 1.0, 1.0, -0.1), InputError);
  try {
    Compare(cat, 2.0);
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("q@N=5"));
    EXPECT_THAT(e.what(), HasSubstr("categorical"));
  }
}

TEST(DatasetCompare, AgainstTheShippedData) {
  const Dataset& ds = Shipped();
  Comparison c = Compare(*FindById(ds, "F_S_r_target@N=5"), 8250.0);
  EXPECT_EQ(c.published_text, "7500 N");
  EXPECT_NEAR(c.rel_error, 0.1, 1e-12);
  EXPECT_TRUE(Compare(*FindById(ds, "W_TO_share@high"), 0.77, 10.0).within);
  EXPECT_FALSE(Compare(*FindById(ds, "W_TO_plus_W_SE_share@all"), 0.85, 10.0).within);
  EXPECT_TRUE(Compare(*FindById(ds, "tpo_end@high"), "C4", 15.0).within);
}

// ---------------------------------------------------------------------------------------------
// bad files: each rejected with a message naming the file, the record and the field

class BadDataset : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("burrow_dataset_test_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  /// Writes a dataset with the given observation records (JSON text) and returns its path.
  std::string Write(const std::string& name, const std::string& records,
                    const std::string& head = "\"citation\": \"Test (2024)\",") {
    std::string path = (dir_ / name).string();
    std::ofstream(path) << "{" << head << " \"observations\": [" << records << "]}";
    return path;
  }

  /// Loads `path`, expects an InputError and returns its message.
  static std::string ErrorOf(const std::string& path) {
    try {
      LoadDataset(path);
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << path << " loaded without error";
    return "";
  }

  std::filesystem::path dir_;
};

constexpr const char* kGood =
    R"({"id": "F@N=5", "quantity": "F", "N": 5, "value": 7500, "unit": "N", "source": "Sec. 4.2"})";

TEST_F(BadDataset, GoodRecordLoads) {
  Dataset ds = LoadDataset(Write("good.json", kGood));
  ASSERT_EQ(ds.observations.size(), 1u);
  EXPECT_EQ(ds.observations[0].id, "F@N=5");
  EXPECT_EQ(ds.observations[0].kind, Kind::Value);
  EXPECT_EQ(ds.observations[0].value, 7500);
  EXPECT_EQ(ds.observations[0].N, std::vector<double>{5.0});
  EXPECT_TRUE(ds.setup.is_object());
}

TEST_F(BadDataset, MissingField) {
  std::string path = Write("missing.json", R"({"id": "F@N=5", "N": 5, "value": 1, "unit": "N", "source": "s"})");
  std::string msg = ErrorOf(path);
  EXPECT_THAT(msg, HasSubstr(path));
  EXPECT_THAT(msg, HasSubstr("'F@N=5'"));
  EXPECT_THAT(msg, HasSubstr("'quantity'"));
  EXPECT_THAT(msg, HasSubstr("missing"));
  // without an id the record is named by its index
  msg = ErrorOf(Write("noid.json", std::string(kGood) + R"(, {"quantity": "F", "N": 5, "value": 1, "unit": "N", "source": "s"})"));
  EXPECT_THAT(msg, HasSubstr("record #1"));
  EXPECT_THAT(msg, HasSubstr("'id'"));
  // no kind field at all
  msg = ErrorOf(Write("nokind.json", R"({"id": "F@N=5", "quantity": "F", "N": 5, "unit": "N", "source": "s"})"));
  EXPECT_THAT(msg, HasSubstr("'F@N=5'"));
  EXPECT_THAT(msg, HasSubstr("one of value, range, bound, category"));
}

TEST_F(BadDataset, DuplicateId) {
  std::string path = Write("dup.json", std::string(kGood) + "," + kGood);
  std::string msg = ErrorOf(path);
  EXPECT_THAT(msg, HasSubstr(path));
  EXPECT_THAT(msg, HasSubstr("'F@N=5'"));
  EXPECT_THAT(msg, HasSubstr("'id'"));
  EXPECT_THAT(msg, HasSubstr("duplicate"));
}

TEST_F(BadDataset, RangeLoAboveHi) {
  std::string path = Write("range.json", R"({"id": "ER@all", "quantity": "ER", "N": [1, 5], "range": [0.3, 0.1], "unit": "-", "source": "s"})");
  std::string msg = ErrorOf(path);
  EXPECT_THAT(msg, HasSubstr(path));
  EXPECT_THAT(msg, HasSubstr("'ER@all'"));
  EXPECT_THAT(msg, HasSubstr("'range'"));
  EXPECT_THAT(msg, HasSubstr("lo = 0.3 > hi = 0.1"));
  EXPECT_THAT(ErrorOf(Write("range1.json", R"({"id": "ER", "quantity": "ER", "N": 1, "range": [0.3], "unit": "-", "source": "s"})")),
              HasSubstr("'range'"));
}

TEST_F(BadDataset, NaNWrittenAsString) {
  std::string path = Write("nan.json", R"({"id": "v@N=1", "quantity": "v", "N": 1, "value": "NaN", "unit": "m/s", "source": "s"})");
  std::string msg = ErrorOf(path);
  EXPECT_THAT(msg, HasSubstr(path));
  EXPECT_THAT(msg, HasSubstr("'v@N=1'"));
  EXPECT_THAT(msg, HasSubstr("'value'"));
  EXPECT_THAT(msg, HasSubstr("must be a number, got string \"NaN\""));
  msg = ErrorOf(Write("nanrange.json", R"({"id": "r", "quantity": "r", "N": 1, "range": [0, "nan"], "unit": "-", "source": "s"})"));
  EXPECT_THAT(msg, HasSubstr("'range[1]'"));
  msg = ErrorOf(Write("nanbound.json", R"({"id": "b", "quantity": "b", "N": 1, "bound": {"max": "Infinity"}, "unit": "-", "source": "s"})"));
  EXPECT_THAT(msg, HasSubstr("'bound.max'"));
  // a bare NaN is not JSON at all
  msg = ErrorOf(Write("barenan.json", R"({"id": "v", "quantity": "v", "N": 1, "value": NaN, "unit": "m/s", "source": "s"})"));
  EXPECT_THAT(msg, HasSubstr("not valid JSON"));
  EXPECT_THAT(msg, HasSubstr("barenan.json"));
  // an overflowing literal is not finite
  msg = ErrorOf(Write("huge.json", R"({"id": "v", "quantity": "v", "N": 1, "value": 1e999, "unit": "m/s", "source": "s"})"));
  EXPECT_THAT(msg, HasSubstr("huge.json"));
  EXPECT_THAT(msg, HasSubstr("overflow"));
}

TEST_F(BadDataset, WrongType) {
  struct Case {
    std::string record, field;
  };
  const std::vector<Case> cases = {
      {R"({"id": "x", "quantity": "F", "N": "five", "value": 1, "unit": "N", "source": "s"})", "'N'"},
      {R"({"id": "x", "quantity": "F", "N": [1, "5"], "value": 1, "unit": "N", "source": "s"})", "'N[1]'"},
      {R"({"id": "x", "quantity": "F", "N": 5, "value": 1, "unit": 3, "source": "s"})", "'unit'"},
      {R"({"id": "x", "quantity": ["F"], "N": 5, "value": 1, "unit": "N", "source": "s"})", "'quantity'"},
      {R"({"id": "x", "quantity": "F", "N": 5, "value": [1], "unit": "N", "source": "s"})", "'value'"},
      {R"({"id": "x", "quantity": "F", "N": 5, "range": {"lo": 1}, "unit": "N", "source": "s"})", "'range'"},
      {R"({"id": "x", "quantity": "F", "N": 5, "bound": 3, "unit": "N", "source": "s"})", "'bound'"},
      {R"({"id": "x", "quantity": "F", "N": 5, "bound": {"max": 1, "min": 0}, "unit": "N", "source": "s"})", "'bound'"},
      {R"({"id": "x", "quantity": "F", "N": 5, "category": 2, "unit": "", "source": "s"})", "'category'"},
      {R"({"id": "x", "quantity": "F", "N": 5, "value": 1, "category": "C2", "unit": "", "source": "s"})", "'category'"},
      {R"({"id": "x", "quantity": "F", "N": 5, "value": 1, "unit": "N", "source": "s", "note": 7})", "'note'"},
      {R"({"id": "x", "quantity": "F", "N": 5, "vaule": 1, "value": 1, "unit": "N", "source": "s"})", "'vaule'"},
      {R"({"id": "x", "quantity": "F", "N": 0, "value": 1, "unit": "N", "source": "s"})", "'N'"},
      {R"({"id": "x", "quantity": "F", "N": -5, "value": 1, "unit": "N", "source": "s"})", "'N'"},
      {R"({"id": "x", "quantity": "F", "N": [], "value": 1, "unit": "N", "source": "s"})", "'N'"},
      {R"({"id": "x", "quantity": "F", "N": [5, 5], "value": 1, "unit": "N", "source": "s"})", "'N[1]'"},
      {R"({"id": "x", "quantity": "F", "N": 5, "value": 1, "unit": "N", "source": ""})", "'source'"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    std::string path = Write("type" + std::to_string(i) + ".json", cases[i].record);
    std::string msg = ErrorOf(path);
    EXPECT_THAT(msg, HasSubstr(path)) << cases[i].record;
    EXPECT_THAT(msg, HasSubstr("record 'x'")) << cases[i].record;
    EXPECT_THAT(msg, HasSubstr("field " + cases[i].field)) << cases[i].record;
  }
  // id of the wrong type: named by index
  std::string msg = ErrorOf(Write("idtype.json", R"({"id": 5, "quantity": "F", "N": 5, "value": 1, "unit": "N", "source": "s"})"));
  EXPECT_THAT(msg, HasSubstr("record #0: field 'id': must be a string, got number 5"));
  // a record that is not an object
  EXPECT_THAT(ErrorOf(Write("notobj.json", "3")), HasSubstr("record #0: must be an object"));
}

TEST_F(BadDataset, TopLevelProblems) {
  std::string path = Write("nocite.json", kGood, "");
  EXPECT_THAT(ErrorOf(path), HasSubstr("field 'citation': missing"));
  EXPECT_THAT(ErrorOf(path), HasSubstr(path));
  path = (dir_ / "noobs.json").string();
  std::ofstream(path) << R"({"citation": "x"})";
  EXPECT_THAT(ErrorOf(path), HasSubstr("field 'observations': missing"));
  path = (dir_ / "obsobj.json").string();
  std::ofstream(path) << R"({"citation": "x", "observations": {}})";
  EXPECT_THAT(ErrorOf(path), HasSubstr("field 'observations': must be an array"));
  path = Write("setup.json", kGood, R"("citation": "x", "setup": [],)");
  EXPECT_THAT(ErrorOf(path), HasSubstr("field 'setup': must be an object"));
  path = (dir_ / "array.json").string();
  std::ofstream(path) << "[]";
  EXPECT_THAT(ErrorOf(path), HasSubstr("must be a JSON object"));
  std::string missing = (dir_ / "does_not_exist.json").string();
  EXPECT_THAT(ErrorOf(missing), HasSubstr(missing));
}

}  // namespace
}  // namespace burrow
