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
  const char* key;    // key in the stage, at the top level, or "work.W_*"
  bool text = false;  // an end criterion: compared as text
};

const std::vector<Quantity>& Quantities() {
  static const std::vector<Quantity> q = {
      {"F_S,r,peak", "N", "", "F_S_r_peak"},
      {"F_S,r,target", "N", "", "F_S_r_target"},
      {"SE end", "-", "SE", "end", true},
      {"ER_S after SE", "-", "SE", "ER_S_end"},
      {"v_S,r mean in SE", "m/s", "SE", "v_S_r_mean"},
      {"SE duration", "s", "SE", "duration"},
      {"TPO end", "-", "TPO", "end", true},
      {"tip advance in TPO", "m", "TPO", "tip_advance"},
      {"Q_T at the end of TPO", "N", "TPO", "Q_T_end"},
      {"F_Tcyl,r,target", "N", "", "F_Tcyl_r_target"},
      {"TAE end", "-", "TAE", "end", true},
      {"ER_T after TAE", "-", "TAE", "ER_T_end"},
      {"F_S,r after TAE", "N", "TAE", "F_S_r_end"},
      {"SR end", "-", "SR", "end", true},
      {"W_SE", "J", "", "work.W_SE"},
      {"W_TP", "J", "", "work.W_TP"},
      {"W_TAE", "J", "", "work.W_TAE"},
      {"W_SC", "J", "", "work.W_SC"},
      {"W_SR", "J", "", "work.W_SR"},
      {"W_TAC", "J", "", "work.W_TAC"},
      {"W_tot", "J", "", "work.W_tot"},
  };
  return q;
}

// the quantity's value in a summary: a number, a text, or null when the summary does not have it
json ValueOf(const json& summary, const Quantity& q) {
  const std::string key = q.key;
  if (*q.stage) {
    const json* s = StageOf(summary, q.stage);
    if (!s) return nullptr;
    if (key == "duration") return s->value("t_end", 0.0) - s->value("t_start", 0.0);
    return s->contains(key) ? (*s)[key] : json(nullptr);
  }
  if (key.rfind("work.", 0) == 0) {
    const std::string w = key.substr(5);
    return summary.contains("work") && summary["work"].contains(w) ? summary["work"][w] : json(nullptr);
  }
  return summary.contains(key) ? summary[key] : json(nullptr);
}

std::string Cell(const json& v) {
  if (v.is_null()) return "-";
  if (v.is_string()) return v.get<std::string>();
  return FormatNumber("%.4g", v.get<double>());
}

}  // namespace

DemComparison CompareWithDem(const std::vector<std::string>& dirs, const std::vector<std::string>& params,
                             const std::vector<std::string>& sets, int repeats) {
  if (repeats < 1) throw InputError("--repeats = " + std::to_string(repeats) + ": must be >= 1");
  DemComparison out;
  std::ostringstream csv, md;
  csv << "run,N,quantity,unit,dem,rom,rel_error,rom_time_s,dem_time_s,speedup\n";
  for (const auto& dir : dirs) {
    const std::string summary_path = dir + "/summary.json", scene_path = dir + "/scene.toml";
    if (!fs::exists(summary_path))
      throw InputError("--against-dem " + dir + ": no summary.json (a folder written by burrow dem --stage cycle)");
    if (!fs::exists(scene_path)) throw InputError("--against-dem " + dir + ": no scene.toml (the resolved scene)");
    const json dem = SummaryJsonFromText(ReadTextFile(summary_path, "DEM summary"), summary_path);
    if (dem.value("engine", "") != "dem")
      throw InputError("--against-dem " + summary_path + ": engine = " + dem.value("engine", "(none)") + ", expected dem");
    LoadedScene l = LoadSceneWithParams(scene_path, params, sets);
    std::vector<double> times;
    RunSummary r;
    for (int i = 0; i < repeats; ++i) {
      auto t0 = std::chrono::steady_clock::now();
      r = rom::RunCycles(l.scene, rom::CycleOptions{});
      times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
    const double rom_time = times[times.size() / 2];
    const json rom = ToJson(r);
    // the DEM's time for this answer: the whole burrow dem run (install, peak test, cycle; the settled
    // bed from the cache is not counted) from its summary
    const double dem_time = dem.contains("solver") ? dem["solver"].value("wall_time_s", 0.0) : 0.0;
    const double speedup = rom_time > 0.0 ? dem_time / rom_time : 0.0;
    const std::string run = fs::path(dir).filename().string();
    const double N = l.scene.gravity.N;
    md << "\n### " << run << " (N = " << FormatValue(N) << ")\n\n"
       << "DEM: " << summary_path << " (status " << dem.value("status", "?") << ", " << FormatNumber("%.0f", dem_time)
       << " s); ROM: status " << r.status << ", median " << FormatNumber("%.3g", rom_time * 1e3) << " ms of " << repeats
       << " runs; speed-up " << FormatNumber("%.3g", speedup) << "\n\n"
       << "| quantity | unit | DEM | ROM | ROM error |\n|---|---|---|---|---|\n";
    for (const auto& q : Quantities()) {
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

}  // namespace burrow::cli
