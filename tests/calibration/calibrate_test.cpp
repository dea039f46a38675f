// Calibration recovers parameters from synthetic data made by the model itself, says when a
// parameter is not identifiable, and stays within its budget.
#include "calibration/calibrate.h"

#include <gtest/gtest.h>
#include <cmath>
#include <cctype>
#include <nlohmann/json.hpp>
#include <map>
#include <fstream>
#include <filesystem>

#include "calibration/quantities.h"
#include "common/dataset.h"
#include "common/error.h"
#include "common/scene.h"
#include "rom/cycle.h"

namespace burrow::calibration {
namespace {

constexpr double kDeg = M_PI / 180.0;

// observations of the model at known parameters, as a dataset
Dataset Synthetic(const Scene& truth, const std::vector<double>& gravities, const std::vector<std::string>& quantities) {
  Dataset d;
  d.name = "synthetic";
  for (double N : gravities) {
    Scene s = truth;
    s.gravity = GravityFromN(N);
    RunSummary r = rom::RunCycles(s);
    EXPECT_EQ(r.status, RunStatus::Ok) << r.message;
    for (const auto& q : quantities) {
      Observation o;
      o.id = q + "@" + std::to_string(N);
      o.quantity = q;
      o.N = {N};
      o.kind = Observation::Kind::Value;
      o.value = *ModelValue(r, q);
      d.observations.push_back(o);
    }
  }
  return d;
}

CalibrationSpec Spec(std::vector<FreeParameterSpec> params, long global, long local) {
  CalibrationSpec spec;
  spec.path = "synthetic";
  spec.gravities = {1.0 / 6.0, 1.0, 15.0};
  spec.parameters = std::move(params);
  for (const char* q : {"F_S_r_target", "ER_S_after_SE", "v_S_r_mean_SE"}) spec.targets.push_back({q, 0.05});
  spec.optimizer.global = "crs2";
  spec.optimizer.local = "bobyqa";
  spec.optimizer.global_evaluations = global;
  spec.optimizer.local_evaluations = local;
  spec.optimizer.x_tolerance = 1e-6;
  return spec;
}

TEST(Calibrate, RecoversKnownParametersFromNearAndFarStarts) {
  Scene truth = DefaultScene();
  truth.soil.phi = 43.0 * kDeg;
  truth.rom.damping_factor = 2.0;
  Dataset data = Synthetic(truth, {1.0 / 6.0, 1.0, 15.0}, {"F_S_r_target", "ER_S_after_SE", "v_S_r_mean_SE"});
  CalibrationSpec spec = Spec({{"soil.phi", "", 35, 48}, {"rom.damping_factor", "log", 0.2, 20}}, 60, 120);
  for (double phi_start : {42.0, 36.0}) {  // near, far
    Scene start = DefaultScene();
    start.soil.phi = phi_start * kDeg;
    start.rom.damping_factor = phi_start > 40 ? 2.3 : 0.3;
    CalibrationResult r = Calibrate(spec, start, data);
    EXPECT_NEAR(r.parameters[0].value, 43.0, 0.05) << "start " << phi_start;
    EXPECT_NEAR(r.parameters[1].value, 2.0, 0.02) << "start " << phi_start;
    EXPECT_LT(r.objective_after, 1e-4);
    EXPECT_LT(r.objective_after, r.objective_before);
    EXPECT_TRUE(r.parameters[0].identifiable);
    // the budget: global + local evaluations, the before/after residuals and the Jacobian
    EXPECT_LE(r.evaluations, 60 + 120 + 2 + 2 * 2 + 1);
  }
}

TEST(Calibrate, ReportsAParameterTheTargetsDoNotSee) {
  // rom.interaction acts in SC only; target force, ER_S and SE velocity cannot see it
  Scene truth = DefaultScene();
  Dataset data = Synthetic(truth, {1.0 / 6.0, 1.0, 15.0}, {"F_S_r_target", "ER_S_after_SE", "v_S_r_mean_SE"});
  CalibrationSpec spec = Spec({{"soil.phi", "", 35, 48}, {"rom.interaction", "", 0.0, 0.9}}, 0, 40);
  CalibrationResult r = Calibrate(spec, truth, data);
  EXPECT_FALSE(r.parameters[1].identifiable);
  bool noted = false;
  for (const auto& n : r.sensitivity.notes) noted = noted || n.find("rom.interaction") != std::string::npos;
  EXPECT_TRUE(noted);
}

TEST(Calibrate, RecoversAParameterWhereTheSceneDiffersByGravity) {
  // the synthetic truth has K0 0.9 at 1 g and 0.55 at 15 g (as a bed prepared once and taken to
  // each gravity); with those gravity settings the fit recovers phi, without them it cannot
  Scene truth = DefaultScene();
  truth.soil.phi = 40.0 * kDeg;
  truth.soil.K0_model = "given";
  Dataset data;
  for (auto [N, K0] : {std::pair{1.0, 0.9}, std::pair{15.0, 0.55}}) {
    Scene t = truth;
    t.soil.K0 = K0;
    Dataset d = Synthetic(t, {N}, {"F_S_r_target", "ER_S_after_SE"});
    data.observations.insert(data.observations.end(), d.observations.begin(), d.observations.end());
  }
  CalibrationSpec spec = Spec({{"soil.phi", "", 30, 48}}, 0, 80);
  spec.gravities = {1.0, 15.0};
  spec.targets = {{"F_S_r_target", 0.05}, {"ER_S_after_SE", 0.05}};
  Scene start = truth;
  start.soil.phi = 36.0 * kDeg;
  start.soil.K0 = 0.45;
  CalibrationResult without = Calibrate(spec, start, data);
  spec.gravity_settings = {{1.0, "soil.K0", 0.9}, {15.0, "soil.K0", 0.55}, {5.0, "soil.K0", 0.1}};  // 5 g: not fitted, ignored
  CalibrationResult with = Calibrate(spec, start, data);
  EXPECT_NEAR(with.parameters[0].value, 40.0, 0.05);
  EXPECT_LT(with.objective_after, 1e-4);
  EXPECT_GT(without.objective_after, 100 * with.objective_after);
  // a setting must be a real-valued key, in its range, and not a free parameter
  spec.gravity_settings = {{15.0, "soil.no_such_key", 0.5}};
  EXPECT_THROW(Calibrate(spec, start, data), InputError);
  spec.gravity_settings = {{15.0, "soil.K0", -1.0}};
  EXPECT_THROW(Calibrate(spec, start, data), InputError);
  spec.gravity_settings = {{15.0, "soil.phi", 40.0}};
  EXPECT_THROW(Calibrate(spec, start, data), InputError);
}

TEST(Calibrate, BadSpecsAreInputErrors) {
  Scene s = DefaultScene();
  Dataset data = Synthetic(s, {1.0}, {"F_S_r_target"});
  CalibrationSpec spec = Spec({{"soil.phi"}}, 0, 5);
  spec.targets = {{"not_a_quantity", 0.1}};
  EXPECT_THROW(Calibrate(spec, s, data), InputError);
  spec.targets = {{"F_S_r_target", -1.0}};
  EXPECT_THROW(Calibrate(spec, s, data), InputError);
  spec.targets = {{"W_tot", 0.1}};  // not in the synthetic dataset
  EXPECT_THROW(Calibrate(spec, s, data), InputError);
}

TEST(Calibrate, ShippedCalibrationFileLoads) {
  CalibrationSpec spec = LoadCalibrationSpec(std::string(BURROW_SOURCE_DIR) + "/calibration/paper.toml");
  EXPECT_EQ(spec.gravities.size(), 6u);
  EXPECT_NEAR(spec.gravities[0], 1.0 / 6.0, 1e-12);
  EXPECT_FALSE(spec.parameters.empty());
  EXPECT_NO_THROW(ParameterSpace space(spec.parameters));
}

// the calibration on the DEM reference data: its dataset exists and holds every target at every
// fitted and held-out gravity (data/dem/dataset.json from burrow dataset)
TEST(Calibrate, DemCalibrationFileHasItsData) {
  CalibrationSpec spec = LoadCalibrationSpec(std::string(BURROW_SOURCE_DIR) + "/calibration/dem.toml");
  ASSERT_FALSE(spec.dataset.empty());
  Dataset data = LoadDataset(spec.dataset);
  ASSERT_EQ(spec.validate.size(), 1u);
  EXPECT_NEAR(spec.validate[0], 1.0, 1e-12);
  std::vector<double> all = spec.gravities;
  all.insert(all.end(), spec.validate.begin(), spec.validate.end());
  for (const auto& t : spec.targets)
    for (double N : all) EXPECT_FALSE(Find(data, t.quantity, N).empty()) << t.quantity << " at N = " << N;
  EXPECT_NO_THROW(ParameterSpace space(spec.parameters));
}

// the calibration on the DEM reference: its dataset holds every target at every gravity, and its
// gravity settings are the mean bed K0 of the finished ensemble members at each gravity
TEST(Calibrate, DemReferenceCalibrationHasItsDataAndTheBedsK0) {
  const std::string src = BURROW_SOURCE_DIR;
  CalibrationSpec spec = LoadCalibrationSpec(src + "/calibration/dem_reference.toml");
  Dataset data = LoadDataset(spec.dataset);
  std::vector<double> all = spec.gravities;
  all.insert(all.end(), spec.validate.begin(), spec.validate.end());
  for (const auto& t : spec.targets)
    for (double N : all) EXPECT_FALSE(Find(data, t.quantity, N).empty()) << t.quantity << " at N = " << N;
  std::map<double, std::vector<double>> K0;  // N -> the members' bed K0
  for (const auto& dir : std::filesystem::directory_iterator(src + "/data/dem/reference")) {
    if (!dir.is_directory()) continue;
    for (const auto& m : std::filesystem::directory_iterator(dir.path())) {
      const std::string name = m.path().filename().string();
      if (!m.is_directory() || name.size() < 2 || name[0] != 's' || !std::isdigit(static_cast<unsigned char>(name[1])))
        continue;  // the ensembles' members only (s1, s2, ...), not the checks of the set-up
      nlohmann::json j = nlohmann::json::parse(std::ifstream(m.path() / "summary.json"));
      K0[j["gravity"]["N"].get<double>()].push_back(j["bed"]["K0"].get<double>());
    }
  }
  for (double N : all) {
    const GravitySetting* set = nullptr;
    for (const auto& g : spec.gravity_settings)
      if (g.key == "soil.K0" && std::abs(g.N - N) < 1e-9) set = &g;
    ASSERT_NE(set, nullptr) << "no soil.K0 at N = " << N;
    double mean = 0.0;
    for (double k : K0[N]) mean += k / K0[N].size();
    ASSERT_FALSE(K0[N].empty()) << "no member at N = " << N;
    EXPECT_NEAR(set->value, mean, 1e-4) << "N = " << N << ": the members' mean bed K0 (" << K0[N].size() << " members)";
  }
}

TEST(Calibrate, BadGravitySettingsInTheFileAreInputErrors) {
  const std::string path = ::testing::TempDir() + "/gravity_setting.toml";
  auto load = [&](const std::string& setting) {
    std::ofstream(path) << "scene = \"scene.toml\"\ngravities = [1]\n[[parameter]]\nkey = \"soil.phi\"\n"
                           "[[target]]\nquantity = \"F_S_r_target\"\n[[gravity_setting]]\n" << setting;
    return LoadCalibrationSpec(path);
  };
  CalibrationSpec ok = load("N = \"1/6\"\nkey = \"soil.K0\"\nvalue = 0.6\n");
  ASSERT_EQ(ok.gravity_settings.size(), 1u);
  EXPECT_NEAR(ok.gravity_settings[0].N, 1.0 / 6.0, 1e-12);
  EXPECT_THROW(load("N = 1\nkey = \"soil.K0\"\n"), InputError);            // no value
  EXPECT_THROW(load("key = \"soil.K0\"\nvalue = 0.6\n"), InputError);      // no N
  EXPECT_THROW(load("N = 1\nkey = \"soil.K0\"\nvalue = 0.6\nunit = \"-\"\n"), InputError);  // unknown key
}

}  // namespace
TEST(Calibrate, AnAnchorThatNeverExpandsFailsItsBound) {
  // the study's bound ER_T <= 0.5 after TAE: a tip anchor that never opens (its initial stress at
  // the spherical limit pressure, so its rest force exceeds the target) fails the row
  Dataset d;
  d.name = "bound";
  Observation o;
  o.id = "ER_T_after_TAE_bound";
  o.quantity = "ER_T_after_TAE";
  o.N = {1.0};
  o.kind = Observation::Kind::Bound;
  o.lo = -INFINITY;
  o.hi = 0.5;
  d.observations.push_back(o);
  ParameterSpace space({{"rom.interaction", "linear", 0.0, 0.9}});
  for (double chi_T : {0.1, 1.0}) {
    Scene s = DefaultScene();
    s.rom.tip_stress_fraction = chi_T;
    Objective obj(s, space, d, {{"ER_T_after_TAE", 0.1}}, {1.0});
    const std::vector<Residual> r = obj.Residuals(space.ToUnit({s.rom.interaction}));
    ASSERT_EQ(r.size(), 1u);
    const double ER_T = *ModelValue(obj.last_runs().at(0), "ER_T_after_TAE");
    if (chi_T < 0.5) {
      EXPECT_GT(ER_T, 0.0);
      EXPECT_TRUE(r[0].within);
      EXPECT_EQ(r[0].r, 0.0);
    } else {
      EXPECT_EQ(ER_T, 0.0);
      EXPECT_FALSE(r[0].within);
      EXPECT_NE(r[0].model_text.find("never expanded"), std::string::npos) << r[0].model_text;
      EXPECT_DOUBLE_EQ(r[0].r, kFailedResidual / 0.1);
    }
  }
  EXPECT_TRUE(AnchorNeverExpanded("ER_S_after_SE", 0.0));
  EXPECT_FALSE(AnchorNeverExpanded("ER_S_after_SE", 1e-6));
  EXPECT_FALSE(AnchorNeverExpanded("W_tot", 0.0));
}

}  // namespace burrow::calibration
