// burrow paper: the seed study's gravity table (Wang et al. 2024, Secs. 4-6).
//
// Runs the reduced-order model with the shipped calibrated parameters at the study's six gravities
// N = 1/6, 1/3, 1, 5, 10, 15 and sets every result against the published dataset
// (data/wang2024.json). Outputs, all built in memory before the first file is written:
//   stdout        the comparison table, one row per (quantity, gravity), then the run time
//   DIR/summary.json   {"levels": [summary per gravity], "comparison": [...], "parameters": ..., ...}
//   DIR/report.md      the table, the figures, version, parameter set, reproduction command, run time
//   DIR/*.csv, *.png, *.svg, *.gp   the figures of the paper (Figs. 5-7, 9, 12, 14, Table 2 scaling)
//   DIR/scene.toml, DIR/parameters.toml   the resolved inputs, so the run repeats without this tree
// docs/paper.md describes the table and the files.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>

#include "calibration/quantities.h"
#include "cli/commands.h"
#include "cli/plot.h"
#include "common/cycle.h"
#include "common/dataset.h"
#include "common/error.h"
#include "common/output.h"
#include "common/scaling.h"
#include "common/scene.h"
#include "common/text.h"
#include "rom/anchor.h"
#include "rom/cycle.h"
#include "rom/penetration.h"
#include "rom/probe_geometry.h"

namespace burrow::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The study's six gravities, as written on the command line (fractions are exact there).
const std::vector<std::string>& LevelLabels() {
  static const std::vector<std::string> labels = {"1/6", "1/3", "1", "5", "10", "15"};
  return labels;
}

constexpr const char* kDefaultScene = "scenes/paper.toml";
constexpr const char* kCalibratedParams = "calibrated/wang2024.toml";  // under the data folder
constexpr int kIpPoints = 68;       // IP curve: 68 depths, 5 mm apart for the 0.34 m of the study
constexpr int kAnchorPoints = 100;  // Fig. 7: F(ER) at 101 expansion ratios
constexpr double kTimeseriesInterval = 2e-3;  // [s] spacing of timeseries.csv (Fig. 9 keeps every sample)
constexpr double kLimitTolerance = 1e-6;  // [-] relative: ranges and bounds, ~ the cycle's CVODES rtol

std::string Fmt(double v, const char* format = "%.4g") {
  if (!std::isfinite(v)) return std::isnan(v) ? "n/a" : (v > 0 ? "inf" : "-inf");
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

/// A CSV field: the round-trip number, or empty (gnuplot's and most readers' missing value).
std::string Csv(double v) { return std::isfinite(v) ? FormatValue(v) : ""; }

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

// ---------------------------------------------------------------------------------------------
// one gravity level: inputs and everything computed there

struct Level {
  std::string label;  ///< "1/6", ...
  double N = 1.0;
  LoadedScene loaded;
  RunSummary run;
  std::vector<rom::PenetrationForces> ip;  ///< Figs. 5, 6
  std::vector<double> anchor_ER, anchor_F; ///< Fig. 7: quasi-static shaft force F(ER) after IP
  std::vector<rom::CycleSample> tpo;       ///< Fig. 9: TPO samples of cycle 1
  std::string timeseries;                  ///< CSV rows (no header)

  const StageRecord* StageOf(Stage s) const {
    for (const auto& r : run.stages)
      if (r.cycle == 1 && r.stage == s) return &r;
    return nullptr;
  }
};

// ---------------------------------------------------------------------------------------------
// the quantities of the table: how the model gives each one

struct Quantity {
  std::string key;   ///< dataset quantity (or a model-only name)
  std::string unit;  ///< SI unit of the table ("" for a category)
  std::string what;  ///< one line for the report
  bool category = false;
};

const std::vector<Quantity>& Quantities() {
  static const std::vector<Quantity> q = {
      {"Q_T_ip_end", "N", "tip resistance Q_T at the end of initial penetration (Fig. 5)"},
      {"Q_S_ip_end", "N", "shaft resistance Q_S at the end of initial penetration (Fig. 6)"},
      {"F_S_r_peak", "N", "steady shaft force of the constant-velocity expansion F_S,r,peak (Fig. 7)"},
      {"F_S_r_target", "N", "target shaft force F_S,r,target = 0.8 F_S,r,peak (Sec. 4.2, Fig. 7)"},
      {"se_end", "", "criterion that ended SE (Sec. 4.2)", true},
      {"ER_S_after_SE", "-", "shaft expansion ratio at the end of SE (Sec. 4.2, Fig. 7)"},
      {"v_S_r_mean_SE", "m/s", "mean shaft radial velocity in SE (Sec. 4.2, Fig. 8b)"},
      {"tpo_end", "", "criterion that ended TPO (Sec. 4.3)", true},
      {"tpo_advance", "m", "tip advance in TPO (Sec. 4.3, Fig. 9)"},
      {"tpo_duration", "s", "duration of TPO (Sec. 4.3)"},
      {"ER_S_after_TPO", "-", "shaft expansion ratio at the end of TPO (Sec. 4.3, Fig. 9)"},
      {"v_S_r_mean_TPO", "m/s", "mean shaft radial velocity in TPO (Sec. 4.3, Fig. 10b)"},
      {"F_Tcyl_r_target", "N", "tip anchor target force F_Tcyl,r,target (Sec. 3, Step III)"},
      {"tae_end", "", "criterion that ended TAE (Sec. 3, Step III)", true},
      {"ER_T_increase_TAE", "-", "increase of the tip expansion ratio ER_T in TAE (Sec. 3)"},
      {"ER_T_after_TAE", "-", "tip expansion ratio ER_T at the end of TAE (Sec. 4.4, Fig. 11a)"},
      {"ER_T_increase_SC", "-", "further increase of ER_T during SC (Sec. 3, Step IV)"},
      {"advance_per_cycle", "m", "net advance in one cycle (Sec. 3, Step VI)"},
      {"W_tot", "J", "total work of one cycle, eq. (1) (Sec. 5, Fig. 14a)"},
      {"W_TO_share", "-", "tip oscillation work W_TO / W_tot (Sec. 5, Fig. 12)"},
      {"W_SE_share", "-", "shaft expansion work W_SE / W_tot (Sec. 5, Fig. 12)"},
      {"W_TO_plus_W_SE_share", "-", "(W_TO + W_SE) / W_tot (Sec. 5, Fig. 12)"},
      {"efficiency", "cm/J", "penetration efficiency: advance per cycle / W_tot (Sec. 5, Fig. 14a)"},
  };
  return q;
}

/// The model's number for `key` at one level; nullopt with the reason in *why when it does not exist.
std::optional<double> ModelNumber(const Level& L, const std::string& key, std::string* why) {
  const RunSummary& r = L.run;
  auto completed = [&]() {
    if (r.cycles_completed >= 1) return true;
    *why = "no cycle completed (status " + std::string(RunStatusName(r.status)) + (r.message.empty() ? "" : ": " + r.message) + ")";
    return false;
  };
  double W = r.work.total();
  auto share = [&](double x) -> std::optional<double> {
    if (!completed()) return std::nullopt;
    if (!(W > 0)) {
      *why = "W_tot = " + FormatValue(W) + " J is not positive";
      return std::nullopt;
    }
    return x / W;
  };
  std::optional<double> v;
  if (key == "Q_T_ip_end") v = r.ip.Q_T_end;
  else if (key == "Q_S_ip_end") v = r.ip.Q_S_max;
  else if (key == "F_S_r_peak") v = r.F_S_r_peak;
  else if (key == "F_Tcyl_r_target") v = r.F_Tcyl_r_target;
  else if (key == "efficiency") {
    if (auto s = share(r.advance_per_cycle)) v = 100.0 * *s;  // [cm/J]
  } else {
    // the dataset's quantities: the one mapping the calibration uses too
    const auto& known = calibration::KnownQuantities();
    BURROW_ASSERT(std::find(known.begin(), known.end(), key) != known.end(), "no model value for quantity " + key);
    v = calibration::ModelValue(r, key);
    if (!v && completed()) {
      if (r.work.total() > 0) *why = key + ": the run did not reach the stage that gives it (status " + RunStatusName(r.status) + ")";
      else *why = "W_tot = " + FormatValue(W) + " J is not positive";
    }
  }
  if (v && !std::isfinite(*v)) {
    *why = key + " = " + FormatValue(*v) + " is not finite";
    return std::nullopt;
  }
  return v;
}

/// The model's category for `key` ("se_end", "tpo_end", "tae_end").
std::optional<std::string> ModelCategory(const Level& L, const std::string& key, std::string* why) {
  auto c = calibration::ModelCategory(L.run, key);
  if (!c) *why = key + ": stage not reached (status " + RunStatusName(L.run.status) + ")";
  return c;
}

// ---------------------------------------------------------------------------------------------
// comparison rows

struct Row {
  std::string quantity, unit, id, kind = "none", source, note;
  json N;                  ///< the run's gravity, or the record's N list for an across-gravity statement
  std::string N_text;      ///< "1/6", ..., "all"
  json published;          ///< null, number, [lo, hi], {"max": x} / {"min": x}, "C2"
  std::string published_text;
  std::optional<double> model;
  std::optional<std::string> model_category;
  double reference = kNaN;     ///< the number the error is taken against (Comparison::published)
  double rel_error = kNaN;     ///< |model - reference| / |reference|; 0/1 for categories
  double signed_error = kNaN;  ///< (model - reference) / |reference|
  std::optional<bool> within;
  bool primary = true;         ///< shown in the table (the most specific statement of its quantity and N)
  bool is_category = false;    ///< the model result is a label (a stage-ending criterion), not a number
};

json PublishedJson(const Observation& o) {
  switch (o.kind) {
    case Observation::Kind::Value: return o.value;
    case Observation::Kind::Range: return json::array({o.lo, o.hi});
    case Observation::Kind::Bound: return std::isfinite(o.hi) ? json{{"max", o.hi}} : json{{"min", o.lo}};
    case Observation::Kind::Category: return o.category;
  }
  return nullptr;
}

std::string PublishedShort(const Observation& o) {
  switch (o.kind) {
    case Observation::Kind::Value: return FormatValue(o.value);
    case Observation::Kind::Range: return FormatValue(o.lo) + "-" + FormatValue(o.hi);
    case Observation::Kind::Bound: return std::isfinite(o.hi) ? "<= " + FormatValue(o.hi) : ">= " + FormatValue(o.lo);
    case Observation::Kind::Category: return o.category;
  }
  return "";
}

int KindRank(Observation::Kind k) {  // most specific first
  switch (k) {
    case Observation::Kind::Value: return 0;
    case Observation::Kind::Range: return 1;
    case Observation::Kind::Category: return 2;
    case Observation::Kind::Bound: return 3;
  }
  return 4;
}

/// The records of `quantity` at N, most specific first.
std::vector<const Observation*> FindSorted(const Dataset& ds, const std::string& quantity, double N) {
  std::vector<const Observation*> obs = Find(ds, quantity, N);
  std::stable_sort(obs.begin(), obs.end(),
                   [](const Observation* a, const Observation* b) { return KindRank(a->kind) < KindRank(b->kind); });
  return obs;
}

/// Fills a row from a numeric observation and the model's number.
void CompareNumber(Row& row, const Observation& o, double model, double N, double tolerance) {
  // the tolerance is for single published numbers; a range or bound holds or not, up to the
  // event-location accuracy of the cycle (a stage ended by C2 or C6 stops a hair past its limit)
  double tol = o.kind == Observation::Kind::Value ? tolerance : kLimitTolerance;
  Comparison c = std::isfinite(N) ? Compare(o, model, N, tol) : Compare(o, model);
  if (!std::isfinite(N)) c.within = c.rel_error <= tol;
  row.reference = c.published;
  row.rel_error = c.rel_error;
  row.signed_error = c.published != 0.0 ? (model - c.published) / std::fabs(c.published) : kNaN;
  row.within = c.within;
}

Row RowFor(const Quantity& q, const Level& L, const Observation* o, double tolerance) {
  Row row;
  row.quantity = q.key;
  row.unit = o ? o->unit : q.unit;
  row.N = L.N;
  row.N_text = L.label;
  if (o) {
    row.id = o->id, row.kind = KindName(o->kind), row.source = o->source;
    row.published = PublishedJson(*o);
    row.published_text = PublishedShort(*o);
  } else {
    row.source = "model only: the paper gives no number for this quantity at this gravity";
    row.published = nullptr;
  }
  std::string why;
  row.is_category = q.category;
  if (q.category) {
    row.model_category = ModelCategory(L, q.key, &why);
    if (row.model_category && o) {
      Comparison c = Compare(*o, *row.model_category, L.N);
      row.rel_error = c.rel_error, row.within = c.within;
    }
  } else {
    row.model = ModelNumber(L, q.key, &why);
    if (row.model && o) CompareNumber(row, *o, *row.model, L.N, tolerance);
  }
  if (!row.model && !row.model_category) row.note = "model value does not exist: " + why;
  return row;
}

/// Spread of the Table 2-normalised values across the gravities: (max - min) / max.
/// Why this measure: the paper does not define one; (max - min) / max applied to its own W_tot / N
/// at 1/6 g and 15 g gives 0.32, next to the 33 % it reports (the spread relative to the minimum
/// would give 0.47).
double Spread(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return *hi > 0 ? (*hi - *lo) / *hi : kNaN;
}

/// Model values of `key` at all levels scaled to 1 g with dimension d; empty when one is missing.
std::vector<double> ScaledAcross(const std::vector<Level>& levels, const std::string& key, Dimension d,
                                 std::string* why) {
  std::vector<double> out;
  for (const auto& L : levels) {
    auto v = ModelNumber(L, key, why);
    if (!v) return {};
    out.push_back(ScaleQuantity(*v, d, L.N, 1.0));
  }
  return out;
}

/// The published spread of the same normalised quantity, where the dataset has all six numbers.
double PublishedSpread(const Dataset& ds, const std::string& quantity, Dimension d, int* count) {
  std::vector<double> v;
  for (const auto* o : FindAll(ds, quantity))
    if (o->kind == Observation::Kind::Value && o->N.size() == 1) v.push_back(ScaleQuantity(o->value, d, o->N[0], 1.0));
  *count = static_cast<int>(v.size());
  return v.size() >= 2 ? Spread(v) : kNaN;
}

std::vector<Row> SpreadRows(const Dataset& ds, const std::vector<Level>& levels, double tolerance) {
  struct Def {
    std::string quantity;
    std::vector<std::pair<std::string, Dimension>> parts;  // the spread is the largest of these
  };
  std::vector<Def> defs = {
      {"spread_ip_forces", {{"Q_T_ip_end", Dimension::Force}, {"Q_S_ip_end", Dimension::Force}}},
      {"spread_forces", {{"F_S_r_target", Dimension::Force}}},
      {"spread_velocities", {{"v_S_r_mean_SE", Dimension::Velocity}}},
      {"spread_energy", {{"W_tot", Dimension::Energy}}},
  };
  std::vector<Row> rows;
  for (const auto& d : defs) {
    for (const auto* o : FindAll(ds, d.quantity)) {
      Row row;
      row.quantity = d.quantity, row.unit = o->unit, row.id = o->id, row.kind = KindName(o->kind);
      row.source = o->source;
      row.N = o->N;
      row.N_text = o->N.size() == levels.size() ? "all" : "group";
      row.published = PublishedJson(*o);
      row.published_text = PublishedShort(*o);
      std::string why;
      double spread = -1.0;
      for (const auto& [key, dim] : d.parts) {
        auto v = ScaledAcross(levels, key, dim, &why);
        if (v.empty()) {
          spread = kNaN;
          break;
        }
        spread = std::max(spread, Spread(v));
      }
      if (std::isfinite(spread)) {
        row.model = spread;
        CompareNumber(row, *o, spread, kNaN, tolerance);
      } else {
        row.note = "model value does not exist: " + (why.empty() ? std::string("spread undefined") : why);
      }
      rows.push_back(row);
    }
  }
  return rows;
}

std::vector<Row> BuildRows(const Dataset& ds, const std::vector<Level>& levels, double tolerance) {
  std::vector<Row> rows;
  for (const auto& q : Quantities()) {
    for (const auto& L : levels) {
      std::vector<const Observation*> obs = FindSorted(ds, q.key, L.N);
      if (obs.empty()) {
        rows.push_back(RowFor(q, L, nullptr, tolerance));
        continue;
      }
      for (size_t i = 0; i < obs.size(); ++i) {
        Row row = RowFor(q, L, obs[i], tolerance);
        row.primary = i == 0;
        rows.push_back(row);
      }
    }
  }
  auto spreads = SpreadRows(ds, levels, tolerance);
  rows.insert(rows.end(), spreads.begin(), spreads.end());
  return rows;
}

std::string ModelText(const Row& r) {
  if (r.model_category) return *r.model_category;
  if (r.model) return Fmt(*r.model);
  return "n/a";
}

std::string ErrorText(const Row& r) {
  if (r.kind == "none") return (r.model || r.model_category) ? "model only" : "n/a";
  if (!r.model && !r.model_category) return "n/a";
  if (r.kind == "category") return r.within.value_or(false) ? "match" : "MISMATCH";
  double pct = 100.0 * r.signed_error;
  if (r.kind == "value") return std::isfinite(pct) ? Fmt(pct, "%+.1f%%") : Fmt(r.rel_error);
  bool in = r.within.value_or(false);
  if (in) return r.kind == "range" ? "in range" : "within bound";
  return Fmt(pct, "%+.1f%%") + (r.kind == "range" ? " outside" : " beyond");
}

std::string WithinText(const Row& r) {
  if (!r.within) return "";
  return *r.within ? "yes" : "NO";
}

json RowJson(const Row& r) {
  auto num = [](double v) -> json { return std::isfinite(v) ? json(v) : json(nullptr); };
  json j = {{"quantity", r.quantity},
            {"id", r.id.empty() ? json(nullptr) : json(r.id)},
            {"N", r.N},
            {"unit", r.unit},
            {"kind", r.kind},
            {"category", r.is_category},
            {"published", r.published},
            {"published_text", r.published_text.empty() ? json(nullptr) : json(r.published_text)},
            {"model", r.model_category ? json(*r.model_category) : r.model ? num(*r.model) : json(nullptr)},
            {"reference", num(r.reference)},
            {"rel_error", num(r.rel_error)},
            {"signed_error", num(r.signed_error)},
            {"within", r.within ? json(*r.within) : json(nullptr)},
            {"primary", r.primary},
            {"source", r.source}};
  if (!r.note.empty()) j["note"] = r.note;
  return j;
}

// ---------------------------------------------------------------------------------------------
// the table, as text and as Markdown

struct TableCell {
  std::string quantity, unit, N, published, model, error, within;
};

std::vector<TableCell> TableCells(const std::vector<Row>& rows, bool primary) {
  std::vector<TableCell> cells;
  for (const auto& r : rows)
    if (r.primary == primary)
      cells.push_back({r.quantity, r.unit, r.N_text, r.published_text.empty() ? "-" : r.published_text, ModelText(r),
                       ErrorText(r), WithinText(r)});
  return cells;
}

std::string TextTable(const std::vector<TableCell>& cells) {
  std::ostringstream t;
  char line[512];
  std::snprintf(line, sizeof line, "%-21s %-5s %-4s %-14s %-11s %-16s %s\n", "quantity", "unit", "N", "published",
                "model", "rel. error", "within");
  t << line;
  std::string last;
  for (const auto& c : cells) {
    if (!last.empty() && c.quantity != last) t << '\n';
    last = c.quantity;
    std::snprintf(line, sizeof line, "%-21s %-5s %-4s %-14s %-11s %-16s %s\n", c.quantity.c_str(),
                  c.unit.empty() ? "" : c.unit.c_str(), c.N.c_str(), c.published.c_str(), c.model.c_str(),
                  c.error.c_str(), c.within.c_str());
    t << line;
  }
  return t.str();
}

std::string MarkdownTable(const std::vector<TableCell>& cells) {
  std::ostringstream t;
  t << "| quantity | unit | N | published | model | rel. error | within |\n|---|---|---|---|---|---|---|\n";
  for (const auto& c : cells)
    t << "| `" << c.quantity << "` | " << c.unit << " | " << c.N << " | " << c.published << " | " << c.model << " | "
      << c.error << " | " << c.within << " |\n";
  return t.str();
}

// ---------------------------------------------------------------------------------------------
// CSVs for the figures

std::string TimeseriesHeader() {
  return "level,N,t_s,cycle,stage,ER_S,ER_T,v_S_m_s,v_T_m_s,z_tip_m,z_shaft_m,x_TO_m,F_S_r_N,F_Tcyl_r_N,Q_T_N,Q_S_N,"
         "F_x_N,W_tot_J\n";
}

std::string SampleRow(int level, double N, const rom::CycleSample& x) {
  std::ostringstream s;
  s << level << ',' << FormatValue(N) << ',' << FormatValue(x.t) << ',' << x.cycle << ',' << StageName(x.stage) << ','
    << FormatValue(x.ER_S) << ',' << FormatValue(x.ER_T) << ',' << FormatValue(x.v_S) << ',' << FormatValue(x.v_T)
    << ',' << FormatValue(x.z_tip) << ',' << FormatValue(x.z_shaft) << ',' << FormatValue(x.x_TO) << ','
    << FormatValue(x.F_S_r) << ',' << FormatValue(x.F_Tcyl_r) << ',' << FormatValue(x.Q_T) << ','
    << FormatValue(x.Q_S) << ',' << FormatValue(x.F_x) << ',' << FormatValue(x.W_tot) << '\n';
  return s.str();
}

/// One row per gravity: every number the figures of the levels use, raw and Table 2-normalised.
std::string LevelsCsv(const std::vector<Level>& levels) {
  std::ostringstream csv;
  csv << "level,N,N_label,status,cycles_completed,Q_T_ip_end_N,Q_S_ip_end_N,F_S_r_peak_N,F_S_r_target_N,"
         "F_Tcyl_r_target_N,se_end,ER_S_after_SE,v_S_r_mean_SE_m_s,tpo_end,tpo_advance_m,tpo_duration_s,"
         "ER_S_after_TPO,v_S_r_mean_TPO_m_s,tae_end,ER_T_after_TAE,advance_per_cycle_m,W_SE_J,W_TP_J,W_TO_J,"
         "W_TAE_J,W_SC_J,W_SR_J,W_TAC_J,W_tot_J,W_other_J,share_TO,share_SE,share_other,efficiency_cm_per_J,"
         "Q_T_ip_end_over_N,Q_S_ip_end_over_N,F_S_r_target_over_N,v_S_r_mean_SE_over_sqrtN,"
         "v_S_r_mean_TPO_over_sqrtN,W_tot_over_N,efficiency_times_N,wall_time_s\n";
  for (size_t i = 0; i < levels.size(); ++i) {
    const Level& L = levels[i];
    std::string why;
    auto num = [&](const std::string& key) { return ModelNumber(L, key, &why).value_or(kNaN); };
    auto cat = [&](const std::string& key) { return ModelCategory(L, key, &why).value_or(""); };
    auto scaled = [&](const std::string& key, Dimension d) { return ScaleQuantity(num(key), d, L.N, 1.0); };
    const Works& w = L.run.work;
    double W = num("W_tot"), other = W - w.W_TO - w.W_SE;  // NaN unless the cycle completed
    double share_other = W > 0 ? other / W : kNaN;
    csv << i << ',' << FormatValue(L.N) << ',' << L.label << ',' << L.run.status << ',' << L.run.cycles_completed
        << ',' << Csv(num("Q_T_ip_end")) << ',' << Csv(num("Q_S_ip_end")) << ',' << Csv(num("F_S_r_peak")) << ','
        << Csv(num("F_S_r_target")) << ',' << Csv(num("F_Tcyl_r_target")) << ',' << cat("se_end") << ','
        << Csv(num("ER_S_after_SE")) << ',' << Csv(num("v_S_r_mean_SE")) << ',' << cat("tpo_end") << ','
        << Csv(num("tpo_advance")) << ',' << Csv(num("tpo_duration")) << ',' << Csv(num("ER_S_after_TPO")) << ','
        << Csv(num("v_S_r_mean_TPO")) << ',' << cat("tae_end") << ',' << Csv(num("ER_T_after_TAE")) << ','
        << Csv(num("advance_per_cycle")) << ',' << Csv(w.W_SE) << ',' << Csv(w.W_TP) << ',' << Csv(w.W_TO) << ','
        << Csv(w.W_TAE) << ',' << Csv(w.W_SC) << ',' << Csv(w.W_SR) << ',' << Csv(w.W_TAC) << ',' << Csv(W) << ','
        << Csv(other) << ',' << Csv(num("W_TO_share")) << ',' << Csv(num("W_SE_share")) << ',' << Csv(share_other)
        << ',' << Csv(num("efficiency")) << ',' << Csv(scaled("Q_T_ip_end", Dimension::Force)) << ','
        << Csv(scaled("Q_S_ip_end", Dimension::Force)) << ',' << Csv(scaled("F_S_r_target", Dimension::Force)) << ','
        << Csv(scaled("v_S_r_mean_SE", Dimension::Velocity)) << ','
        << Csv(scaled("v_S_r_mean_TPO", Dimension::Velocity)) << ',' << Csv(scaled("W_tot", Dimension::Energy))
        << ',' << Csv(scaled("efficiency", Dimension::Efficiency)) << ',' << Csv(L.run.solver.wall_time_s) << '\n';
  }
  return csv.str();
}

/// Figs. 5 and 6: Q_T and Q_S against depth at every gravity, raw and divided by N (wide format).
std::string IpCsv(const std::vector<Level>& levels) {
  std::ostringstream csv;
  csv << "z_m";
  for (const char* what : {"Q_T", "Q_S", "Q_T_over_N", "Q_S_over_N"})
    for (const auto& L : levels) csv << ',' << what << '_' << L.label;
  csv << '\n';
  for (size_t k = 0; k < levels.front().ip.size(); ++k) {  // every level has the same depths
    BURROW_ASSERT(levels.back().ip.size() == levels.front().ip.size(), "IP curves of different lengths");
    csv << FormatValue(levels.front().ip[k].z);
    for (int what = 0; what < 4; ++what)
      for (const auto& L : levels) {
        const auto& f = L.ip[k];
        double v = what % 2 == 0 ? f.Q_T() : f.Q_S();
        if (what >= 2) v = ScaleQuantity(v, Dimension::Force, L.N, 1.0);
        csv << ',' << Csv(v);
      }
    csv << '\n';
  }
  return csv.str();
}

/// Fig. 7: the quasi-static shaft force against ER at the shaft's position after IP.
std::string AnchorCsv(const std::vector<Level>& levels) {
  std::ostringstream csv;
  csv << "ER_S";
  for (const auto& L : levels) csv << ",F_" << L.label;
  for (const auto& L : levels) csv << ",F_over_N_" << L.label;
  csv << '\n';
  for (size_t k = 0; k < levels.front().anchor_ER.size(); ++k) {
    csv << FormatValue(levels.front().anchor_ER[k]);
    for (const auto& L : levels) csv << ',' << Csv(L.anchor_F[k]);
    for (const auto& L : levels) csv << ',' << Csv(ScaleQuantity(L.anchor_F[k], Dimension::Force, L.N, 1.0));
    csv << '\n';
  }
  return csv.str();
}

/// Fig. 9: ER_S against tip advance during TPO (cycle 1), ending at the stage's end values.
std::string TpoCsv(const std::vector<Level>& levels) {
  std::ostringstream csv;
  csv << "level,N,t_s,tip_advance_cm,ER_S,v_S_m_s\n";
  for (size_t i = 0; i < levels.size(); ++i) {
    const Level& L = levels[i];
    double z0 = L.run.ip.depth;
    for (const auto& x : L.tpo)
      csv << i << ',' << FormatValue(L.N) << ',' << FormatValue(x.t) << ',' << FormatValue(100 * (x.z_tip - z0)) << ','
          << FormatValue(x.ER_S) << ',' << FormatValue(x.v_S) << '\n';
    if (const StageRecord* s = L.StageOf(Stage::TPO))  // the recorder's next sample belongs to TAE
      csv << i << ',' << FormatValue(L.N) << ',' << FormatValue(s->t_end) << ',' << FormatValue(100 * s->tip_advance)
          << ',' << FormatValue(s->ER_S_end) << ",\n";
  }
  return csv.str();
}

/// A published per-gravity quantity (single-gravity values only): N, value, value scaled to 1 g.
std::string PublishedCsv(const Dataset& ds, const std::string& quantity, Dimension d) {
  std::ostringstream csv;
  csv << "N," << quantity << ',' << quantity << "_scaled\n";
  for (const auto* o : FindAll(ds, quantity))
    if (o->kind == Observation::Kind::Value && o->N.size() == 1)
      csv << FormatValue(o->N[0]) << ',' << FormatValue(o->value) << ','
          << FormatValue(ScaleQuantity(o->value, d, o->N[0], 1.0)) << '\n';
  return csv.str();
}

/// The most specific published statement of `quantity` at N: value, range or bound, as [mid, lo, hi].
std::optional<std::array<double, 3>> PublishedSpan(const Dataset& ds, const std::string& quantity, double N) {
  for (const auto* o : FindSorted(ds, quantity, N)) {
    if (o->kind == Observation::Kind::Value) return std::array<double, 3>{o->value, o->value, o->value};
    if (o->kind == Observation::Kind::Range)
      return std::array<double, 3>{0.5 * (o->lo + o->hi), o->lo, o->hi};
  }
  return std::nullopt;
}

/// Fig. 7 overlay: the published target forces at the published ER_S after SE (range as x error bars).
std::string PublishedFig7Csv(const Dataset& ds, const std::vector<Level>& levels) {
  std::ostringstream csv;
  csv << "N,ER_S_mid,ER_S_lo,ER_S_hi,F_S_r_target_N,F_S_r_target_over_N\n";
  for (const auto& L : levels) {
    auto F = PublishedSpan(ds, "F_S_r_target", L.N);
    auto ER = PublishedSpan(ds, "ER_S_after_SE", L.N);
    if (!F || !ER) continue;
    csv << FormatValue(L.N) << ',' << FormatValue((*ER)[0]) << ',' << FormatValue((*ER)[1]) << ','
        << FormatValue((*ER)[2]) << ',' << FormatValue((*F)[0]) << ','
        << FormatValue(ScaleQuantity((*F)[0], Dimension::Force, L.N, 1.0)) << '\n';
  }
  return csv.str();
}

/// Fig. 9 overlay: published ER_S at the end of TPO against the published TPO advance.
std::string PublishedFig9Csv(const Dataset& ds, const std::vector<Level>& levels) {
  std::ostringstream csv;
  csv << "N,tpo_advance_cm,ER_S_after_TPO\n";
  for (const auto& L : levels) {
    auto adv = PublishedSpan(ds, "tpo_advance", L.N);
    auto er = PublishedSpan(ds, "ER_S_after_TPO", L.N);
    if (adv && er)
      csv << FormatValue(L.N) << ',' << FormatValue(100 * (*adv)[0]) << ',' << FormatValue((*er)[0]) << '\n';
  }
  return csv.str();
}

/// Fig. 12 overlay: the published work-share ranges at each gravity's bar position.
std::string PublishedFig12Csv(const Dataset& ds, const std::vector<Level>& levels) {
  std::ostringstream csv;
  csv << "level,N,share_TO_mid,share_TO_lo,share_TO_hi,share_SE_mid,share_SE_lo,share_SE_hi\n";
  for (size_t i = 0; i < levels.size(); ++i) {
    auto to = PublishedSpan(ds, "W_TO_share", levels[i].N);
    auto se = PublishedSpan(ds, "W_SE_share", levels[i].N);
    if (!to || !se) continue;
    csv << i << ',' << FormatValue(levels[i].N);
    for (const auto& s : {*to, *se})
      for (double v : s) csv << ',' << FormatValue(v);
    csv << '\n';
  }
  return csv.str();
}

// ---------------------------------------------------------------------------------------------
// the figures

std::vector<PlotSpec> Figures(const std::vector<Level>& levels) {
  const std::string n_axis =
      "set logscale x\nset xrange [0.12:20]\n"
      "set xtics ('1/6' 0.16667, '1/3' 0.33333, '1' 1, '5' 5, '10' 10, '15' 15)\n";
  const std::string clusters =
      "set arrow from 2.24, graph 0 to 2.24, graph 1 nohead dt 2 lc rgb 'gray40'\n"
      "set label 'low gravity (N <= 1)' at graph 0.03, graph 0.05\n"
      "set label 'high gravity (N >= 5)' right at graph 0.97, graph 0.05\n";
  auto col = [](const std::string& name) { return "(column(\"" + name + "\"))"; };
  auto per_level = [&](const std::string& csv, const std::string& prefix, bool depth_axis) {
    std::vector<PlotSeries> s;
    for (const auto& L : levels)
      s.push_back({"N = " + L.label, csv,
                   depth_axis ? col(prefix + L.label) + ":" + col("z_m") : col("ER_S") + ":" + col(prefix + L.label)});
    return s;
  };
  std::vector<PlotSpec> figs;
  const std::string depth = "set yrange [*:*] reverse\nset key right top\n";
  figs.push_back({"fig5a_Q_T", "Tip resistance in initial penetration (cf. Fig. 5a)", "Q_T [N]", "depth [m]",
                  per_level("fig5_6_ip.csv", "Q_T_", true), false, false, depth});
  figs.push_back({"fig5b_Q_T_scaled", "Tip resistance scaled by N (cf. Fig. 5b)", "Q_T / N [N]", "depth [m]",
                  per_level("fig5_6_ip.csv", "Q_T_over_N_", true), false, false, depth});
  figs.push_back({"fig6a_Q_S", "Shaft resistance in initial penetration (cf. Fig. 6a)", "Q_S [N]", "depth [m]",
                  per_level("fig5_6_ip.csv", "Q_S_", true), false, false, depth});
  figs.push_back({"fig6b_Q_S_scaled", "Shaft resistance scaled by N (cf. Fig. 6b)", "Q_S / N [N]", "depth [m]",
                  per_level("fig5_6_ip.csv", "Q_S_over_N_", true), false, false, depth});

  auto fig7 = per_level("fig7_anchor.csv", "F_", false);
  fig7.push_back({"model target (end of SE)", "levels.csv", col("ER_S_after_SE") + ":" + col("F_S_r_target_N"),
                  "points pt 7 ps 1.5 lc rgb 'black'"});
  fig7.push_back({"published target (ER_S range)", "published_fig7.csv",
                  col("ER_S_mid") + ":" + col("F_S_r_target_N") + ":" + col("ER_S_lo") + ":" + col("ER_S_hi"),
                  "xerrorbars pt 5 ps 1.3 lc rgb 'red'"});
  figs.push_back({"fig7a_shaft_force", "Shaft radial force against expansion after IP (cf. Fig. 7)", "ER_S [-]",
                  "F_{S,r} [N]", fig7, false, true, "set key right bottom\nset xrange [0:*]\n"});
  auto fig7b = per_level("fig7_anchor.csv", "F_over_N_", false);
  fig7b.push_back({"model target / N", "levels.csv", col("ER_S_after_SE") + ":" + col("F_S_r_target_over_N"),
                   "points pt 7 ps 1.5 lc rgb 'black'"});
  fig7b.push_back({"published target / N", "published_fig7.csv",
                   col("ER_S_mid") + ":" + col("F_S_r_target_over_N") + ":" + col("ER_S_lo") + ":" + col("ER_S_hi"),
                   "xerrorbars pt 5 ps 1.3 lc rgb 'red'"});
  figs.push_back({"fig7b_shaft_force_scaled", "Shaft radial force scaled by N (cf. Fig. 7)", "ER_S [-]",
                  "F_{S,r} / N [N]", fig7b, false, false, "set key right bottom\nset xrange [0:*]\n"});

  std::vector<PlotSeries> fig9;
  for (size_t i = 0; i < levels.size(); ++i)
    fig9.push_back({"N = " + levels[i].label, "fig9_tpo.csv",
                    "(column(\"level\") == " + std::to_string(i) + " ? column(\"tip_advance_cm\") : 1/0):" +
                        col("ER_S")});
  fig9.push_back({"published (end of TPO)", "published_fig9.csv", col("tpo_advance_cm") + ":" + col("ER_S_after_TPO"),
                  "points pt 5 ps 1.5 lc rgb 'red'"});
  figs.push_back({"fig9_tpo_ER_S", "Shaft expansion during tip penetration with oscillation (cf. Fig. 9)",
                  "tip advance [cm]", "ER_S [-]", fig9, false, false,
                  "set key right bottom\nset xrange [0:*]\nset offsets 0, graph 0.08, graph 0.05, 0\n"
                  "set yrange [0:*]\n"});

  std::string ticks = "set xtics (";
  for (size_t i = 0; i < levels.size(); ++i) ticks += (i ? ", '" : "'") + levels[i].label + "g' " + std::to_string(i);
  ticks += ")\n";
  figs.push_back(
      {"fig12_work_shares",
       "Work shares of one cycle (cf. Fig. 12); published ranges as bars",
       "gravity",
       "share of W_{tot} [-]",
       {{"W_{TO} / W_{tot}", "levels.csv", "(column(\"level\") - 0.25):" + col("share_TO"), "boxes"},
        {"W_{SE} / W_{tot}", "levels.csv", col("level") + ":" + col("share_SE"), "boxes"},
        {"other / W_{tot}", "levels.csv", "(column(\"level\") + 0.25):" + col("share_other"), "boxes"},
        {"published W_{TO} share", "published_fig12.csv",
         "(column(\"level\") - 0.25):" + col("share_TO_mid") + ":" + col("share_TO_lo") + ":" + col("share_TO_hi"),
         "yerrorbars pt 5 lc rgb 'black'"},
        {"published W_{SE} share", "published_fig12.csv",
         col("level") + ":" + col("share_SE_mid") + ":" + col("share_SE_lo") + ":" + col("share_SE_hi"),
         "yerrorbars pt 4 lc rgb 'red'"}},
       false,
       false,
       ticks + "set xrange [-0.6:" + std::to_string(levels.size() - 0.4) +
           "]\nset yrange [0:1]\nset boxwidth 0.22\nset style fill solid 0.6 border -1\nset key right top\n"});

  figs.push_back({"fig14a_energy_efficiency",
                  "Total energy (left) and penetration efficiency (right) against gravity (cf. Fig. 14a)",
                  "N = g / 9.81 m/s2",
                  "W_{tot} [J]",
                  {{"model W_{tot}", "levels.csv", col("N") + ":" + col("W_tot_J"), "linespoints pt 7"},
                   {"published W_{tot}", "published_W_tot.csv", col("N") + ":" + col("W_tot"), "points pt 5 ps 1.5"},
                   {"model efficiency", "levels.csv", col("N") + ":" + col("efficiency_cm_per_J"),
                    "linespoints pt 9", "axes x1y2"}},
                  false,
                  true,
                  n_axis + "set y2tics\nset logscale y2\nset y2label 'efficiency [cm/J]'\nset key left center\n"});
  figs.push_back({"fig14b_scaled_efficiency", "Penetration efficiency scaled by Table 2 (x N) (cf. Fig. 14b)",
                  "N = g / 9.81 m/s2", "efficiency x N [cm/J]",
                  {{"model", "levels.csv", col("N") + ":" + col("efficiency_times_N"), "linespoints pt 7"}}, false,
                  false, n_axis + clusters + "set yrange [0:*]\n"});

  figs.push_back({"fig_scaled_force", "Target shaft force scaled by N (Table 2): two clusters",
                  "N = g / 9.81 m/s2", "F_{S,r,target} / N [N]",
                  {{"model", "levels.csv", col("N") + ":" + col("F_S_r_target_over_N"), "linespoints pt 7"},
                   {"published", "published_F_S_r_target.csv", col("N") + ":" + col("F_S_r_target_scaled"),
                    "points pt 5 ps 1.5"}},
                  false, false, n_axis + clusters + "set yrange [0:*]\nset key right top\n"});
  figs.push_back({"fig_scaled_velocity", "Mean shaft velocities scaled by N^{0.5} (Table 2; cf. Figs. 8c, 10c)",
                  "N = g / 9.81 m/s2", "v_{S,r} / N^{0.5} [m/s]",
                  {{"model SE", "levels.csv", col("N") + ":" + col("v_S_r_mean_SE_over_sqrtN"), "linespoints pt 7"},
                   {"published SE", "published_v_S_r_mean_SE.csv", col("N") + ":" + col("v_S_r_mean_SE_scaled"),
                    "points pt 5 ps 1.5"},
                   {"model TPO", "levels.csv", col("N") + ":" + col("v_S_r_mean_TPO_over_sqrtN"), "linespoints pt 9"},
                   {"published TPO", "published_v_S_r_mean_TPO.csv", col("N") + ":" + col("v_S_r_mean_TPO_scaled"),
                    "points pt 4 ps 1.5"}},
                  false, false, n_axis + clusters + "set yrange [0:*]\nset key right top\n"});
  figs.push_back({"fig_scaled_energy", "Total energy of one cycle scaled by N (Table 2): two clusters",
                  "N = g / 9.81 m/s2", "W_{tot} / N [J]",
                  {{"model", "levels.csv", col("N") + ":" + col("W_tot_over_N"), "linespoints pt 7"},
                   {"published", "published_W_tot.csv", col("N") + ":" + col("W_tot_scaled"), "points pt 5 ps 1.5"}},
                  false, false, n_axis + clusters + "set yrange [0:*]\nset key right top\n"});
  return figs;
}

// ---------------------------------------------------------------------------------------------
// NaN guard: nlohmann writes NaN as null silently; find them so the report can say where and why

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

// ---------------------------------------------------------------------------------------------

struct Args {
  std::string out = "out/paper", scene, json;
  std::vector<std::string> params, sets;
  bool no_plots = false;
  double tolerance = 0.25;
  double record_interval = 5e-4;
};

/// The calibrated parameter file shipped with the data, or "" when there is none yet.
std::string DefaultParamsFile() {
  std::string local = std::string("data/") + kCalibratedParams;
  if (fs::exists(local)) return local;
  std::string shipped = DefaultDataDir() + "/" + kCalibratedParams;
  if (fs::exists(shipped)) return shipped;
  return "";
}

std::string DefaultSceneFile() {
  if (fs::exists(kDefaultScene)) return kDefaultScene;
  std::string shipped = DefaultDataDir() + "/../" + kDefaultScene;
  return fs::exists(shipped) ? shipped : kDefaultScene;
}

void RunPaper(const Args& a) {
  auto t0 = std::chrono::steady_clock::now();
  // inputs: everything is read and validated before anything runs or is written
  for (const auto& s : a.sets) {
    std::string key = Trim(s.substr(0, s.find('=')));
    if (key.rfind("gravity.", 0) == 0)
      throw InputError("--set " + s + ": burrow paper runs the study's six gravities itself; drop the gravity "
                       "override (use burrow run for one gravity)");
  }
  if (!(a.tolerance >= 0.0 && std::isfinite(a.tolerance)))
    throw InputError("--tolerance = " + FormatValue(a.tolerance) + ": must be a finite number >= 0");
  std::string scene_path = a.scene.empty() ? DefaultSceneFile() : a.scene;
  std::vector<std::string> param_files = a.params;
  bool uncalibrated = false;
  if (param_files.empty()) {
    std::string def = DefaultParamsFile();
    if (def.empty()) uncalibrated = true;
    else param_files.push_back(def);
  }
  json parameters;
  std::vector<std::string> param_keys;
  if (uncalibrated) {
    parameters = "defaults (uncalibrated)";
  } else {
    json values = json::object();
    for (const auto& f : param_files)
      for (const auto& assignment : ReadParameterFile(f)) {
        auto eq = assignment.find('=');
        values[assignment.substr(0, eq)] = ValueJson(assignment.substr(eq + 1));
        param_keys.push_back(assignment.substr(0, eq));
      }
    parameters = {{"files", param_files}, {"values", values}};
  }
  Dataset ds = LoadDataset(DefaultDatasetPath());
  ds.path = ShortPath(ds.path);
  std::vector<Level> levels;
  for (const auto& label : LevelLabels()) {
    Level L;
    L.label = label;
    std::vector<std::string> overrides = a.sets;
    overrides.push_back("gravity.N=" + label);
    L.loaded = LoadSceneWithParams(scene_path, param_files, overrides);
    L.N = L.loaded.scene.gravity.N;
    levels.push_back(std::move(L));
  }
  if (uncalibrated)
    std::fprintf(stderr, "burrow: warning: no calibrated parameters (data/%s not found): running the scene's "
                         "uncalibrated defaults\n", kCalibratedParams);

  // the model at each gravity
  for (size_t i = 0; i < levels.size(); ++i) {
    Level& L = levels[i];
    const Scene& s = L.loaded.scene;
    rom::CycleOptions opt;
    opt.record_interval = a.record_interval;
    std::ostringstream ts;
    double next_keep = -1.0;  // timeseries.csv: one sample per kTimeseriesInterval and every stage change
    Stage last_stage = Stage::TAC;
    rom::CycleRecorder rec = [&](const rom::CycleSample& x) {
      if (x.t >= next_keep || x.stage != last_stage) {
        ts << SampleRow(static_cast<int>(i), L.N, x);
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
    const RunSummary& r = L.run;
    std::fprintf(stderr, "burrow paper: N = %-3s  %s, %d cycle(s), advance %.3g cm, W_tot %.4g J (%.0f ms)\n",
                 L.label.c_str(), RunStatusName(r.status), r.cycles_completed, 100 * r.advance_per_cycle, r.work.total(),
                 1e3 * r.solver.wall_time_s);
    if (r.status != RunStatus::Ok)
      std::fprintf(stderr, "burrow: warning: N = %s: %s%s%s\n", L.label.c_str(), RunStatusName(r.status),
                   r.message.empty() ? "" : ": ", r.message.c_str());
  }
  std::vector<Row> rows = BuildRows(ds, levels, a.tolerance);
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double solver_time = 0.0;
  int cycles = 0;
  for (const auto& L : levels) solver_time += L.run.solver.wall_time_s, cycles += L.run.cycles_completed;
  double per_cycle = cycles > 0 ? solver_time / cycles : kNaN;

  // the command that repeats the run (paths as given; no version-control state needed)
  std::string command = "burrow paper --scene " + ShellWord(scene_path);
  for (const auto& f : a.params) command += " --params " + ShellWord(f);
  for (const auto& s : a.sets) command += " --set " + ShellWord(s);
  if (a.tolerance != Args{}.tolerance) command += " --tolerance " + FormatValue(a.tolerance);
  if (a.record_interval != Args{}.record_interval) command += " --record-interval " + FormatValue(a.record_interval);
  command += " --out " + ShellWord(a.out);
  if (a.no_plots) command += " --no-plots";
  std::string self_contained = "burrow paper --scene " + ShellWord(a.out + "/scene.toml") + " --params " +
                               ShellWord(a.out + "/parameters.toml") + " --out NEW_DIR";

  // resolved inputs: the 1 g level's scene (the levels differ in gravity only)
  const LoadedScene& base = levels[2].loaded;
  LoadedScene given = base;  // the values from parameter files and --set, as a parameter file
  given.values.clear();
  for (const auto& v : base.values)
    if (v.source == ValueSource::Override && v.key.rfind("gravity.", 0) != 0) given.values.push_back(v);
  json resolved = json::object();
  for (const auto& v : base.values) resolved[v.key] = ValueJson(v.text);

  // all content, before any file is written
  struct File {
    std::string name, content;
  };
  std::vector<File> files = {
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
      {"published_F_S_r_target.csv", PublishedCsv(ds, "F_S_r_target", Dimension::Force)},
      {"published_v_S_r_mean_SE.csv", PublishedCsv(ds, "v_S_r_mean_SE", Dimension::Velocity)},
      {"published_v_S_r_mean_TPO.csv", PublishedCsv(ds, "v_S_r_mean_TPO", Dimension::Velocity)},
      {"published_W_tot.csv", PublishedCsv(ds, "W_tot", Dimension::Energy)},
  };
  std::string timeseries = TimeseriesHeader();
  for (const auto& L : levels) timeseries += L.timeseries;
  files.push_back({"timeseries.csv", timeseries});

  json summary = {{"engine", "rom"},
                  {"version", BURROW_VERSION},
                  {"scene", scene_path},
                  {"parameters", parameters},
                  {"overrides", a.sets},
                  {"dataset", ds.path},
                  {"tolerance", a.tolerance},
                  {"levels", json::array()},
                  {"comparison", json::array()},
                  {"resolved", resolved},
                  {"command", command},
                  {"cycles", cycles},
                  {"wall_time_s", wall},
                  {"solver_time_s", solver_time},
                  {"time_per_cycle_s", std::isfinite(per_cycle) ? json(per_cycle) : json(nullptr)}};
  for (const auto& L : levels) summary["levels"].push_back(ToJson(L.run));
  for (const auto& r : rows) summary["comparison"].push_back(RowJson(r));
  std::vector<std::string> nulls;
  for (const char* part : {"levels", "comparison"}) CollectNonFinite(summary[part], std::string("/") + part, &nulls);
  std::vector<std::string> missing;  // comparison rows whose model value does not exist
  for (const auto& r : rows) {
    std::string m = r.quantity + " at N = " + r.N_text + ": " + r.note;
    if (!r.note.empty() && std::find(missing.begin(), missing.end(), m) == missing.end()) missing.push_back(m);
  }

  std::string primary_table = TextTable(TableCells(rows, true));

  // files, then figures, then the report and the summary (which list the figures made)
  std::vector<std::string> figures;
  std::string figures_why;
  if (!a.out.empty()) {
    EnsureDirectory(a.out);
    for (const auto& f : files) WriteFileAtomic(a.out + "/" + f.name, f.content);
    if (a.no_plots) {
      figures_why = "not rendered (--no-plots)";
    } else {
      auto tp = std::chrono::steady_clock::now();
      for (auto spec : Figures(levels)) {
        spec.enhanced = true;  // the paper's figures use W_{TO}-style subscripts
        if (!Plot(a.out, spec, &figures_why)) {
          std::fprintf(stderr, "burrow: warning: figures skipped: %s\n", figures_why.c_str());
          break;
        }
        figures.push_back(spec.name);
      }
      std::fprintf(stderr, "burrow paper: %zu figures in %.1f s\n", figures.size(),
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - tp).count());
    }
  }
  summary["figures"] = figures;
  if (!nulls.empty()) summary["nulls"] = nulls;

  std::ostringstream md;
  md << "# burrow paper: Wang et al. (2024) at six gravities with the reduced-order model\n\n"
     << "- model: burrow " << BURROW_VERSION << ", engine `rom`\n"
     << "- scene: `" << scene_path << "`\n"
     << "- parameters: "
     << (uncalibrated ? std::string("**defaults (uncalibrated)**: no `data/") + kCalibratedParams + "` was found"
                      : "`" + Join(param_files, "`, `") + "`")
     << "\n"
     << (a.sets.empty() ? "" : "- overrides: `" + Join(a.sets, "`, `") + "`\n")
     << "- published values: `" << ds.path << "` (" << ds.citation << ")\n"
     << "- tolerance for `within` on single published numbers: " << FormatValue(100 * a.tolerance)
     << " %; ranges, bounds and categories must hold exactly\n\n"
     << "## Comparison\n\n"
     << "One row per quantity and gravity, with the most specific published statement (value, then range, "
        "category, bound). `rel. error` is (model - published) / published; for a range or bound it is taken "
        "against the nearest admissible number. `model only`: the paper gives no number there.\n\n"
     << MarkdownTable(TableCells(rows, true));
  auto secondary = TableCells(rows, false);
  if (!secondary.empty())
    md << "\n### Further published statements of the same quantities\n\n" << MarkdownTable(secondary);
  md << "\n### Levels\n\n| N | status | cycles | advance [cm] | W_tot [J] | solver time [ms] |\n"
        "|---|---|---|---|---|---|\n";
  for (const auto& L : levels)
    md << "| " << L.label << " | " << L.run.status << (L.run.message.empty() ? "" : " (" + L.run.message + ")") << " | "
       << L.run.cycles_completed << " | " << Fmt(100 * L.run.advance_per_cycle) << " | " << Fmt(L.run.work.total())
       << " | " << Fmt(1e3 * L.run.solver.wall_time_s, "%.1f") << " |\n";
  md << "\n## Figures\n\n";
  if (figures.empty()) {
    md << "Figures " << figures_why << ". The data are in the CSV files of this folder (`levels.csv`, "
          "`fig5_6_ip.csv`, `fig7_anchor.csv`, `fig9_tpo.csv`, `published_*.csv`).\n";
  } else {
    for (const auto& spec : Figures(levels))
      if (std::find(figures.begin(), figures.end(), spec.name) != figures.end())
        md << "### " << spec.title << "\n\n![" << spec.title << "](" << spec.name << ".png)\n\n";
  }
  md << "\n## Notes\n\n"
     << "- Spreads (`spread_*`) are (max - min) / max of the Table 2-normalised model values over the six "
        "gravities (forces / N, velocities / N^0.5, energies / N); the paper does not define its measure.";
  std::vector<std::string> published_spreads;
  for (const auto& [q, d] : std::vector<std::pair<std::string, Dimension>>{
           {"F_S_r_target", Dimension::Force}, {"v_S_r_mean_SE", Dimension::Velocity}, {"W_tot", Dimension::Energy}}) {
    int n = 0;
    double s = PublishedSpread(ds, q, d, &n);
    if (std::isfinite(s))
      published_spreads.push_back(Fmt(s, "%.2f") + " for `" + q + "` (" + std::to_string(n) + " gravities)");
  }
  if (!published_spreads.empty())
    md << " Applied to the published numbers it gives " << Join(published_spreads, ", ") << ".";
  md << "\n- `efficiency` is advance per cycle / W_tot in cm/J; the paper plots it (Fig. 14a) but prints no number.\n";
  if (missing.empty() && nulls.empty()) {
    md << "- Every model value exists and is finite; `null` in `summary.json` marks only what the paper does not "
          "give (published value, error and `within` of model-only rows).\n";
  } else {
    for (const auto& m : missing) md << "- null: " << m << "\n";
    for (const auto& n : nulls) md << "- null in summary.json: " << n << " (not a finite number)\n";
  }
  md << "\n## Parameter set\n\nResolved inputs at N = 1 in scene-file units (the levels differ in `gravity.N` "
        "only), with where each value came from.\n\n```\n";
  for (const auto& v : base.values)
    md << v.key << " = " << v.text << (v.unit == "-" || v.unit.empty() ? "" : " [" + v.unit + "]") << "  # "
       << SourceName(v, param_keys, a.sets) << "\n";
  md << "```\n\n## Reproduction\n\n```\n" << command << "\n```\n\nor, from this folder alone:\n\n```\n"
     << self_contained << "\n```\n\n## Run time\n\n"
     << "- total wall time " << Fmt(wall, "%.3f") << " s (" << levels.size()
     << " gravities: cycles, IP curves, anchor curves, comparison; figures not included)\n"
     << "- " << cycles << " cycles, " << Fmt(1e3 * per_cycle, "%.1f") << " ms of solver time per cycle\n";

  if (!a.out.empty()) {
    WriteFileAtomic(a.out + "/report.md", md.str());
    WriteFileAtomic(a.out + "/summary.json", summary.dump(2) + "\n");
  }
  if (!a.json.empty()) WriteJson(summary, a.json);
  if (a.json == "-") return;  // stdout carries the JSON only
  std::printf("burrow paper: Wang et al. (2024) gravity table, ROM with %s\n\n%s\n", 
              uncalibrated ? "uncalibrated defaults" : ("parameters " + Join(param_files, ", ")).c_str(),
              primary_table.c_str());
  if (!secondary.empty()) std::printf("further published statements (%zu rows) in %s\n", secondary.size(),
                                      a.out.empty() ? "--json" : (a.out + "/summary.json").c_str());
  for (const auto& m : missing) std::printf("n/a: %s\n", m.c_str());
  std::printf("total wall time %.3f s; %d cycles, %.1f ms solver time per cycle\n", wall, cycles, 1e3 * per_cycle);
}

}  // namespace

void AddPaperCommand(CLI::App& app) {
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "paper",
      "Reproduce the study's gravity table (1/6, 1/3, 1, 5, 10, 15 g) with the ROM against the published values");
  cmd->footer(
      "Runs the reduced-order model at the six gravities of Wang et al. (2024) with the calibrated\n"
      "parameters (data/calibrated/wang2024.toml when present, else the scene's defaults) and compares\n"
      "with data/wang2024.json. Prints the table; writes DIR/summary.json, DIR/report.md, the CSVs and\n"
      "the figures (gnuplot). See docs/paper.md.\n"
      "Examples:\n"
      "  burrow paper\n"
      "  burrow paper --out out/paper --no-plots\n"
      "  burrow paper --set rom.relaxation_length=0.02 --out out/try --json -");
  cmd->add_option("--out", args->out, "output folder (default out/paper)");
  cmd->add_option("--params", args->params,
                  "parameter file(s) applied after the scene, before --set (default data/calibrated/wang2024.toml "
                  "when it exists)");
  cmd->add_option("--set", args->sets, "override a scene key: KEY=VALUE (repeatable; not gravity.*)");
  cmd->add_option("--scene", args->scene, "scene file (default scenes/paper.toml)");
  cmd->add_flag("--no-plots", args->no_plots, "do not render figures (CSV files are still written)");
  cmd->add_option("--json", args->json, "also write the summary JSON to FILE ('-' for stdout, then no table)");
  cmd->add_option("--tolerance", args->tolerance,
                  "[-] relative error within which a single published number counts as reproduced (default 0.25)");
  cmd->add_option("--record-interval", args->record_interval,
                  "[s] sample spacing of the TPO curves of Fig. 9 (default 5e-4); timeseries.csv keeps one per 2 ms")
      ->check(CLI::PositiveNumber);
  cmd->callback([args]() { RunPaper(*args); });
}

}  // namespace burrow::cli
