#include "calibration/calibrate.h"

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlopt.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "common/error.h"
#include "common/spec_file.h"
#include "common/gravity.h"
#include "common/text.h"

namespace burrow::calibration {
namespace {



[[noreturn]] void Bad(const std::string& path, const std::string& msg) {
  throw InputError("calibration " + path + ": " + msg);
}


double Gravity(const std::string& path, const toml::node& n, const std::string& field) {
  if (auto s = n.value<std::string>()) return ParseGravity(*s, "calibration " + path + ": " + field).N;
  if (auto d = n.value<double>()) return GravityFromN(*d, "calibration " + path + ": " + field).N;
  Bad(path, field + ": must be a number or a text such as \"1/6\" or \"moon\"");
}

std::vector<double> Gravities(const std::string& path, const toml::table& t, const char* key) {
  std::vector<double> out;
  if (!t.contains(key)) return out;
  const toml::array* a = t[key].as_array();
  if (!a) Bad(path, std::string(key) + ": must be an array of gravities");
  for (size_t i = 0; i < a->size(); ++i) out.push_back(Gravity(path, *a->get(i), std::string(key) + "[" + std::to_string(i) + "]"));
  return out;
}

nlopt::algorithm GlobalAlgorithm(const std::string& name, const std::string& path) {
  if (name == "crs2") return nlopt::GN_CRS2_LM;
  if (name == "isres") return nlopt::GN_ISRES;
  if (name == "direct") return nlopt::GN_DIRECT_L;
  if (name == "esch") return nlopt::GN_ESCH;
  Bad(path, "optimizer.global = \"" + name + "\": must be crs2, isres, direct, esch or none");
}

nlopt::algorithm LocalAlgorithm(const std::string& name, const std::string& path) {
  if (name == "bobyqa") return nlopt::LN_BOBYQA;
  if (name == "sbplx") return nlopt::LN_SBPLX;
  if (name == "neldermead") return nlopt::LN_NELDERMEAD;
  if (name == "cobyla") return nlopt::LN_COBYLA;
  Bad(path, "optimizer.local = \"" + name + "\": must be bobyqa, sbplx, neldermead, cobyla or none");
}

struct NloptData {
  Objective* objective;
  std::vector<HistoryPoint>* history;
  std::string stage;
  double best;
  std::vector<double> best_u;
  const Progress* progress;
  const StopRequest* stop;
  bool stopped = false;  // the stop was asked (latched)
  bool Stop() {
    if (!stopped && stop && *stop && (*stop)()) stopped = true;
    return stopped;
  }
};

double NloptObjective(unsigned n, const double* x, double* /*grad*/, void* data) {
  auto* d = static_cast<NloptData*>(data);
  if (d->Stop()) throw nlopt::forced_stop();  // NLopt returns FORCED_STOP with the best point kept
  std::vector<double> u(x, x + n);
  double J;
  try {
    J = (*d->objective)(u);
  } catch (const std::exception&) {
    J = HUGE_VAL;  // counted as a failed evaluation by the objective's run statuses
  }
  if (!std::isfinite(J)) J = 1e30;
  if (J < d->best) {
    d->best = J;
    d->best_u = u;
  }
  HistoryPoint h{d->objective->evaluations(), d->stage, J, d->best};
  d->history->push_back(h);
  if (*d->progress) (*d->progress)(h);
  return J;
}

Sensitivity Analyse(Objective& objective, const ParameterSpace& space, const std::vector<double>& u,
                    std::vector<ParameterEstimate>& est) {
  // central differences of the residuals in the unit cube (one-sided at the bounds)
  std::vector<std::vector<double>> J = ResidualJacobian(objective, u);
  size_t n = u.size();
  NormalInverse ni = PseudoInverseOfNormalMatrix(J);
  Sensitivity s;
  s.singular_values = ni.singular_values;
  double smax = s.singular_values.empty() ? 0.0 : s.singular_values.front();
  double smin = s.singular_values.empty() ? 0.0 : s.singular_values.back();
  s.condition = smin > 0 ? smax / smin : INFINITY;
  // covariance of u from the pseudo-inverse of J^T J (residuals are already scaled by sigma)
  const std::vector<std::vector<double>>& cov = ni.inverse;
  double cutoff = ni.cutoff;
  auto column_norm = [&](size_t j) {
    double q = 0;
    for (const auto& row : J) q += row[j] * row[j];
    return std::sqrt(q);
  };
  s.correlation.assign(n, std::vector<double>(n, 0.0));
  std::vector<double> x = space.ToPhysical(u);
  for (size_t j = 0; j < n; ++j) {
    double sd_u = std::sqrt(std::max(0.0, cov[j][j]));
    bool null_direction = column_norm(j) <= cutoff;
    const auto& p = space.params()[j];
    double dxdu = p.transform == Transform::Log ? x[j] * std::log(p.upper / p.lower) : (p.upper - p.lower);
    est[j].std_error = null_direction ? NAN : sd_u * dxdu;
    est[j].identifiable = !null_direction && sd_u < 0.25;
    if (null_direction)
      s.notes.push_back(p.def->key + ": the targets do not depend on it (not identifiable)");
    else if (sd_u >= 0.25)
      s.notes.push_back(p.def->key + ": poorly determined (std error " + FormatValue(sd_u) +
                        " of its search range)");
    for (size_t k = 0; k < n; ++k) {
      double d = std::sqrt(cov[j][j] * cov[k][k]);
      s.correlation[j][k] = d > 0 ? cov[j][k] / d : (j == k ? 1.0 : 0.0);
    }
  }
  for (size_t j = 0; j < n; ++j)
    for (size_t k = j + 1; k < n; ++k)
      if (std::abs(s.correlation[j][k]) > 0.95)
        s.notes.push_back(space.params()[j].def->key + " and " + space.params()[k].def->key +
                          " are strongly correlated (" + FormatValue(std::round(s.correlation[j][k] * 1000) / 1000) +
                          "): the targets fix a combination of them");
  if (s.notes.empty()) s.notes.push_back("all parameters are determined by the targets (no strong correlation)");
  return s;
}

}  // namespace

std::vector<std::vector<double>> ResidualJacobian(Objective& objective, const std::vector<double>& u, double h,
                                                  std::vector<double>* r0) {
  std::vector<double> r = objective.ResidualVector(u);
  size_t m = r.size(), n = u.size();
  std::vector<std::vector<double>> J(m, std::vector<double>(n, 0.0));
  for (size_t j = 0; j < n; ++j) {
    std::vector<double> up = u, dn = u;
    up[j] = std::min(1.0, u[j] + h);
    dn[j] = std::max(0.0, u[j] - h);
    std::vector<double> ru = objective.ResidualVector(up), rd = objective.ResidualVector(dn);
    for (size_t i = 0; i < m; ++i) J[i][j] = (ru[i] - rd[i]) / (up[j] - dn[j]);
  }
  if (r0) *r0 = r;
  return J;
}

NormalInverse PseudoInverseOfNormalMatrix(const std::vector<std::vector<double>>& J, double relative_cutoff) {
  size_t m = J.size(), n = m ? J.front().size() : 0;
  Eigen::MatrixXd A(m, n);
  for (size_t i = 0; i < m; ++i)
    for (size_t j = 0; j < n; ++j) A(i, j) = J[i][j];
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  NormalInverse out;
  Eigen::VectorXd sv = svd.singularValues();
  Eigen::MatrixXd V = svd.matrixV();
  for (int k = 0; k < sv.size(); ++k) out.singular_values.push_back(sv(k));
  double smax = sv.size() ? sv(0) : 0.0;
  out.cutoff = relative_cutoff * std::max(smax, 1e-300);
  Eigen::MatrixXd inv = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < sv.size(); ++k)
    if (sv(k) > out.cutoff) {
      inv += V.col(k) * V.col(k).transpose() / (sv(k) * sv(k));
      ++out.rank;
    }
  out.V.assign(n, std::vector<double>(static_cast<size_t>(V.cols()), 0.0));
  out.inverse.assign(n, std::vector<double>(n, 0.0));
  for (size_t i = 0; i < n; ++i) {
    for (long k = 0; k < V.cols(); ++k) out.V[i][k] = V(i, k);
    for (size_t j = 0; j < n; ++j) out.inverse[i][j] = inv(i, j);
  }
  return out;
}

CalibrationSpec LoadCalibrationSpec(const std::string& path) {
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    if (!std::filesystem::exists(path)) throw InputError("calibration " + path + ": cannot be read (missing file)");
    Bad(path, "not valid TOML at line " + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
  CheckSpecKeys("calibration", path, t, "", {"title", "scene", "params", "dataset", "gravities", "validate", "gravity_setting", "parameter", "target", "optimizer"});
  CalibrationSpec s;
  s.path = path;
  auto scene = t["scene"].value<std::string>();
  if (!scene) Bad(path, "scene: missing (the scene file to calibrate, relative to this file)");
  s.scene = ResolveRelative(path, *scene);
  if (auto ds = t["dataset"].value<std::string>()) s.dataset = ResolveRelative(path, *ds);
  if (auto* a = t["params"].as_array())
    for (auto&& v : *a) {
      auto str = v.value<std::string>();
      if (!str) Bad(path, "params: must be an array of file names");
      s.params_files.push_back(ResolveRelative(path, *str));
    }
  s.gravities = Gravities(path, t, "gravities");
  s.validate = Gravities(path, t, "validate");
  if (s.gravities.empty()) Bad(path, "gravities: missing or empty (the gravities to fit, e.g. [\"1/6\", 1, 15])");
  if (t.contains("gravity_setting")) {
    const toml::array* gs = t["gravity_setting"].as_array();
    if (!gs) Bad(path, "gravity_setting: must be an array of tables [[gravity_setting]] with N, key, value");
    for (size_t i = 0; i < gs->size(); ++i) {
      std::string where = "gravity_setting[" + std::to_string(i) + "]";
      const toml::table* g = gs->get(i)->as_table();
      if (!g) Bad(path, where + ": must be a table with N, key, value");
      CheckSpecKeys("calibration", path, *g, where + ".", {"N", "key", "value"});
      GravitySetting set;
      if (!g->contains("N")) Bad(path, where + ".N: missing (the gravity it applies at)");
      set.N = Gravity(path, *g->get("N"), where + ".N");
      auto key = (*g)["key"].value<std::string>();
      if (!key) Bad(path, where + ".key: missing (a real-valued scene key, e.g. \"soil.K0\")");
      set.key = *key;
      auto value = (*g)["value"].value<double>();
      if (!value) Bad(path, where + ".value: missing or not a number (in the key's scene-file unit)");
      set.value = *value;
      s.gravity_settings.push_back(set);
    }
  }

  const toml::array* params = t["parameter"].as_array();
  if (!params || params->empty()) Bad(path, "parameter: give at least one [[parameter]] with a key");
  for (size_t i = 0; i < params->size(); ++i) {
    const toml::table* p = params->get(i)->as_table();
    std::string where = "parameter[" + std::to_string(i) + "]";
    if (!p) Bad(path, where + ": must be a table");
    CheckSpecKeys("calibration", path, *p, where, {"key", "lower", "upper", "transform"});
    FreeParameterSpec f;
    auto key = (*p)["key"].value<std::string>();
    if (!key) Bad(path, where + ".key: missing");
    f.key = *key;
    if (auto v = (*p)["lower"].value<double>()) f.lower = *v;
    if (auto v = (*p)["upper"].value<double>()) f.upper = *v;
    if (auto v = (*p)["transform"].value<std::string>()) f.transform = *v;
    s.parameters.push_back(f);
  }
  const toml::array* targets = t["target"].as_array();
  if (!targets || targets->empty()) Bad(path, "target: give at least one [[target]] with a quantity");
  for (size_t i = 0; i < targets->size(); ++i) {
    const toml::table* p = targets->get(i)->as_table();
    std::string where = "target[" + std::to_string(i) + "]";
    if (!p) Bad(path, where + ": must be a table");
    CheckSpecKeys("calibration", path, *p, where, {"quantity", "sigma"});
    Target tg;
    auto q = (*p)["quantity"].value<std::string>();
    if (!q) Bad(path, where + ".quantity: missing");
    tg.quantity = *q;
    if (auto v = (*p)["sigma"].value<double>()) tg.sigma = *v;
    s.targets.push_back(tg);
  }
  if (const toml::table* o = t["optimizer"].as_table()) {
    CheckSpecKeys("calibration", path, *o, "optimizer",
              {"global", "local", "global_evaluations", "local_evaluations", "max_seconds", "seed", "x_tolerance"});
    OptimizerSpec& op = s.optimizer;
    if (auto v = (*o)["global"].value<std::string>()) op.global = *v;
    if (auto v = (*o)["local"].value<std::string>()) op.local = *v;
    if (auto v = (*o)["global_evaluations"].value<int64_t>()) op.global_evaluations = *v;
    if (auto v = (*o)["local_evaluations"].value<int64_t>()) op.local_evaluations = *v;
    if (auto v = (*o)["max_seconds"].value<double>()) op.max_seconds = *v;
    if (auto v = (*o)["seed"].value<int64_t>()) op.seed = static_cast<unsigned>(*v);
    if (auto v = (*o)["x_tolerance"].value<double>()) op.x_tolerance = *v;
    if (op.global != "none") GlobalAlgorithm(op.global, path);
    if (op.local != "none") LocalAlgorithm(op.local, path);
    if (op.global_evaluations < 0 || op.local_evaluations < 0)
      Bad(path, "optimizer: evaluation budgets must be >= 0");
    if (!(op.max_seconds > 0)) Bad(path, "optimizer.max_seconds = " + FormatValue(op.max_seconds) + ": must be > 0");
  }
  return s;
}

CalibrationResult Calibrate(const CalibrationSpec& spec, const Scene& base, const Dataset& dataset,
                            const Progress& progress, const StopRequest& stop) {
  auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&]() { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  ParameterSpace space(spec.parameters);
  Objective objective(base, space, dataset, spec.targets, spec.gravities, true, spec.gravity_settings);
  // the held-out set is checked before minutes of fitting, not after
  std::optional<Objective> held;
  if (!spec.validate.empty()) {
    held.emplace(base, space, dataset, spec.targets, spec.validate, false, spec.gravity_settings);
    if (held->observation_count() == 0)
      throw InputError("calibration " + spec.path + ": validate: the dataset has no observation of the targets at "
                       "the held-out gravities");
  }

  // the start: the base scene's values (clamped into the search box)
  std::vector<double> x0;
  for (const auto& p : space.params()) x0.push_back(*p.def->real(const_cast<Scene&>(base)) / p.def->to_si);
  std::vector<double> u = space.ToUnit(x0);

  CalibrationResult res;
  res.before = objective.Residuals(u);
  for (const auto& r : res.before) res.objective_before += r.r * r.r;
  res.history.push_back({objective.evaluations(), "start", res.objective_before, res.objective_before});

  NloptData data{&objective, &res.history, "global", res.objective_before, u, &progress, &stop};
  nlopt::srand(spec.optimizer.seed);
  size_t n = space.size();
  auto run_stage = [&](nlopt::algorithm alg, long budget, const char* name) {
    if (budget <= 0 || elapsed() >= spec.optimizer.max_seconds) return;
    if (data.Stop()) {  // asked before this stage began: it does not run
      res.interrupted = true;
      return;
    }
    nlopt::opt opt(alg, n);
    opt.set_lower_bounds(std::vector<double>(n, 0.0));
    opt.set_upper_bounds(std::vector<double>(n, 1.0));
    opt.set_min_objective(NloptObjective, &data);
    opt.set_maxeval(static_cast<int>(budget));
    opt.set_maxtime(spec.optimizer.max_seconds - elapsed());
    if (std::string(name) == "local") {
      opt.set_xtol_abs(spec.optimizer.x_tolerance);
      opt.set_initial_step(0.05);
    }
    data.stage = name;
    std::vector<double> x = data.best_u;
    double f = 0.0;
    try {
      nlopt::result r = opt.optimize(x, f);
      res.termination += std::string(name) + ": " + (r == nlopt::MAXEVAL_REACHED ? "evaluation budget"
                                                     : r == nlopt::MAXTIME_REACHED ? "time budget"
                                                     : r == nlopt::XTOL_REACHED   ? "converged (x tolerance)"
                                                     : r == nlopt::FTOL_REACHED   ? "converged (f tolerance)"
                                                                                  : "stopped (" + std::to_string(r) + ")") +
                         "; ";
    } catch (const nlopt::forced_stop&) {
      res.termination += std::string(name) + ": interrupted (best point so far kept); ";
      res.interrupted = true;
    } catch (const std::exception& e) {
      res.termination += std::string(name) + ": " + (data.stopped ? "interrupted (best point so far kept)" : e.what()) + "; ";
      res.interrupted = res.interrupted || data.stopped;
    }
  };
  if (spec.optimizer.global != "none")
    run_stage(GlobalAlgorithm(spec.optimizer.global, spec.path), spec.optimizer.global_evaluations, "global");
  if (spec.optimizer.local != "none")
    run_stage(LocalAlgorithm(spec.optimizer.local, spec.path), spec.optimizer.local_evaluations, "local");

  u = data.best_u;
  std::vector<double> x = space.ToPhysical(u);
  for (size_t i = 0; i < n; ++i) {
    const auto& p = space.params()[i];
    res.parameters.push_back({p.def->key, p.def->unit, x0[i], x[i], p.lower, p.upper, NAN, false});
  }
  res.sensitivity = Analyse(objective, space, u, res.parameters);
  res.after = objective.Residuals(u);
  for (const auto& r : res.after) res.objective_after += r.r * r.r;
  if (held) {
    res.validation_before = held->Residuals(space.ToUnit(x0));
    res.validation_after = held->Residuals(u);
  }
  res.evaluations = objective.evaluations();
  res.failed_runs = objective.failed_runs();
  res.wall_time_s = elapsed();
  return res;
}

std::string ParametersToml(const CalibrationSpec& spec, const CalibrationResult& result) {
  std::ostringstream out;
  out << "# calibrated by `burrow calibrate " << spec.path << "` (objective " << FormatValue(result.objective_before)
      << " -> " << FormatValue(result.objective_after) << ", " << result.evaluations << " evaluations)\n"
      << "# load with";
  // the spec's own parameter files (the measured soil, say) were applied under these values
  for (const auto& f : spec.params_files) out << " --params " << std::filesystem::path(f).lexically_normal().string();
  out << " --params FILE\n";
  std::string section;
  for (const auto& p : result.parameters) {
    auto dot = p.key.find('.');
    std::string sec = p.key.substr(0, dot), name = p.key.substr(dot + 1);
    if (sec != section) out << "\n[" << sec << "]\n", section = sec;
    out << name << " = " << FormatValue(p.value) << "  # [" << p.unit << "] search range " << FormatValue(p.lower)
        << " .. " << FormatValue(p.upper) << (p.identifiable ? "" : " (poorly determined)") << "\n";
  }
  // what the values were fitted to: reports mark these quantities at these gravities as fitted
  std::string targets, gravities;
  for (const auto& t : spec.targets) targets += (targets.empty() ? "" : ", ") + t.quantity;
  for (double N : spec.gravities) gravities += (gravities.empty() ? "" : ", ") + FormatValue(N);
  out << "\n[calibration]\nspec = \"" << spec.path << "\"\ntargets = \"" << targets << "\"\ngravities = \"" << gravities
      << "\"  # [-] N\n";
  return out.str();
}

std::string HistoryCsvRow(const HistoryPoint& h) {
  return std::to_string(h.evaluation) + ',' + h.stage + ',' + FormatValue(h.objective) + ',' + FormatValue(h.best) + '\n';
}

nlohmann::json ResidualsJson(const std::vector<Residual>& rs) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& r : rs) {
    nlohmann::json j = {{"id", r.id},         {"quantity", r.quantity}, {"N", r.N},     {"published", r.published},
                        {"model", r.model_text}, {"r", r.r},            {"within", r.within}};
    j["rel_error"] = std::isfinite(r.rel_error) ? nlohmann::json(r.rel_error) : nlohmann::json(nullptr);
    a.push_back(j);
  }
  return a;
}

nlohmann::json CalibrationJson(const std::string& calibration_file, const CalibrationResult& r) {
  nlohmann::json j = {{"calibration", calibration_file},
                      {"status", r.interrupted ? "interrupted" : "ok"},
                      {"objective_before", r.objective_before},
                      {"objective_after", r.objective_after},
                      {"evaluations", r.evaluations},
                      {"failed_runs", r.failed_runs},
                      {"wall_time_s", r.wall_time_s},
                      {"termination", r.termination},
                      {"interrupted", r.interrupted},
                      {"fitted", ResidualsJson(r.after)},
                      {"fitted_before", ResidualsJson(r.before)},
                      {"validation", ResidualsJson(r.validation_after)},
                      {"validation_before", ResidualsJson(r.validation_before)},
                      {"notes", r.sensitivity.notes},
                      {"singular_values", r.sensitivity.singular_values},
                      {"correlation", r.sensitivity.correlation}};
  nlohmann::json ps = nlohmann::json::array();
  for (const auto& p : r.parameters)
    ps.push_back({{"key", p.key}, {"unit", p.unit}, {"start", p.start}, {"value", p.value}, {"lower", p.lower},
                  {"upper", p.upper}, {"identifiable", p.identifiable},
                  {"std_error", std::isfinite(p.std_error) ? nlohmann::json(p.std_error) : nlohmann::json(nullptr)}});
  j["parameters"] = ps;
  return j;
}

}  // namespace burrow::calibration
