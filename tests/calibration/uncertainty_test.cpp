// The calibrated parameters' covariance and its propagation to a design: the least-squares
// covariance of a hand-made linear problem against its closed form, the pseudo-inverse of a
// rank-deficient problem, the shipped calibration's covariance (symmetric, positive semi-definite),
// and prediction intervals that widen with the confidence. Small depths keep each test short.
#include "calibration/uncertainty.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "common/error.h"
#include "common/scene.h"

namespace burrow::calibration {
namespace {

using ::testing::HasSubstr;

const std::string kSource = BURROW_SOURCE_DIR;
const std::string kCalibration = kSource + "/calibration/paper.toml";
const std::string kParams = kSource + "/data/calibrated/wang2024.toml";

Eigen::MatrixXd ToEigen(const std::vector<std::vector<double>>& a) {
  Eigen::MatrixXd m(a.size(), a.empty() ? 0 : a.front().size());
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < a[i].size(); ++j) m(i, j) = a[i][j];
  return m;
}

// a straight line fitted to noisy points: Cov = s^2 (X^T X)^-1 has the textbook closed form
TEST(Uncertainty, LinearLeastSquaresMatchesTheClosedForm) {
  std::vector<double> t = {0, 1, 2, 3, 4, 5, 6};
  std::vector<double> y = {1.1, 2.9, 5.2, 6.8, 9.1, 11.0, 12.8};
  size_t m = t.size();
  double tbar = 0, ybar = 0;
  for (size_t i = 0; i < m; ++i) tbar += t[i] / m, ybar += y[i] / m;
  double Sxx = 0, Sxy = 0;
  for (size_t i = 0; i < m; ++i) Sxx += (t[i] - tbar) * (t[i] - tbar), Sxy += (t[i] - tbar) * (y[i] - ybar);
  double b = Sxy / Sxx, a = ybar - b * tbar;
  std::vector<std::vector<double>> J;  // d r / d (a, b) with r = a + b t - y
  std::vector<double> r;
  double ssr = 0;
  for (size_t i = 0; i < m; ++i) {
    J.push_back({1.0, t[i]});
    r.push_back(a + b * t[i] - y[i]);
    ssr += r.back() * r.back();
  }
  LeastSquaresCovariance c = CovarianceFromJacobian(J, r);
  double s2 = ssr / (m - 2);
  EXPECT_NEAR(c.ssr, ssr, 1e-12);
  EXPECT_NEAR(c.s2, s2, 1e-12);
  EXPECT_EQ(c.rank, 2);
  EXPECT_TRUE(c.null_directions.empty());
  EXPECT_NEAR(c.cov[1][1], s2 / Sxx, 1e-12);                          // var(b)
  EXPECT_NEAR(c.cov[0][0], s2 * (1.0 / m + tbar * tbar / Sxx), 1e-12);  // var(a)
  EXPECT_NEAR(c.cov[0][1], -tbar * s2 / Sxx, 1e-12);                  // cov(a, b)
  EXPECT_DOUBLE_EQ(c.cov[0][1], c.cov[1][0]);
}

// two parameters the residuals see only as their sum: the pseudo-inverse gives the difference no
// variance and names that direction
TEST(Uncertainty, RankDeficientProblemUsesThePseudoInverse) {
  std::vector<std::vector<double>> J = {{1, 1}, {2, 2}, {3, 3}};
  std::vector<double> r = {0.1, -0.2, 0.1};
  LeastSquaresCovariance c = CovarianceFromJacobian(J, r);
  EXPECT_EQ(c.rank, 1);
  ASSERT_EQ(c.null_directions.size(), 1u);
  EXPECT_NEAR(std::abs(c.null_directions[0][0]), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(c.null_directions[0][0], -c.null_directions[0][1], 1e-12);
  // J^T J = 14 [[1, 1], [1, 1]] = 28 e e^T with e = (1, 1) / sqrt 2: (J^T J)^+ = e e^T / 28 = [[1, 1], [1, 1]] / 56
  double s2 = (0.01 + 0.04 + 0.01) / (3 - 2);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(c.cov[i][j], s2 / 56.0, 1e-12);
  // the variance of the difference is zero, that of the sum is not
  double var_diff = c.cov[0][0] + c.cov[1][1] - 2 * c.cov[0][1];
  EXPECT_NEAR(var_diff, 0.0, 1e-14);
  EXPECT_THROW(CovarianceFromJacobian({{1, 0}, {0, 1}}, {0.1, 0.2}), InputError);  // m = p
}

TEST(Uncertainty, NormalQuantileAndItsBounds) {
  EXPECT_NEAR(NormalQuantile(0.5), 0.0, 1e-12);
  EXPECT_NEAR(NormalQuantile(0.95), 1.644854, 1e-5);
  EXPECT_NEAR(NormalQuantile(0.975), 1.959964, 1e-5);
  for (double P : {0.0, 1.0, -0.1, 1.5, std::nan("")}) {
    try {
      NormalQuantile(P, "size --confidence");
      ADD_FAILURE() << P;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("size --confidence = "));
      EXPECT_THAT(e.what(), HasSubstr("must be in (0, 1)"));
    }
  }
}

// the shipped calibration at the shipped values: one covariance for all the tests below
const CalibrationCovariance& Shipped() {
  static const CalibrationCovariance c = CalibratedCovariance(kCalibration, kParams);
  return c;
}

TEST(Uncertainty, ShippedCovarianceIsSymmetricPositiveSemiDefinite) {
  const CalibrationCovariance& c = Shipped();
  ASSERT_EQ(c.parameters, 14);
  EXPECT_GT(c.observations, c.parameters);
  EXPECT_GT(c.s2, 0.0);
  EXPECT_NEAR(c.s2, c.ssr / (c.observations - c.parameters), 1e-12 * c.s2);
  EXPECT_EQ(c.evaluations, 2 * c.parameters + 1);  // one Jacobian, nothing else
  for (const auto* m : {&c.cov_unit, &c.cov}) {
    Eigen::MatrixXd C = ToEigen(*m);
    ASSERT_EQ(C.rows(), 14);
    EXPECT_LE((C - C.transpose()).cwiseAbs().maxCoeff(), 1e-12 * C.cwiseAbs().maxCoeff());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(C);
    EXPECT_GE(eig.eigenvalues().minCoeff(), -1e-9 * eig.eigenvalues().maxCoeff());
  }
  for (size_t j = 0; j < c.keys.size(); ++j) {
    EXPECT_NEAR(c.std_error[j], std::sqrt(c.cov[j][j]), 1e-12 * c.std_error[j] + 1e-300) << c.keys[j];
    EXPECT_GE(c.u[j], 0.0);
    EXPECT_LE(c.u[j], 1.0);
  }
  EXPECT_EQ(c.keys.front(), "soil.phi");
  EXPECT_NEAR(c.values.front(), 32.14626562969467, 1e-12);
  EXPECT_EQ(static_cast<size_t>(c.rank) + c.null_directions.size(), 14u);
  // the undetermined directions are those whose standard deviation exceeds a quarter of the box
  for (double sd : c.null_sd) EXPECT_GT(sd, kMaxDeterminedSd);
  for (size_t j = 0; j < c.keys.size(); ++j) EXPECT_LE(std::sqrt(c.cov_unit[j][j]), kMaxDeterminedSd) << c.keys[j];
}

TEST(Uncertainty, ParameterFileMustHoldTheCalibratedKeys) {
  std::filesystem::path f = std::filesystem::temp_directory_path() / ("burrow_partial_" + std::to_string(getpid()) + ".toml");
  {
    std::ofstream out(f);
    out << "[soil]\nphi = 35\n";
  }
  try {
    CalibratedCovariance(kCalibration, f.string());
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("does not set soil.G_ref"));
  }
  std::filesystem::remove(f);
}

Scene SmallMoonDesign(SizingSpec* spec) {
  Scene base = LoadSceneWithParams(kSource + "/scenes/paper.toml", {kParams}, {"gravity.body=moon"}).scene;
  spec->target_depth = 0.45;
  return SizedScene(base, *spec, BaseDesign(base, DefaultSizingBox(base, spec->limits)));
}

TEST(Uncertainty, IntervalsWidenWithTheConfidence) {
  SizingSpec spec;
  Scene design = SmallMoonDesign(&spec);
  DesignUncertainty lo = PropagateToDesign(Shipped(), design, spec.target_depth, 0.8);
  DesignUncertainty hi = PropagateToDesign(Shipped(), design, spec.target_depth, 0.95);
  EXPECT_EQ(lo.runs, 2 * 14 + 1);
  ASSERT_EQ(lo.quantities.size(), 5u);
  for (size_t i = 0; i < lo.quantities.size(); ++i) {
    const auto &a = lo.quantities[i], &b = hi.quantities[i];
    EXPECT_EQ(a.value, b.value) << a.name;
    EXPECT_EQ(a.sd, b.sd) << a.name;  // the same runs: the same sd
    if (a.name == "cycles") continue;  // set by the geometric advance criterion: hardly any spread
    EXPECT_GT(a.sd, 0.0) << a.name;
    EXPECT_GT(b.half_width, a.half_width) << a.name;
    EXPECT_NEAR(b.half_width / a.half_width, NormalQuantile(0.95) / NormalQuantile(0.8), 1e-12) << a.name;
    EXPECT_DOUBLE_EQ(b.upper, b.value + b.half_width) << a.name;
    EXPECT_EQ(a.sensitivity.size(), 14u);
  }
  // the sd is a property of the design more than of the finite-difference step (the largest forces
  // are piecewise smooth: at this design the shaft force's sd moves by ~20 % between the steps)
  PropagationOptions fine, coarse;
  fine.step = 0.005;
  coarse.step = 0.02;
  DesignUncertainty f = PropagateToDesign(Shipped(), design, spec.target_depth, 0.95, fine);
  DesignUncertainty c = PropagateToDesign(Shipped(), design, spec.target_depth, 0.95, coarse);
  for (size_t i = 0; i < f.quantities.size(); ++i) {
    if (f.quantities[i].name == "cycles") continue;
    EXPECT_NEAR(f.quantities[i].sd, c.quantities[i].sd, 0.3 * f.quantities[i].sd) << f.quantities[i].name;
  }
  EXPECT_GE(hi.assumptions.size(), 5u);
  EXPECT_THAT(hi.assumptions[0], HasSubstr("linearised"));
  // a design with other calibrated values than the covariance's is refused
  Scene other = design;
  other.soil.n_G *= 1.01;
  EXPECT_THROW(PropagateToDesign(Shipped(), other, spec.target_depth, 0.9), InputError);
}

}  // namespace
}  // namespace burrow::calibration
