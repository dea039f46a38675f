// The engine's moving walls (WallDriver): a simple cubic lattice compressed between six walls
// against Hertz theory; element tests' bad input named (the tests' physics: element_physics_test).
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "common/scene.h"
#include "dem_reference/element_test.h"

namespace {

using namespace burrow;
using namespace burrow::dem;

// six walls closing on a cube of n^3 touching spheres by disp each (cosine ramp), then held
class Closing final : public WallDriver {
 public:
  Closing(double half, double disp, double T) : half_(half), disp_(disp), T_(T), planes_(6) {}
  const std::vector<PlaneWall>& PlanesAt(double t) override {
    const double tau = std::min(t / T_, 1.0);
    const double d = disp_ * 0.5 * (1.0 - std::cos(M_PI * tau));
    const double v = tau < 1.0 ? disp_ * 0.5 * M_PI / T_ * std::sin(M_PI * tau) : 0.0;
    for (int a = 0; a < 3; ++a) {
      PlaneWall lo{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, hi = lo;
      lo.point[a] = -half_ + d;
      lo.normal[a] = 1.0;
      lo.velocity[a] = v;
      hi.point[a] = half_ - d;
      hi.normal[a] = -1.0;
      hi.velocity[a] = -v;
      planes_[2 * a] = lo;
      planes_[2 * a + 1] = hi;
    }
    return planes_;
  }
  bool Loads(double, double, const std::vector<WallLoad>& loads) override {
    last = loads;
    return true;
  }
  std::vector<WallLoad> last;

 private:
  double half_, disp_, T_;
  std::vector<PlaneWall> planes_;
};

TEST(WallDriver, CubicLatticeBetweenClosingWallsCarriesTheHertzForce) {
  constexpr int n = 3;
  const double R = 1e-3, disp = 2e-6;  // each wall moves 2 um: overlaps ~1e-3 R
  DemSpec spec;
  spec.grain = MaterialFromShearModulus(1e9, 0.2, 2650.0, 0.5, 0.0);
  spec.wall = spec.grain;
  spec.r_min = spec.r_max = R;
  spec.gravity[2] = 0.0;
  spec.rotation_free = false;
  for (int w = 0; w < 6; ++w) {
    PlaneWall p{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    p.normal[w / 2] = w % 2 ? -1.0 : 1.0;
    spec.planes.push_back(p);
  }
  const DemModel model = BuildDemModel(spec);
  DemState st;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) AddParticle(model, st, (2 * i - n + 1) * R, (2 * j - n + 1) * R, (2 * k - n + 1) * R, R);
  const double T = 2000 * model.dt;
  Closing walls(n * R, disp, T);
  DemWorkspace ws;
  DemRunOptions o;
  o.walls = &walls;
  o.threads = 1;
  o.n_steps = 20000;  // the ramp and 18000 steps of ringing down
  DemSummary sum = DemAdvance(model, st, ws, o);
  ASSERT_EQ(sum.status, DemStatus::kOk) << sum.message;
  // a row: two wall contacts (R* = R) and n - 1 grain contacts (R* = R / 2) carry one force F;
  // F = 4/3 E* sqrt(R*) delta^3/2 gives delta_w = 2^(-1/3) delta_s, 2 delta_w + (n - 1) delta_s = 2 disp
  const double E_eff = model.wall.E_eff;
  const double delta_s = 2.0 * disp / (2.0 * std::pow(2.0, -1.0 / 3.0) + (n - 1));
  const double F = 4.0 / 3.0 * E_eff * std::sqrt(0.5 * R) * std::pow(delta_s, 1.5);
  for (int w = 0; w < 6; ++w) {
    EXPECT_EQ(walls.last[w].contacts, n * n) << w;
    EXPECT_NEAR(walls.last[w].elastic / (n * n * F), 1.0, 2e-3) << "wall " << w;
  }
  // the grain-grain overlaps are the theory's
  const double dx = st.x[1 * n * n] - st.x[0];  // neighbours along x
  EXPECT_NEAR((2 * R - dx) / delta_s, 1.0, 2e-3);
}

Scene SoilScene(const std::vector<std::string>& sets) {
  return LoadScene(std::string(BURROW_SOURCE_DIR) + "/scenes/dem_soil.toml", sets).scene;
}

TEST(ElementTest, BadInputNamesTheField) {
  try {
    MakeElementTestSetup(SoilScene({"soil_test.zone=4"}), ElementTest::kTriaxial);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("soil_test.zone = 4"), std::string::npos) << e.what();
  }
  try {
    MakeElementTestSetup(SoilScene({"soil_test.oedometer_stress=1e3"}), ElementTest::kOedometer);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("soil_test.oedometer_stress"), std::string::npos) << e.what();
  }
}

// A triaxial test that fails in the shear (a column of grains jamming the sample at low pressure)
// keeps its small-strain moduli, measured before it at the isotropic state; one that failed before
// the probes has none, and neither has a triaxial result.
TEST(ElementTest, AFailedShearKeepsTheSmallStrainModuli) {
  const ElementTestSetup setup = MakeElementTestSetup(SoilScene({}), ElementTest::kTriaxial);
  ElementTestResult r;
  r.status = RunStatus::DemFailure;
  r.message = "triaxial: a column of grains jammed the sample";
  r.small.G = 5.8e7, r.small.K = 4.6e7, r.small.poisson = 0.05, r.small.G_emt = 7e7, r.small.K_emt = 5e7;
  nlohmann::json j = ElementTestJson(setup, r);
  EXPECT_EQ(j["status"], "dem_failure");
  ASSERT_TRUE(j.contains("small_strain")) << j.dump(1);
  EXPECT_DOUBLE_EQ(j["small_strain"]["G0"].get<double>(), 5.8e7);
  EXPECT_FALSE(j.contains("triaxial"));
  r.small = SmallStrain{};
  j = ElementTestJson(setup, r);
  EXPECT_FALSE(j.contains("small_strain"));
}

}  // namespace
