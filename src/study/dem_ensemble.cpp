#include "study/dem_ensemble.h"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_statistics_double.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "calibration/quantities.h"
#include "common/error.h"
#include "common/output.h"
#include "common/scaling.h"
#include "common/text.h"
#include "study/rom_vs_dem.h"

namespace burrow::study {
namespace {

using json = nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Number(double v) { return std::isfinite(v) ? FormatNumber("%.4g", v) : "-"; }

json Finite(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// the stages' controlling forces: (stage, timeseries.csv column, label)
struct StageForce {
  const char* stage;
  const char* column;
  const char* label;
};
const StageForce kStageForces[] = {{"SE", "F_S_r_N", "F_S,r"},      {"TPO", "Q_T_N", "Q_T"},
                                   {"TPO", "F_x_N", "F_x"},         {"TAE", "F_Tcyl_r_N", "F_Tcyl,r"},
                                   {"SC", "F_S_r_N", "F_S,r"},      {"SR", "Q_S_N", "Q_S"},
                                   {"TAC", "F_Tcyl_r_N", "F_Tcyl,r"}};

// one member's curve of a column in a stage: (time since the stage began [s], value)
using Curve = std::vector<std::pair<double, double>>;

std::map<std::string, std::vector<std::vector<std::string>>> ReadTimeSeries(const std::string& path,
                                                                            std::vector<std::string>* header) {
  std::map<std::string, std::vector<std::vector<std::string>>> by_stage;
  std::istringstream in(ReadTextFile(path, "DEM time series"));
  std::string line;
  if (!std::getline(in, line)) return by_stage;
  *header = Split(line, ',');
  const auto stage_col = std::find(header->begin(), header->end(), "stage") - header->begin();
  while (std::getline(in, line)) {
    auto f = Split(line, ',');
    if (f.size() == header->size()) by_stage[f[size_t(stage_col)]].push_back(std::move(f));
  }
  return by_stage;
}

Curve CurveOf(const std::vector<std::vector<std::string>>& rows, const std::vector<std::string>& header,
              const std::string& column) {
  const auto t_col = size_t(std::find(header.begin(), header.end(), "t_s") - header.begin());
  const auto c = size_t(std::find(header.begin(), header.end(), column) - header.begin());
  Curve curve;
  if (rows.empty() || t_col >= header.size() || c >= header.size()) return curve;
  const double t0 = std::stod(rows.front()[t_col]);
  for (const auto& r : rows) curve.emplace_back(std::stod(r[t_col]) - t0, std::stod(r[c]));
  return curve;
}

// the value of a curve at time t by linear interpolation; NaN outside it
double At(const Curve& c, double t) {
  if (c.empty() || t < c.front().first || t > c.back().first) return kNaN;
  auto it = std::lower_bound(c.begin(), c.end(), t, [](const auto& p, double x) { return p.first < x; });
  if (it == c.begin()) return it->second;
  const auto& [t1, v1] = *it;
  const auto& [t0, v0] = *(it - 1);
  return t1 > t0 ? v0 + (v1 - v0) * (t - t0) / (t1 - t0) : v1;
}

std::string CurveFileStem(const Ensemble& e, const StageForce& f) {
  std::string N = FormatNumber("%.4g", e.N);
  std::replace(N.begin(), N.end(), '.', 'p');
  std::string d = FormatNumber("%.4g", 1e3 * e.cone_diameter);
  std::replace(d.begin(), d.end(), '.', 'p');
  std::string col = f.column;
  std::string variant;
  for (char ch : e.variant) variant += std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' ? ch : '-';
  return "ens_N" + N + "_d" + d + (variant.empty() ? "" : "_" + variant) + "_" + f.stage + "_" +
         col.substr(0, col.size() - 2);
}

// the members with a time series: their names (folder) and, per entry of kStageForces, its curve
struct MemberCurves {
  std::string name;
  std::vector<Curve> curves;
};
std::vector<MemberCurves> ReadMemberCurves(const Ensemble& e) {
  std::vector<MemberCurves> out;
  for (const auto& dir : e.members) {
    const std::string path = dir + "/timeseries.csv";
    if (!std::filesystem::exists(path)) continue;
    std::vector<std::string> header;
    const auto rows = ReadTimeSeries(path, &header);
    MemberCurves m{std::filesystem::path(dir).filename().string(), {}};
    for (const auto& f : kStageForces) {
      const auto it = rows.find(f.stage);
      m.curves.push_back(it == rows.end() ? Curve{} : CurveOf(it->second, header, f.column));
    }
    out.push_back(std::move(m));
  }
  return out;
}

// every resolved scene value that can change a run's physics, as text: the members of one ensemble
// differ in dem.seed only (dem.threads, the checkpoint, snapshot and record intervals change no number)
std::map<std::string, std::string> PhysicalValues(const LoadedScene& loaded) {
  static const std::set<std::string> kIgnored = {"dem.seed", "dem.threads", "dem.checkpoint_every", "dem.vtk_every",
                                                 "dem.record_every"};
  std::map<std::string, std::string> v;
  for (const ResolvedValue& r : loaded.values)
    if (!kIgnored.count(r.key)) v[r.key] = r.text;
  return v;
}

}  // namespace

double EnsembleQuantity::RelativeHalfWidth() const {
  return n >= 2 && mean != 0.0 ? ci_half / std::abs(mean) : kNaN;
}

int Ensemble::complete() const {
  int c = 0;
  for (size_t k = 0; k < status.size(); ++k)
    if (status[k] == "ok" && stage_ends[k].find("TAC:") != std::string::npos) ++c;
  return c;
}

std::vector<Ensemble> SummariseEnsembles(const std::vector<std::string>& dirs, const Dataset* published) {
  struct Member {
    std::string dir;
    RunSummary run;
    std::string status;
  };
  struct Group {
    double cone_diameter, N;
    std::map<std::string, std::string> values;
    size_t first;  // the position of its first folder in `dirs`
    std::vector<Member> members;
  };
  // (cone diameter, N, every other physical value) -> members, in the order given
  std::map<std::tuple<double, double, std::map<std::string, std::string>>, Group> groups;
  for (size_t i = 0; i < dirs.size(); ++i) {
    const std::string& dir = dirs[i];
    const json dem = ReadDemSummary(dir, "dem-ensemble");
    const LoadedScene loaded = LoadSceneWithParams(dir + "/scene.toml", {}, {});
    const Scene& scene = loaded.scene;
    Member m{dir, DemRunSummary(dem, dir + "/summary.json"), dem.value("status", std::string("?"))};
    auto values = PhysicalValues(loaded);
    Group& g = groups[{scene.probe.cone_diameter, scene.gravity.N, values}];
    if (g.members.empty()) g = Group{scene.probe.cone_diameter, scene.gravity.N, std::move(values), i, {}};
    g.members.push_back(std::move(m));
  }
  // at each (diameter, gravity) the group with the most members (of equal ones, the first given) is
  // the ensemble; the others are variants of it, named by the values that differ
  std::map<std::pair<double, double>, const Group*> main;
  for (const auto& [key, g] : groups) {
    const Group*& best = main[{g.cone_diameter, g.N}];
    if (!best || g.members.size() > best->members.size() ||
        (g.members.size() == best->members.size() && g.first < best->first))
      best = &g;
  }
  std::vector<Ensemble> out;
  for (auto& [key, g] : groups) {
    const auto& members = g.members;
    Ensemble e;
    e.cone_diameter = g.cone_diameter;
    e.N = g.N;
    const Group* ref = main[{g.cone_diameter, g.N}];
    if (ref != &g)
      for (const auto& [k, v] : g.values) {
        const auto it = ref->values.find(k);
        if (it == ref->values.end() || it->second != v)
          e.variant += (e.variant.empty() ? "" : ", ") + k + " = " + v;
      }
    for (const auto& m : members) {
      e.members.push_back(m.dir);
      e.status.push_back(m.status);
      e.stage_ends.push_back(FirstCycleEnds(m.run, true));
      e.superseded.push_back(std::filesystem::exists(m.dir + "/superseded.md"));
    }
    // the ROM-DEM comparison's quantities and the paper table's (in the table's order)
    for (const calibration::Observable& ob : calibration::Observables()) {
      const calibration::Observable* o = &ob;
      if (!(o->uses & (calibration::kUseDemComparison | calibration::kUsePaper)) || o->is_category() || o->ip) continue;
      EnsembleQuantity q;
      q.name = o->name;
      q.label = o->label;
      q.unit = o->unit;
      std::vector<double> v;
      for (const auto& m : members) {
        q.values.push_back(o->Value(m.run));
        if (q.values.back()) v.push_back(*q.values.back());
      }
      q.n = int(v.size());
      if (q.n == 0) continue;
      q.mean = gsl_stats_mean(v.data(), 1, v.size());
      q.sd = q.n > 1 ? gsl_stats_sd_m(v.data(), 1, v.size(), q.mean) : 0.0;
      q.ci_half = q.n > 1 ? gsl_cdf_tdist_Pinv(0.975, double(q.n - 1)) * q.sd / std::sqrt(double(q.n)) : kNaN;
      q.scaled_mean = o->dimension ? ScaleQuantity(q.mean, *o->dimension, e.N, 1.0) : q.mean;
      if (published)
        for (const Observation* ob : Find(*published, q.name, e.N))
          if (ob->kind == Observation::Kind::Value && ob->N.size() == 1) {
            q.published = ob->value;
            q.published_id = ob->id;
            break;
          }
      e.quantities.push_back(std::move(q));
    }
    out.push_back(std::move(e));
  }
  return out;
}

std::string EnsembleMarkdown(const std::vector<Ensemble>& ensembles, const std::string& command) {
  std::ostringstream md;
  md << "<!-- made by: " << command << " -->\n";
  for (const auto& e : ensembles) {
    md << "\n### N = " << FormatValue(e.N) << ", d_c = " << FormatNumber("%.4g", 1e3 * e.cone_diameter) << " mm"
       << (e.variant.empty() ? "" : ", " + e.variant) << ": " << e.members.size()
       << (e.members.size() == 1 ? " member, " : " members, ") << e.complete()
       << " complete\n\n";
    md << "| member | status | stage ends |\n|---|---|---|\n";
    for (size_t k = 0; k < e.members.size(); ++k)
      md << "| " << e.members[k] << " | " << e.status[k] << (e.superseded[k] ? " (superseded: superseded.md)" : "")
         << " | " << e.stage_ends[k] << " |\n";
    md << "\n| quantity | unit | n | mean | SD | 95 % CI of the mean | half-width / mean | mean at 1 g (Table 2) | study |\n"
          "|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& q : e.quantities) {
      const double rel = q.RelativeHalfWidth();
      md << "| " << q.label << " | " << q.unit << " | " << q.n << " | " << Number(q.mean) << " | "
         << (q.n > 1 ? Number(q.sd) : "-") << " | "
         << (q.n > 1 ? Number(q.mean - q.ci_half) + " .. " + Number(q.mean + q.ci_half) : "-") << " | "
         << (std::isfinite(rel) ? FormatNumber("%.1f %%", 100.0 * rel) : "-") << " | " << Number(q.scaled_mean) << " | "
         << (q.published ? Number(*q.published) : "-") << " |\n";
    }
  }
  return md.str();
}

EnsembleCurves EnsembleCurveFigures(const std::vector<Ensemble>& ensembles) {
  EnsembleCurves out;
  for (const auto& e : ensembles) {
    const auto members = ReadMemberCurves(e);
    for (size_t k = 0; k < std::size(kStageForces); ++k) {
      const StageForce& f = kStageForces[k];
      const Curve* grid = nullptr;  // the longest member curve's times
      size_t with_data = 0;
      for (const auto& m : members) {
        with_data += !m.curves[k].empty();
        if (!grid || m.curves[k].size() > grid->size()) grid = &m.curves[k];
      }
      if (with_data == 0) continue;
      const std::string stem = CurveFileStem(e, f), csv_name = stem + ".csv";
      std::ostringstream csv;
      csv << "t_s";
      for (const auto& m : members) csv << "," << m.name << "_N";
      csv << ",mean_N,mean_minus_sd_N,mean_plus_sd_N,members_in_stage\n";
      for (const auto& [t, unused] : *grid) {
        std::vector<double> v;
        csv << FormatNumber("%.6g", t);
        for (const auto& m : members) {
          const double x = At(m.curves[k], t);
          csv << "," << (std::isfinite(x) ? FormatNumber("%.6g", x) : "");
          if (std::isfinite(x)) v.push_back(x);
        }
        const double mean = v.empty() ? kNaN : gsl_stats_mean(v.data(), 1, v.size());
        const double sd = v.size() > 1 ? gsl_stats_sd_m(v.data(), 1, v.size(), mean) : 0.0;
        auto cell = [](double x) { return std::isfinite(x) ? FormatNumber("%.6g", x) : std::string(); };
        csv << "," << cell(mean) << "," << cell(mean - sd) << "," << cell(mean + sd) << "," << v.size() << "\n";
      }
      out.data.push_back({csv_name, csv.str()});

      const int n = int(members.size());
      PlotSpec p;
      p.name = stem;
      p.title = std::string(f.label) + " in " + f.stage + ", N = " + FormatValue(e.N) + ", d_c " +
                FormatNumber("%.4g", 1e3 * e.cone_diameter) + " mm" + (e.variant.empty() ? "" : ", " + e.variant) +
                ": " + std::to_string(with_data) + " packings";
      p.xlabel = std::string("time since ") + f.stage + " began [s]";
      p.ylabel = std::string(f.label) + " [N]";
      // columns: t, the members, mean, mean - SD, mean + SD (filledcurves takes x:y1:y2)
      p.series.push_back({"mean +- SD", csv_name, "1:" + std::to_string(n + 3) + ":" + std::to_string(n + 4),
                          "filledcurves fs transparent solid 0.25 noborder", ""});
      for (int j = 0; j < n; ++j)
        p.series.push_back({members[size_t(j)].name, csv_name, "1:" + std::to_string(j + 2), "lines", ""});
      p.series.push_back({"mean", csv_name, "1:" + std::to_string(n + 2), "lines lc rgb 'black' dt 2", ""});
      out.figures.push_back(std::move(p));
    }
  }
  return out;
}

json EnsembleJson(const std::vector<Ensemble>& ensembles) {
  json arr = json::array();
  for (const auto& e : ensembles) {
    json qs = json::object();
    for (const auto& q : e.quantities) {
      json values = json::array();
      for (const auto& v : q.values) values.push_back(v ? json(*v) : json(nullptr));
      qs[q.name] = {{"unit", q.unit},
                    {"n", q.n},
                    {"mean", Finite(q.mean)},
                    {"sd", Finite(q.sd)},
                    {"ci95_half", Finite(q.ci_half)},
                    {"scaled_mean", Finite(q.scaled_mean)},
                    {"values", values},
                    {"published", q.published ? json(*q.published) : json(nullptr)}};
    }
    arr.push_back({{"N", e.N},
                   {"cone_diameter", e.cone_diameter},
                   {"variant", e.variant},
                   {"members", e.members},
                   {"status", e.status},
                   {"stage_ends", e.stage_ends},
                   {"superseded", e.superseded},
                   {"complete", e.complete()},
                   {"quantities", qs}});
  }
  return {{"ensembles", arr}};
}

}  // namespace burrow::study
