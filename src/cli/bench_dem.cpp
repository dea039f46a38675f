// burrow bench --against-dem DIR...: the ROM and the DEM side by side (issue 9). Each DIR is a
// `burrow dem --stage cycle` result (data/dem/<run>/: summary.json, scene.toml, provenance.json).
// The ROM runs the DIR's resolved scene (with --params applied, e.g. a calibrated set), --repeats
// times for its median run time; the table lists each quantity of the two summaries (the same keys,
// docs/summary.md), the ROM's relative error against the DEM, both run times and the speed-up.
#include "cli/bench_dem.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "cli/plot.h"
#include "common/cycle.h"
#include "common/error.h"
#include "common/output.h"
#include "common/scene.h"
#include "common/text.h"
#include "rom/cycle.h"

namespace burrow::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// the first stage called `name` of the first cycle, or null
const json* StageOf(const json& summary, const std::string& name) {
  if (!summary.contains("stages")) return nullptr;
  for (const auto& s : summary["stages"])
    if (s.value("name", "") == name && s.value("cycle", 1) == 1) return &s;
  return nullptr;
}

struct Quantity {
  const char* name;
  const char* unit;
  const char* stage;  // "" for a top-level or works key
  const char* key;    // key in the stage, at the top level, or "object.key" (work.W_*, ip.Q_T_end)
  bool text = false;  // an end criterion: compared as text
  // a top-level value that means something only once this stage ran (a DEM run of --stage se, or
  // one that stopped early, reports zero works and targets for the stages it did not reach)
  const char* needs = "";
};

const std::vector<Quantity>& Quantities() {
  static const std::vector<Quantity> q = {
      {"Q_T at the end of IP", "N", "", "ip.Q_T_end"},
      {"Q_S,max in IP", "N", "", "ip.Q_S_max"},
      {"F_S,r,peak", "N", "", "F_S_r_peak"},
      {"F_S,r,target", "N", "", "F_S_r_target"},
      {"SE end", "-", "SE", "end", true},
      {"ER_S after SE", "-", "SE", "ER_S_end"},
      {"v_S,r mean in SE", "m/s", "SE", "v_S_r_mean"},
      {"SE duration", "s", "SE", "duration"},
      {"TPO end", "-", "TPO", "end", true},
      {"tip advance in TPO", "m", "TPO", "tip_advance"},
      {"Q_T at the end of TPO", "N", "TPO", "Q_T_end"},
      {"F_Tcyl,r,target", "N", "", "F_Tcyl_r_target", false, "TPO"},
      {"TAE end", "-", "TAE", "end", true},
      {"ER_T after TAE", "-", "TAE", "ER_T_end"},
      {"F_S,r after TAE", "N", "TAE", "F_S_r_end"},
      {"SR end", "-", "SR", "end", true},
      {"W_SE", "J", "", "work.W_SE"},
      {"W_TP", "J", "", "work.W_TP", false, "TPO"},
      {"W_TAE", "J", "", "work.W_TAE", false, "TAE"},
      {"W_SC", "J", "", "work.W_SC", false, "SC"},
      {"W_SR", "J", "", "work.W_SR", false, "SR"},
      {"W_TAC", "J", "", "work.W_TAC", false, "TAC"},
      {"W_tot", "J", "", "work.W_tot", false, "TAC"},
  };
  return q;
}

// the quantity's value in a summary: a number, a text, or null when the summary does not have it
json ValueOf(const json& summary, const Quantity& q) {
  const std::string key = q.key;
  if (*q.needs && !StageOf(summary, q.needs)) return nullptr;
  if (*q.stage) {
    const json* s = StageOf(summary, q.stage);
    if (!s) return nullptr;
    if (key == "duration") return s->value("t_end", 0.0) - s->value("t_start", 0.0);
    return s->contains(key) ? (*s)[key] : json(nullptr);
  }
  if (auto dot = key.find('.'); dot != std::string::npos) {  // "work.W_SE", "ip.Q_T_end": one object down
    const std::string object = key.substr(0, dot), member = key.substr(dot + 1);
    return summary.contains(object) && summary[object].is_object() && summary[object].contains(member)
               ? summary[object][member]
               : json(nullptr);
  }
  return summary.contains(key) ? summary[key] : json(nullptr);
}

std::string Cell(const json& v) {
  if (v.is_null()) return "-";
  if (v.is_string()) return v.get<std::string>();
  return FormatNumber("%.4g", v.get<double>());
}

// a DEM result folder's summary.json (checked: it exists, is a DEM summary, and the folder has its
// resolved scene.toml); `option` names the command-line option in messages
json ReadDemSummary(const std::string& dir, const std::string& option) {
  // burrow dem writes the summary of the stages that ran as bed_report.json, and as summary.json
  // too when the cycle ran (--stage ip, se: bed_report.json only)
  std::string summary_path = dir + "/summary.json";
  const std::string scene_path = dir + "/scene.toml";
  if (!fs::exists(summary_path) && fs::exists(dir + "/bed_report.json")) summary_path = dir + "/bed_report.json";
  if (!fs::exists(summary_path))
    throw InputError(option + " " + dir + ": no summary.json or bed_report.json (a folder written by burrow dem)");
  if (!fs::exists(scene_path)) throw InputError(option + " " + dir + ": no scene.toml (the resolved scene)");
  const json dem = SummaryJsonFromText(ReadTextFile(summary_path, "DEM summary"), summary_path);
  if (dem.value("engine", "") != "dem")
    throw InputError(option + " " + summary_path + ": engine = " + dem.value("engine", "(none)") + ", expected dem");
  return dem;
}

// [s] the DEM's time for the answer given a settled bed: the whole run less the bed's and the
// installation's settling when the run did them (a later run takes both from the cache)
double DemProbeTime(const json& dem) {
  double t = dem.contains("solver") ? dem["solver"].value("wall_time_s", 0.0) : 0.0;
  if (dem.contains("bed") && dem["bed"].value("source", "") == "settled" && dem["bed"].contains("settle"))
    for (const auto& w : dem["bed"]["settle"].value("wall_time_s", json::array())) t -= w.get<double>();
  if (dem.contains("install") && dem["install"].value("source", "") == "settled")
    t -= dem["install"].value("wall_time_s", 0.0);
  return std::max(t, 0.0);
}

// [s] the median wall time of `repeats` ROM runs of the scene; *last: the last run's summary
double MedianRomTime(const Scene& scene, const rom::CycleOptions& options, int repeats, RunSummary* last) {
  std::vector<double> times;
  for (int i = 0; i < repeats; ++i) {
    auto t0 = std::chrono::steady_clock::now();
    *last = rom::RunCycles(scene, options);
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
  return times[times.size() / 2];
}

}  // namespace

DemComparison CompareWithDem(const std::vector<std::string>& dirs, const std::vector<std::string>& params,
                             const std::vector<std::string>& sets, int repeats) {
  if (repeats < 1) throw InputError("--repeats = " + std::to_string(repeats) + ": must be >= 1");
  DemComparison out;
  std::ostringstream csv, md;
  csv << "run,N,quantity,unit,dem,rom,rel_error,rom_time_s,dem_time_s,speedup\n";
  for (const auto& dir : dirs) {
    const std::string scene_path = dir + "/scene.toml";
    const json dem = ReadDemSummary(dir, "--against-dem");
    LoadedScene l = LoadSceneWithParams(scene_path, params, sets);
    RunSummary r;
    const double rom_time = MedianRomTime(l.scene, rom::CycleOptions{}, repeats, &r);
    const json rom = ToJson(r);
    const double dem_time = DemProbeTime(dem);
    const double speedup = rom_time > 0.0 ? dem_time / rom_time : 0.0;
    const std::string run = fs::path(dir).filename().string();
    const double N = l.scene.gravity.N;
    md << "\n### " << run << " (N = " << FormatValue(N) << ")\n\n"
       << "DEM: " << dir << " (status " << dem.value("status", "?") << ", " << FormatNumber("%.0f", dem_time)
       << " s); ROM: status " << r.status << ", median " << FormatNumber("%.3g", rom_time * 1e3) << " ms of " << repeats
       << " runs; speed-up " << FormatNumber("%.3g", speedup) << "\n\n"
       << "| quantity | unit | DEM | ROM | ROM error |\n|---|---|---|---|---|\n";
    // a probe wished in place had no initial penetration: its IP forces are not results
    const bool wished = dem.contains("install") && dem["install"].value("method", "") == "wished_in_place";
    for (const auto& q : Quantities()) {
      if (wished && std::string(q.key).rfind("ip.", 0) == 0) continue;
      const json d = ValueOf(dem, q), m = ValueOf(rom, q);
      json err = nullptr;
      if (!q.text && d.is_number() && m.is_number() && std::abs(d.get<double>()) > 0.0)
        err = (m.get<double>() - d.get<double>()) / std::abs(d.get<double>());
      std::string e = err.is_null() ? (q.text && !d.is_null() ? (d == m ? "same" : "differs") : "-")
                                    : FormatNumber("%+.1f %%", 100.0 * err.get<double>());
      md << "| " << q.name << " | " << q.unit << " | " << Cell(d) << " | " << Cell(m) << " | " << e << " |\n";
      csv << run << ',' << FormatValue(N) << ",\"" << q.name << "\"," << q.unit << ',' << Cell(d) << ',' << Cell(m)
          << ',' << (err.is_null() ? "" : FormatValue(err.get<double>())) << ',' << FormatValue(rom_time) << ','
          << FormatValue(dem_time) << ',' << FormatValue(speedup) << '\n';
    }
  }
  out.csv = csv.str();
  out.markdown = md.str();
  return out;
}

const std::vector<std::string>& WorkPrecisionQuantities() {
  // what every run that reached TAE has: a cycle of the compact scene can stop in TAE (C6) or SR
  // (anchor_slip) for a packing, so W_tot and the later stages are not in the set
  // (Q_T after TPO is F_Tcyl,r,target times mu for a probe wished in place: not listed twice)
  static const std::vector<std::string> q = {"F_S,r,target", "ER_S after SE", "v_S,r mean in SE", "F_Tcyl,r,target",
                                             "W_SE"};
  return q;
}

namespace {

const Quantity& QuantityNamed(const std::string& name) {
  for (const auto& q : Quantities())
    if (name == q.name) return q;
  throw std::logic_error("no comparison quantity " + name);
}

// the point's errors against the reference summary
void SetErrors(EnginePoint& p, const json& summary, const json& ref) {
  p.errors.clear();
  p.error_forces = p.error_works = p.error_max = 0.0;
  for (const auto& name : WorkPrecisionQuantities()) {
    const json v = ValueOf(summary, QuantityNamed(name)), r = ValueOf(ref, QuantityNamed(name));
    double e = NAN;
    if (v.is_number() && r.is_number() && std::abs(r.get<double>()) > 0.0)
      e = std::abs(v.get<double>() - r.get<double>()) / std::abs(r.get<double>());
    p.errors.push_back(e);
    if (std::isnan(e)) continue;
    if (name.rfind("F_", 0) == 0) p.error_forces = std::max(p.error_forces, e);
    if (name.rfind("W_", 0) == 0) p.error_works = std::max(p.error_works, e);
    p.error_max = std::max(p.error_max, e);
  }
}

std::string Percent(double e) { return std::isnan(e) ? "-" : FormatNumber("%.1f %%", 100.0 * e); }

// the stages' end criteria in order, e.g. "C1 C4 C6 C7 anchor_slip"
std::string Ends(const json& summary) {
  std::string e;
  if (summary.contains("stages"))
    for (const auto& s : summary["stages"])
      if (s.value("cycle", 1) == 1) e += (e.empty() ? "" : " ") + s.value("end", std::string("?"));
  return e;
}

// a run whose numbers stand for its settings: it has every quantity of the set and did not stop on
// a numerical failure (a physical end such as anchor_slip, or a bed just off its porosity target,
// still counts)
bool Usable(const EnginePoint& p) {
  for (double e : p.errors)
    if (std::isnan(e)) return false;
  for (const char* bad : {"dem_failure", "solver_failure", "timeout", "interrupted", "invalid_input"})
    if (p.status == bad) return false;
  return true;
}

// one point of the study: a run's summary against the reference's
EnginePoint MakePoint(std::string label, const char* engine, double time_s, const json& summary, const json& ref) {
  EnginePoint p;
  p.label = std::move(label), p.engine = engine, p.time_s = time_s;
  p.status = summary.value("status", "?"), p.ends = Ends(summary);
  SetErrors(p, summary, ref);
  p.usable = Usable(p);
  return p;
}

// the front: usable points that no other usable point beats, i.e. is faster at an error at most
// 1 % (relative) larger, or as fast and more accurate (errors within 1 % count as the same: the
// ROM's tolerances move its error against the DEM by less than that)
void MarkParetoFront(std::vector<EnginePoint>& points) {
  constexpr double kSameError = 0.01;
  for (auto& p : points) {
    if (!p.usable) continue;
    p.pareto = true;
    for (const auto& q : points) {
      if (&q == &p || !q.usable) continue;
      const bool faster_as_good = q.time_s < p.time_s && q.error_max <= p.error_max * (1.0 + kSameError);
      const bool as_fast_better = q.time_s <= p.time_s && q.error_max < p.error_max * (1.0 - kSameError);
      if (faster_as_good || as_fast_better) p.pareto = false;
    }
  }
}

}  // namespace

WorkPrecision WorkPrecisionAcrossEngines(const std::string& reference, const std::vector<std::string>& dem_dirs,
                                         const std::vector<std::string>& variants, int repeats) {
  if (repeats < 1) throw InputError("--repeats = " + std::to_string(repeats) + ": must be >= 1");
  const json ref = ReadDemSummary(reference, "--reference");
  if (!StageOf(ref, "TPO") || !ref.contains("F_Tcyl_r_target"))
    throw InputError("--reference " + reference + ": the reference run must have reached TAE (status " +
                     ref.value("status", "?") + ", stages " + Ends(ref) + ")");
  WorkPrecision wp;
  for (const auto& dir : dem_dirs) {
    const json dem = ReadDemSummary(dir, "--against-dem");
    wp.points.push_back(MakePoint(fs::path(dir).filename().string(), "dem", DemProbeTime(dem), dem, ref));
  }
  // the ROM on the reference's scene: its defaults and each variant, at three tolerances
  std::vector<std::string> sets = {""};
  sets.insert(sets.end(), variants.begin(), variants.end());
  for (const auto& v : sets) {
    LoadedScene l = LoadSceneWithParams(reference + "/scene.toml", v.empty() ? std::vector<std::string>{}
                                                                             : std::vector<std::string>{v}, {});
    for (double rtol : {1e-3, 1e-5, 1e-7}) {
      rom::CycleOptions o;
      o.rtol = rtol;
      RunSummary r;
      const double t = MedianRomTime(l.scene, o, repeats, &r);
      const std::string label = "ROM " + (v.empty() ? std::string("defaults") : fs::path(v).stem().string()) +
                                " rtol " + FormatNumber("%.0e", rtol);
      wp.points.push_back(MakePoint(label, "rom", t, ToJson(r), ref));
    }
  }
  MarkParetoFront(wp.points);
  std::ostringstream csv, front, md;
  csv << "label,engine,status,ends,time_s";
  for (const auto& name : WorkPrecisionQuantities()) csv << ",\"err " << name << "\"";
  csv << ",err_forces,err_works,err_max,usable,pareto\n";
  md << "Errors: |value - reference| / |reference| against the DEM run " << reference
     << "; time: DEM the probe's stages (bed and installation from the cache), ROM the median of " << repeats
     << " runs. Usable: every quantity there and no numerical failure; the front is drawn from usable runs."
     << "\n\n| run | engine | status | stage ends | time [s] |";
  for (const auto& name : WorkPrecisionQuantities()) md << " " << name << " |";
  md << " largest | usable | Pareto |\n|---|---|---|---|---|";
  for (size_t i = 0; i < WorkPrecisionQuantities().size(); ++i) md << "---|";
  md << "---|---|---|\n";
  for (const auto& p : wp.points) {
    csv << '"' << p.label << "\"," << p.engine << ',' << p.status << ",\"" << p.ends << "\"," << FormatValue(p.time_s);
    md << "| " << p.label << " | " << p.engine << " | " << p.status << " | " << p.ends << " | "
       << FormatNumber("%.3g", p.time_s) << " |";
    for (double e : p.errors) {
      csv << ',' << (std::isnan(e) ? "" : FormatValue(e));
      md << ' ' << Percent(e) << " |";
    }
    csv << ',' << FormatValue(p.error_forces) << ',' << FormatValue(p.error_works) << ',' << FormatValue(p.error_max)
        << ',' << (p.usable ? 1 : 0) << ',' << (p.pareto ? 1 : 0) << '\n';
    md << ' ' << Percent(p.error_max) << " | " << (p.usable ? "yes" : "no") << " | " << (p.pareto ? "yes" : "") << " |\n";
  }
  std::vector<const EnginePoint*> on_front;
  for (const auto& p : wp.points)
    if (p.pareto) on_front.push_back(&p);
  std::sort(on_front.begin(), on_front.end(), [](auto* a, auto* b) { return a->time_s < b->time_s; });
  front << "label,time_s,err_max\n";
  for (const auto* p : on_front) front << '"' << p->label << "\"," << FormatValue(p->time_s) << ',' << FormatValue(p->error_max) << '\n';
  wp.csv = csv.str(), wp.pareto_csv = front.str(), wp.markdown = md.str();
  return wp;
}

void WriteWorkPrecision(const std::string& dir, const WorkPrecision& wp, const std::string& reference) {
  EnsureDirectory(dir);
  WriteFileAtomic(dir + "/engines_work_precision.csv", wp.csv);
  WriteFileAtomic(dir + "/engines_pareto.csv", wp.pareto_csv);
  WriteFileAtomic(dir + "/engines_work_precision.md", "# Work-precision across engines\n\n" + wp.markdown);
  // columns: 1 label, 2 engine, 3 status, 4 ends, 5 time_s, 6.. the quantities' errors, then
  // err_forces, err_works, err_max, usable, pareto
  const int c_max = 6 + int(WorkPrecisionQuantities().size()) + 2, c_usable = c_max + 1;
  const std::string y = "($" + std::to_string(c_usable) + " == 1 && $" + std::to_string(c_max) + " > 0 ? $" +
                        std::to_string(c_max) + " : 1/0)";
  auto only = [&](const char* engine) { return "5:(strcol(2) eq \"" + std::string(engine) + "\" ? " + y + " : 1/0)"; };
  std::string why;
  if (!Plot(dir, {"engines_work_precision", "Run time against error, DEM and ROM (reference: " + reference + ")",
                  "run time [s]", "largest relative error of the quantity set",
                  {{"DEM", "engines_work_precision.csv", only("dem"), "points pt 7 ps 1.5"},
                   {"ROM", "engines_work_precision.csv", only("rom"), "points pt 5 ps 1.5"},
                   {"Pareto front", "engines_pareto.csv", "2:3", "linespoints pt 6 ps 2.5 dt 2"},
                   {"", "engines_work_precision.csv", only("dem") + ":1", "labels offset char 1,0.6 left font ',9'"}},
                  true, true, "set key right top"},
            &why))
    std::fprintf(stderr, "burrow: warning: figure skipped: %s\n", why.c_str());
}

}  // namespace burrow::cli
