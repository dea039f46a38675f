// The seed study's gravity table: the levels' runs, the comparison, the summary JSON and the
// report (see paper.h).
#include "study/paper.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "calibration/quantities.h"
#include "common/data_dir.h"
#include "common/error.h"
#include "common/output.h"
#include "common/scene.h"
#include "common/text.h"
#include "rom/anchor.h"
#include "rom/cycle.h"
#include "rom/penetration.h"
#include "rom/probe_geometry.h"
#include "study/paper_figures.h"

namespace burrow::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

constexpr const char* kCalibratedParams = "calibrated/wang2024.toml";  // under the data folder
constexpr int kIpPoints = 68;       // IP curve: 68 depths, 5 mm apart for the 0.34 m of the study
constexpr int kAnchorPoints = 100;  // Fig. 7: F(ER) at 101 expansion ratios
constexpr double kTimeseriesInterval = 2e-3;  // [s] spacing of timeseries.csv (Fig. 9 keeps every sample)

/// Where a resolved value came from: parameter files and --set both reach the scene as overrides.
std::string SourceName(const ResolvedValue& v, const std::vector<std::string>& param_keys,
                       const std::vector<std::string>& sets) {
  switch (v.source) {
    case ValueSource::Default: return "default";
    case ValueSource::File: return "scene";
    case ValueSource::Override: break;
  }
  if (v.key.rfind("gravity.", 0) == 0) return "burrow paper (each level)";
  for (const auto& s : sets)
    if (Trim(s.substr(0, s.find('='))) == v.key) return "--set";
  if (std::find(param_keys.begin(), param_keys.end(), v.key) != param_keys.end()) return "parameter file";
  return "override";
}

/// A path as short as it can be said from the working directory.
std::string ShortPath(const std::string& p) {
  std::error_code ec;
  fs::path rel = fs::path(p).lexically_proximate(fs::current_path(ec));
  std::string r = rel.string();
  return ec || r.empty() || r.rfind("..", 0) == 0 ? p : r;
}

/// Shell-quotes a word for a printed command line when it needs it.
std::string ShellWord(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:,+@") ==
                        std::string::npos)
    return s;
  std::string out = "'";
  for (char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

/// A TOML value text as JSON: number, boolean, string (quoted TOML strings unquoted).
json ValueJson(const std::string& text) {
  if (text.size() >= 2 && text.front() == '"' && text.back() == '"') {
    try {
      return json::parse(text);  // TOML basic strings use JSON's escapes
    } catch (const json::exception&) {
      return text.substr(1, text.size() - 2);
    }
  }
  if (text == "true") return true;
  if (text == "false") return false;
  try {
    size_t used = 0;
    if (text.find_first_of(".eEinIN") == std::string::npos) {  // an integer stays one
      long long i = std::stoll(text, &used);
      if (used == text.size()) return i;
    }
    double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  return text;
}

/// NaN guard: nlohmann writes NaN as null silently; find them so the report can say where and why.
void CollectNonFinite(json& j, const std::string& path, std::vector<std::string>* where) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) CollectNonFinite(it.value(), path + "/" + it.key(), where);
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i) CollectNonFinite(j[i], path + "/" + std::to_string(i), where);
  } else if (j.is_number_float() && !std::isfinite(j.get<double>())) {
    where->push_back(path + " (" + FormatValue(j.get<double>()) + ")");
    j = nullptr;
  }
}

/// The calibrated parameter file shipped with the data (installed or the checkout's, common/data_dir.h),
/// or "" when there is none. Not the working directory's: the defaults do not depend on where the
/// command is run from.
// the report's line on what the parameters were fitted to, with how many compared rows of each role
// are within
std::string FitText(const PaperResult& res) {
  if (!res.fit.known)
    return "fit: the parameters name no calibration, so no row can be told fitted or predicted";
  int n[2] = {0, 0}, in[2] = {0, 0};
  for (const auto& r : res.rows)
    if (r.primary && !r.role.empty()) {
      const int k = r.role == "fitted" ? 0 : 1;
      ++n[k];
      in[k] += r.within.value_or(false);
    }
  std::vector<std::string> N;
  for (double g : res.fit.gravities) {
    std::string label = FormatNumber("%.4g", g);  // as the levels write it ("1/6") where it is one
    for (const auto& L : res.levels)
      if (std::abs(L.N - g) <= 1e-9 * std::max(1.0, g)) label = L.label;
    N.push_back(label);
  }
  return "fit: the parameters were fitted by `" + res.levels.front().loaded.scene.calibration.spec + "` to " +
         std::to_string(res.fit.targets.size()) + " quantities at N = " + Join(N, ", ") + ": " + std::to_string(n[0]) +
         " of the table's compared rows are those targets (fitted; " + std::to_string(in[0]) + " within), " +
         std::to_string(n[1]) + " were not fitted (predicted; " + std::to_string(in[1]) + " within)";
}

std::string DefaultParamsFile() {
  std::string p = ShippedParamsFile();
  return p.empty() ? p : ShortPath(p);
}

std::string DefaultSceneFile() { return ShortPath(ShippedSceneFile()); }

/// The ROM's cycle at one level, with the time series, the IP curve and the shaft anchor curve.
void RunLevel(PaperLevel& L, int index, double record_interval) {
  const Scene& s = L.loaded.scene;
  rom::CycleOptions opt;
  opt.record_interval = record_interval;
  std::ostringstream ts;
  double next_keep = -1.0;  // timeseries.csv: one sample per kTimeseriesInterval and every stage change
  Stage last_stage = Stage::TAC;
  rom::CycleRecorder rec = [&](const CycleSample& x) {
    if (x.t >= next_keep || x.stage != last_stage) {
      ts << SampleRow(index, L.N, x);
      next_keep = x.t + kTimeseriesInterval * (1.0 - 1e-9);
      last_stage = x.stage;
    }
    if (x.cycle == 1 && x.stage == Stage::TPO) L.tpo.push_back(x);
  };
  L.run = rom::RunCycles(s, opt, rec);
  L.timeseries = ts.str();
  L.ip = rom::PenetrationCurve(s, kIpPoints);
  // Fig. 7: the shaft anchor as the cycle builds it at the start of cycle 1 (rom/cycle.cpp)
  rom::ProbeGeometry g = rom::MakeProbeGeometry(s.probe);
  rom::PartDepths d = rom::DepthsClosed(g, s.ip.depth);
  rom::AnchorCurve shaft(s, rom::AnchorKind::Shaft, d.shaft_top, d.shaft_bot, g.R_S, 1.2 * s.cycle.ER_S_max + 0.05);
  for (int k = 0; k <= kAnchorPoints; ++k) {
    double ER = s.cycle.ER_S_max * k / kAnchorPoints;
    L.anchor_ER.push_back(ER);
    L.anchor_F.push_back(shaft.Force(ER));
  }
}

std::string Line(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Line(const char* format, ...) {
  char buf[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  return buf;
}

}  // namespace

const std::vector<std::string>& PaperLevelLabels() {
  static const std::vector<std::string> labels = {"1/6", "1/3", "1", "5", "10", "15"};
  return labels;
}

PaperResult RunPaper(const PaperOptions& a, const ProgressFn& progress) {
  auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  auto t0 = std::chrono::steady_clock::now();
  PaperResult res;
  res.options = a;
  // inputs: everything is read and validated before anything runs
  for (const auto& s : a.sets) {
    std::string key = Trim(s.substr(0, s.find('=')));
    if (key.rfind("gravity.", 0) == 0)
      throw InputError("--set " + s + ": burrow paper runs the study's six gravities itself; drop the gravity "
                       "override (use burrow run for one gravity)");
  }
  if (!(a.tolerance >= 0.0 && std::isfinite(a.tolerance)))
    throw InputError("--tolerance = " + FormatValue(a.tolerance) + ": must be a finite number >= 0");
  res.scene_path = a.scene.empty() ? DefaultSceneFile() : a.scene;
  res.param_files = a.params;
  if (res.param_files.empty()) {
    std::string def = DefaultParamsFile();
    if (def.empty()) res.uncalibrated = true;
    else res.param_files.push_back(def);
  }
  json parameters;
  std::vector<std::string> param_keys;
  if (res.uncalibrated) {
    parameters = "defaults (uncalibrated)";
  } else {
    json values = json::object();
    for (const auto& f : res.param_files)
      for (const auto& assignment : ReadParameterFile(f)) {
        auto eq = assignment.find('=');
        values[assignment.substr(0, eq)] = ValueJson(assignment.substr(eq + 1));
        param_keys.push_back(assignment.substr(0, eq));
      }
    parameters = {{"files", res.param_files}, {"values", values}};
  }
  res.dataset = LoadDataset(DefaultDatasetPath());
  const Dataset& ds = res.dataset;
  res.dataset.path = ShortPath(res.dataset.path);
  std::vector<PaperLevel>& levels = res.levels;
  for (const auto& label : PaperLevelLabels()) {
    PaperLevel L;
    L.label = label;
    std::vector<std::string> overrides = a.sets;
    overrides.push_back("gravity.N=" + label);
    L.loaded = LoadSceneWithParams(res.scene_path, res.param_files, overrides);
    L.N = L.loaded.scene.gravity.N;
    levels.push_back(std::move(L));
  }
  const DataLocation data = FindData();
  say("burrow paper: shipped files from " + DataOriginText(data));
  if (res.uncalibrated)
    say(Line("burrow: warning: no calibrated parameters (%s/%s not found): running the scene's uncalibrated "
             "defaults", data.data.c_str(), kCalibratedParams));

  // the model at each gravity
  for (size_t i = 0; i < levels.size(); ++i) {
    PaperLevel& L = levels[i];
    RunLevel(L, static_cast<int>(i), a.record_interval);
    const RunSummary& r = L.run;
    say(Line("burrow paper: N = %-3s  %s, %d cycle(s), advance %.3g cm, W_tot %.4g J (%.0f ms)", L.label.c_str(),
             RunStatusName(r.status), r.cycles_completed, 100 * r.advance_per_cycle, r.work.total(),
             1e3 * r.solver.wall_time_s));
    if (r.status != RunStatus::Ok)
      say(Line("burrow: warning: N = %s: %s%s%s", L.label.c_str(), RunStatusName(r.status), r.message.empty() ? "" : ": ",
               r.message.c_str()));
  }
  res.fit = FitRecordOf(levels.front().loaded.scene.calibration);
  res.rows = BuildRows(ds, levels, a.tolerance, res.fit);
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& L : levels) res.solver_time_s += L.run.solver.wall_time_s, res.cycles += L.run.cycles_completed;
  res.time_per_cycle_s = res.cycles > 0 ? res.solver_time_s / res.cycles : kNaN;

  // the command that repeats the run (paths as given; no version-control state needed)
  const PaperOptions defaults;
  res.command = "burrow paper --scene " + ShellWord(res.scene_path);
  for (const auto& f : a.params) res.command += " --params " + ShellWord(f);
  for (const auto& s : a.sets) res.command += " --set " + ShellWord(s);
  if (a.tolerance != defaults.tolerance) res.command += " --tolerance " + FormatValue(a.tolerance);
  if (a.record_interval != defaults.record_interval)
    res.command += " --record-interval " + FormatValue(a.record_interval);
  res.command += " --out " + ShellWord(a.out);
  if (a.no_plots) res.command += " --no-plots";
  res.self_contained = "burrow paper --scene " + ShellWord(a.out + "/scene.toml") + " --params " +
                       ShellWord(a.out + "/parameters.toml") + " --out NEW_DIR";

  // resolved inputs: the 1 g level's scene (the levels differ in gravity only)
  const LoadedScene& base = levels[2].loaded;
  LoadedScene given = base;  // the values from parameter files and --set, as a parameter file
  given.values.clear();
  for (const auto& v : base.values)
    if (v.source == ValueSource::Override && v.key.rfind("gravity.", 0) != 0) given.values.push_back(v);
  json resolved = json::object();
  for (const auto& v : base.values) resolved[v.key] = ValueJson(v.text);
  for (const auto& v : base.values)
    res.parameter_lines.push_back(v.key + " = " + v.text + (v.unit == "-" || v.unit.empty() ? "" : " [" + v.unit + "]") +
                                  "  # " + SourceName(v, param_keys, a.sets));

  res.files = {
      {"scene.toml", SceneToToml(base)},
      {"parameters.toml", "# the parameter-file and --set values of this run (burrow paper)\n" +
                              (given.values.empty() ? std::string() : SceneToToml(given))},
      {"levels.csv", LevelsCsv(levels)},
      {"fig5_6_ip.csv", IpCsv(levels)},
      {"fig7_anchor.csv", AnchorCsv(levels)},
      {"fig9_tpo.csv", TpoCsv(levels)},
      {"published_fig7.csv", PublishedFig7Csv(ds, levels)},
      {"published_fig9.csv", PublishedFig9Csv(ds, levels)},
      {"published_fig12.csv", PublishedFig12Csv(ds, levels)},
  };
  for (const char* q : {"F_S_r_target", "v_S_r_mean_SE", "v_S_r_mean_TPO", "W_tot"})
    res.files.push_back({std::string("published_") + q + ".csv", PublishedCsv(ds, q)});
  std::string timeseries = TimeseriesHeader();
  for (const auto& L : levels) timeseries += L.timeseries;
  res.files.push_back({"timeseries.csv", timeseries});
  res.figures = Figures(levels);
  for (auto& spec : res.figures) spec.enhanced = true;  // the paper's figures use W_{TO}-style subscripts

  res.summary = {{"engine", "rom"},
                 {"version", BURROW_VERSION},
                 {"scene", res.scene_path},
                 {"parameters", parameters},
                 {"overrides", a.sets},
                 {"dataset", ds.path},
                 {"data_dir", {{"path", data.root}, {"origin", DataOriginText(data)}}},
                 {"tolerance", a.tolerance},
                 {"levels", json::array()},
                 {"comparison", json::array()},
                 {"resolved", resolved},
                 {"command", res.command},
                 {"cycles", res.cycles},
                 {"wall_time_s", res.wall_time_s},
                 {"solver_time_s", res.solver_time_s},
                 {"time_per_cycle_s", std::isfinite(res.time_per_cycle_s) ? json(res.time_per_cycle_s) : json(nullptr)}};
  for (const auto& L : levels) res.summary["levels"].push_back(ToJson(L.run));
  for (const auto& r : res.rows) res.summary["comparison"].push_back(RowJson(r));
  for (const char* part : {"levels", "comparison"})
    CollectNonFinite(res.summary[part], std::string("/") + part, &res.nulls);
  if (!res.nulls.empty()) res.summary["nulls"] = res.nulls;
  for (const auto& r : res.rows) {  // comparison rows whose model value does not exist
    std::string m = r.quantity + " at N = " + r.N_text + ": " + r.note;
    if (!r.note.empty() && std::find(res.missing.begin(), res.missing.end(), m) == res.missing.end())
      res.missing.push_back(m);
  }
  res.table = TextTable(TableCells(res.rows, true));
  res.secondary_rows = TableCells(res.rows, false).size();
  return res;
}

json PaperSummary(const PaperResult& res, const std::vector<std::string>& figures_made) {
  json summary = res.summary;
  summary["figures"] = figures_made;
  return summary;
}

std::string PaperReport(const PaperResult& res, const std::vector<std::string>& figures, const std::string& why) {
  const PaperOptions& a = res.options;
  const Dataset& ds = res.dataset;
  std::ostringstream md;
  md << "# burrow paper: Wang et al. (2024) at six gravities with the reduced-order model\n\n"
     << "- model: burrow " << BURROW_VERSION << ", engine `rom`\n"
     << "- scene: `" << res.scene_path << "`\n"
     << "- parameters: "
     << (res.uncalibrated ? std::string("**defaults (uncalibrated)**: no `data/") + kCalibratedParams + "` was found"
                          : "`" + Join(res.param_files, "`, `") + "`")
     << "\n"
     << (a.sets.empty() ? "" : "- overrides: `" + Join(a.sets, "`, `") + "`\n")
     << "- published values: `" << ds.path << "` (" << ds.citation << ")\n"
     << "- shipped files from: " << DataOriginText(FindData()) << "\n"
     << "- tolerance for `within` on single published numbers: " << FormatValue(100 * a.tolerance)
     << " %; ranges, bounds and categories must hold exactly\n"
     << "- " << FitText(res) << "\n\n"
     << "## Comparison\n\n"
     << "One row per quantity and gravity, with the most specific published statement (value, then range, "
        "category, bound). `rel. error` is (model - published) / published; for a range or bound it is taken "
        "against the nearest admissible number. `model only`: the paper gives no number there.\n\n"
     << "`fit`: `fitted` rows are the calibration's own targets at gravities it fitted (in-sample residuals, "
        "not evidence of prediction); `predicted` rows were not fitted.\n\n"
     << MarkdownTable(TableCells(res.rows, true));
  auto secondary = TableCells(res.rows, false);
  if (!secondary.empty())
    md << "\n### Further published statements of the same quantities\n\n" << MarkdownTable(secondary);
  md << "\n### Levels\n\n| N | status | cycles | advance [cm] | W_tot [J] | solver time [ms] |\n"
        "|---|---|---|---|---|---|\n";
  for (const auto& L : res.levels)
    md << "| " << L.label << " | " << L.run.status << (L.run.message.empty() ? "" : " (" + L.run.message + ")") << " | "
       << L.run.cycles_completed << " | " << Fmt(100 * L.run.advance_per_cycle) << " | " << Fmt(L.run.work.total())
       << " | " << Fmt(1e3 * L.run.solver.wall_time_s, "%.1f") << " |\n";
  md << "\n## Figures\n\n";
  if (figures.empty()) {
    md << "Figures " << why << ". The data are in the CSV files of this folder (`levels.csv`, "
          "`fig5_6_ip.csv`, `fig7_anchor.csv`, `fig9_tpo.csv`, `published_*.csv`).\n";
  } else {
    for (const auto& spec : res.figures)
      if (std::find(figures.begin(), figures.end(), spec.name) != figures.end())
        md << "### " << spec.title << "\n\n![" << spec.title << "](" << spec.name << ".png)\n\n";
  }
  md << "\n## Notes\n\n"
     << "- Spreads (`spread_*`) are (max - min) / max of the Table 2-normalised model values over the six "
        "gravities (forces / N, velocities / N^0.5, energies / N); the paper does not define its measure.";
  std::vector<std::string> published_spreads;
  for (const char* q : {"F_S_r_target", "v_S_r_mean_SE", "W_tot"}) {
    int n = 0;
    double s = PublishedSpread(ds, q, *calibration::ObservableNamed(q).dimension, &n);
    if (std::isfinite(s))
      published_spreads.push_back(Fmt(s, "%.2f") + " for `" + q + "` (" + std::to_string(n) + " gravities)");
  }
  if (!published_spreads.empty())
    md << " Applied to the published numbers it gives " << Join(published_spreads, ", ") << ".";
  md << "\n- `efficiency` is advance per cycle / W_tot in cm/J; the paper plots it (Fig. 14a) but prints no number.\n";
  if (res.missing.empty() && res.nulls.empty()) {
    md << "- Every model value exists and is finite; `null` in `summary.json` marks only what the paper does not "
          "give (published value, error and `within` of model-only rows).\n";
  } else {
    for (const auto& m : res.missing) md << "- null: " << m << "\n";
    for (const auto& n : res.nulls) md << "- null in summary.json: " << n << " (not a finite number)\n";
  }
  md << "\n## Parameter set\n\nResolved inputs at N = 1 in scene-file units (the levels differ in `gravity.N` "
        "only), with where each value came from.\n\n```\n";
  for (const auto& line : res.parameter_lines) md << line << "\n";
  md << "```\n\n## Reproduction\n\n```\n" << res.command << "\n```\n\nor, from this folder alone:\n\n```\n"
     << res.self_contained << "\n```\n\n## Run time\n\n"
     << "- total wall time " << Fmt(res.wall_time_s, "%.3f") << " s (" << res.levels.size()
     << " gravities: cycles, IP curves, anchor curves, comparison; figures not included)\n"
     << "- " << res.cycles << " cycles, " << Fmt(1e3 * res.time_per_cycle_s, "%.1f") << " ms of solver time per cycle\n";
  return md.str();
}

}  // namespace burrow::study
