// burrow run SCENE: one scene with the reduced-order model.
//   --stage inputs  validate, print the resolved inputs and the soil state at the probe
//   --stage ip      the initial penetration: Q_T and Q_S against depth (Figs. 2, 5, 6 of the study)
//   --stage cycle   (default) the burrowing cycle(s): stage table, works, summary JSON, time series
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "cli/commands.h"
#include "cli/cycle_report.h"
#include "cli/plot.h"
#include "common/data_dir.h"
#include "common/error.h"
#include "common/output.h"
#include "common/cycle_rules.h"
#include "common/params.h"
#include "common/scene.h"
#include "common/soil_state.h"
#include "common/text.h"
#include "rom/anchor.h"
#include "rom/cycle.h"
#include "rom/penetration.h"
#include "rom/probe_geometry.h"

namespace burrow::cli {
namespace {

namespace fs = std::filesystem;

/// The parameter set of a run: the files applied after the scene, and the keys they give.
struct ParamSet {
  std::vector<std::string> files;
  std::vector<std::string> keys;
  bool shipped_default = false;  ///< the shipped calibrated file, applied because the scene is the study's
};

/// A path as short as it can be said from the working directory.
std::string ShortPath(const std::string& p) {
  std::error_code ec;
  std::string r = fs::path(p).lexically_proximate(fs::current_path(ec)).string();
  return ec || r.empty() || r.rfind("..", 0) == 0 ? p : r;
}

/// Whether `scene` is the study's scene (scenes/paper.toml of the shipped files).
bool IsStudyScene(const std::string& scene) {
  std::error_code ec;
  bool same = fs::equivalent(scene, ShippedSceneFile(), ec);
  return !ec && same;
}

/// Where a resolved value came from: the scene file, a parameter file, --set, or the default.
std::string SourceName(const ResolvedValue& v, const ParamSet& params, const std::vector<std::string>& sets) {
  switch (v.source) {
    case ValueSource::Default: return "default";
    case ValueSource::File: return "scene";
    case ValueSource::Override: break;
  }
  for (const auto& s : sets)  // --set is applied after the parameter files, so it wins
    if (Trim(s.substr(0, s.find('='))) == v.key) return "--set";
  if (std::find(params.keys.begin(), params.keys.end(), v.key) != params.keys.end()) return "parameter file";
  return "override";
}

/// The header line naming the parameter set.
std::string ParamsLine(const ParamSet& p) {
  if (p.files.empty()) return "parameters: scene defaults";
  std::vector<std::string> shown;
  for (const auto& f : p.files) shown.push_back(ShortPath(f));
  return "parameters: " + Join(shown, ", ") +
         (p.shipped_default ? " (the study's calibrated set; --no-params for the scene defaults)" : "");
}

nlohmann::json SoilJson(const SoilState& st) {
  return {{"z", st.z},         {"sigma_v", st.sigma_v}, {"sigma_h", st.sigma_h}, {"p0", st.p0},
          {"K0", st.K0},       {"G", st.G},             {"phi_deg", st.strength.phi * 180.0 / M_PI},
          {"psi_deg", st.strength.psi * 180.0 / M_PI},  {"I_R", st.strength.I_R}};
}

std::string SoilProfileCsv(const Scene& s, int points) {
  std::ostringstream csv;
  csv << "z_m,sigma_v_Pa,sigma_h_Pa,p0_Pa,G_Pa,phi_deg,psi_deg,I_R\n";
  for (int i = 0; i <= points; ++i) {
    double z = s.ip.depth * i / points;
    SoilState st = SoilStateAt(s.soil, s.gravity, z);
    csv << FormatValue(z) << ',' << FormatValue(st.sigma_v) << ',' << FormatValue(st.sigma_h) << ','
        << FormatValue(st.p0) << ',' << FormatValue(st.G) << ',' << FormatValue(st.strength.phi * 180 / M_PI)
        << ',' << FormatValue(st.strength.psi * 180 / M_PI) << ',' << FormatValue(st.strength.I_R) << '\n';
  }
  return csv.str();
}

void PrintInputs(const LoadedScene& loaded, const ParamSet& params, const std::vector<std::string>& sets) {
  const Scene& s = loaded.scene;
  std::printf("scene %s%s%s\n%s\n", loaded.path.c_str(), s.title.empty() ? "" : ": ", s.title.c_str(),
              ParamsLine(params).c_str());
  std::printf("\nresolved inputs (scene-file units; source: scene, parameter file, --set or default)\n");
  for (const auto& v : loaded.values)
    std::printf("  %-28s %-14s %-15s %s\n", v.key.c_str(), v.text.c_str(), v.unit == "-" ? "" : v.unit.c_str(),
                SourceName(v, params, sets).c_str());
}

void PrintGravityAndSoil(const Scene& s) {
  rom::ProbeGeometry g = rom::MakeProbeGeometry(s.probe);
  rom::PartDepths d = rom::DepthsClosed(g, s.ip.depth);
  std::printf("\ngravity: g = %.4g m/s2, N = %.4g%s%s\n", s.gravity.g, s.gravity.N,
              s.gravity.body.empty() ? "" : ", body ", s.gravity.body.c_str());
  std::printf("soil: rho_b = %.1f kg/m3, e = %.3f, K0 = %.3f\n", BulkDensity(s.soil), VoidRatio(s.soil),
              EarthPressureK0(s.soil));
  std::printf("\nsoil state at the probe after initial penetration\n");
  std::printf("  %-14s %8s %11s %11s %11s %11s %8s %8s\n", "where", "z [m]", "sigma_v[Pa]", "sigma_h[Pa]",
              "p0 [Pa]", "G [Pa]", "phi[deg]", "psi[deg]");
  auto row = [&](const char* name, double z) {
    SoilState st = SoilStateAt(s.soil, s.gravity, z);
    std::printf("  %-14s %8.4f %11.4g %11.4g %11.4g %11.4g %8.2f %8.2f\n", name, z, st.sigma_v, st.sigma_h, st.p0,
                st.G, st.strength.phi * 180 / M_PI, st.strength.psi * 180 / M_PI);
  };
  row("shaft top", d.shaft_top);
  row("shaft anchor", 0.5 * (d.shaft_top + d.shaft_bot));
  row("tip anchor", 0.5 * (d.tip_top + d.tip_bot));
  row("cone point", d.cone_tip);
}

nlohmann::json InputsSummary(const Scene& s) {
  rom::ProbeGeometry g = rom::MakeProbeGeometry(s.probe);
  rom::PartDepths d = rom::DepthsClosed(g, s.ip.depth);
  nlohmann::json j = {
      {"engine", "rom"},
      {"gravity", {{"g", s.gravity.g}, {"N", s.gravity.N}}},
      {"status", RunStatusName(RunStatus::InputsOnly)},
      {"soil", {{"rho_b", BulkDensity(s.soil)}, {"void_ratio", VoidRatio(s.soil)}}},
      {"soil_state",
       {{"cone_tip", SoilJson(SoilStateAt(s.soil, s.gravity, d.cone_tip))},
        {"tip_anchor", SoilJson(SoilStateAt(s.soil, s.gravity, 0.5 * (d.tip_top + d.tip_bot)))},
        {"shaft_anchor", SoilJson(SoilStateAt(s.soil, s.gravity, 0.5 * (d.shaft_top + d.shaft_bot)))}}},
  };
  if (!s.gravity.body.empty()) j["gravity"]["body"] = s.gravity.body;
  return j;
}

std::string IpCsv(const std::vector<rom::PenetrationForces>& curve, double N) {
  std::ostringstream csv;
  csv << "z_m,Q_T_N,Q_S_N,F_cone_N,F_tip_N,F_shaft_N,F_bot_N,q_c_Pa,Q_T_over_N,Q_S_over_N\n";
  for (const auto& f : curve)
    csv << FormatValue(f.z) << ',' << FormatValue(f.Q_T()) << ',' << FormatValue(f.Q_S()) << ','
        << FormatValue(f.F_cone) << ',' << FormatValue(f.F_tip) << ',' << FormatValue(f.F_shaft) << ','
        << FormatValue(f.F_bot) << ',' << FormatValue(f.q_c) << ',' << FormatValue(f.Q_T() / N) << ','
        << FormatValue(f.Q_S() / N) << '\n';
  return csv.str();
}

}  // namespace

void AddRunCommand(CLI::App& app) {
  struct Args {
    std::string scene, out, json, stage = "cycle";
    std::vector<std::string> sets, params;
    double record_interval = 1e-3;
    bool no_plots = false, no_params = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("run", "Run one scene with the reduced-order model");
  cmd->footer(
      "Stages:\n"
      "  inputs  validate the scene, print the resolved inputs and the soil state at the probe\n"
      "  ip      initial penetration: Q_T and Q_S against depth (CSV, JSON, figure with --out)\n"
      "  targets the shaft anchor's peak and target forces after IP, without integrating the cycle\n"
      "  cycle   the burrowing cycle(s): stage table, works, summary JSON; with --out also the\n"
      "          resolved scene, time series and stage CSV, and figures\n"
      "Examples:\n"
      "Parameters: the study's scene (scenes/paper.toml of the shipped files) runs with the shipped\n"
      "calibrated set (data/calibrated/wang2024.toml) unless --params or --no-params is given; any\n"
      "other scene runs with its own values. The header says which set was used.\n"
      "  burrow run scenes/paper.toml\n"
      "  burrow run scenes/paper.toml --set gravity.body=moon --json -\n"
      "  burrow run scenes/paper.toml --stage ip --set gravity.N=15 --out out/ip15");
  cmd->add_option("SCENE", args->scene, "scene file (TOML)")->required();
  cmd->add_option("--params", args->params,
                  "parameter file(s) applied after the scene, before --set (e.g. a calibration result; "
                  "default for scenes/paper.toml: data/calibrated/wang2024.toml)");
  cmd->add_flag("--no-params", args->no_params,
                "no parameter file: the scene's own values and the defaults (also for scenes/paper.toml)");
  cmd->add_option("--set", args->sets, "override a scene key: KEY=VALUE (repeatable)");
  cmd->add_option("--stage", args->stage, "what to compute: inputs, ip, targets, cycle (default)")
      ->check(CLI::IsMember({"inputs", "ip", "targets", "cycle"}));
  cmd->add_option("--out", args->out, "output folder");
  cmd->add_option("--json", args->json, "summary JSON file ('-' for stdout)");
  cmd->add_option("--record-interval", args->record_interval, "[s] time-series spacing with --out (default 1e-3)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--no-plots", args->no_plots, "do not render figures");
  cmd->callback([args]() {
    if (args->no_params && !args->params.empty())
      throw InputError("--no-params with --params " + args->params.front() + ": give one of them");
    ParamSet params;
    params.files = args->params;
    if (params.files.empty() && !args->no_params && IsStudyScene(args->scene)) {
      std::string shipped = ShippedParamsFile();
      if (!shipped.empty()) params.files.push_back(shipped), params.shipped_default = true;
    }
    for (const auto& f : params.files)
      for (const auto& assignment : ReadParameterFile(f)) params.keys.push_back(Trim(assignment.substr(0, assignment.find('='))));
    LoadedScene loaded = LoadSceneWithParams(args->scene, params.files, args->sets);
    const Scene& s = loaded.scene;
    WarnAboutGravity(loaded);
    bool quiet = args->json == "-";  // stdout carries the JSON only
    struct File {
      std::string name, content;
    };
    std::vector<File> files;  // built completely before any is written
    nlohmann::json summary;
    std::string report;
    std::vector<TimeMarker> markers;  // stage starts on the time axis (--stage cycle)

    if (args->stage == "inputs") {
      summary = InputsSummary(s);
      files.push_back({"soil_profile.csv", SoilProfileCsv(s, 68)});
    } else if (args->stage == "targets") {
      // the constant-velocity peak and the SE target from the shaft anchor curve: no ODE
      rom::ProbeGeometry g = rom::MakeProbeGeometry(s.probe);
      rom::PartDepths d = rom::DepthsClosed(g, s.ip.depth);
      rom::AnchorCurve shaft(s, rom::AnchorKind::Shaft, d.shaft_top, d.shaft_bot, g.R_S,
                             rom::AnchorTableMax(s.cycle.ER_S_max));
      rom::PenetrationForces ip = rom::PenetrationAt(s, s.ip.depth);
      double peak = rom::ShaftPeakForce(shaft, s.rom), target = ShaftAnchorTarget(s.cycle, peak);
      summary = {{"engine", "rom"},
                 {"gravity", {{"g", s.gravity.g}, {"N", s.gravity.N}}},
                 {"status", RunStatusName(RunStatus::TargetsOnly)},
                 {"ip", {{"depth", s.ip.depth}, {"Q_T_end", ip.Q_T()}, {"Q_S_max", ip.Q_S()}}},
                 {"F_S_r_peak", peak},
                 {"F_S_r_target", target},
                 {"ER_S_at_target", shaft.Expansion(target)}};
      char line[256];
      std::snprintf(line, sizeof line,
                    "F_S,r,peak = %.4g N at ER_peak = %.4g; F_S,r,target = %.4g N (reached at ER_S = %.4g, quasi-static)\n"
                    "IP end: Q_T = %.4g N, Q_S = %.4g N\n",
                    peak, s.rom.peak_expansion, target, shaft.Expansion(target), ip.Q_T(), ip.Q_S());
      report = line;
    } else if (args->stage == "ip") {
      auto curve = rom::PenetrationCurve(s, 68);
      summary = {{"engine", "rom"},
                 {"gravity", {{"g", s.gravity.g}, {"N", s.gravity.N}}},
                 {"status", "ok"},
                 {"ip", {{"depth", s.ip.depth}, {"Q_T_end", curve.back().Q_T()}, {"Q_S_max", curve.back().Q_S()}}}};
      nlohmann::json pts = nlohmann::json::array();
      for (const auto& f : curve) pts.push_back({{"z", f.z}, {"Q_T", f.Q_T()}, {"Q_S", f.Q_S()}, {"q_c", f.q_c}});
      summary["ip"]["curve"] = pts;
      files.push_back({"ip.csv", IpCsv(curve, s.gravity.N)});
      std::ostringstream r;
      r << "initial penetration to " << Sig4(s.ip.depth) << " m at N = " << Sig4(s.gravity.N) << ":\n";
      for (size_t i = 16; i < curve.size(); i += 17)
        r << "  z = " << Sig4(curve[i].z) << " m   Q_T = " << Sig4(curve[i].Q_T()) << " N   Q_S = " << Sig4(curve[i].Q_S())
          << " N   q_c = " << Sig4(curve[i].q_c) << " Pa\n";
      // Table 2 expectation: the same scene at 1 g, scaled by N
      Scene earth = s;
      earth.gravity = GravityFromN(1.0);
      rom::PenetrationForces e = rom::PenetrationAt(earth, s.ip.depth);
      const auto& end = curve.back();
      char line[256];
      std::snprintf(line, sizeof line,
                    "at %.4g m: Q_T = %.4g N (1 g x N: %.4g N, %+.4g%%), Q_S = %.4g N (1 g x N: %.4g N, %+.4g%%)\n",
                    s.ip.depth, end.Q_T(), e.Q_T() * s.gravity.N, 100 * (end.Q_T() / (e.Q_T() * s.gravity.N) - 1),
                    end.Q_S(), e.Q_S() * s.gravity.N, 100 * (end.Q_S() / (e.Q_S() * s.gravity.N) - 1));
      r << line;
      summary["ip"]["Q_T_end_scaled_from_1g"] = e.Q_T() * s.gravity.N;
      summary["ip"]["Q_S_max_scaled_from_1g"] = e.Q_S() * s.gravity.N;
      report = r.str();
    } else {
      rom::CycleOptions opt;
      std::ostringstream ts;
      rom::CycleRecorder rec;
      if (!args->out.empty()) {
        opt.record_interval = args->record_interval;
        ts << kTimeSeriesHeader;
        rec = [&ts](const CycleSample& x) {
          ts << FormatValue(x.t) << ',' << x.cycle << ',' << StageName(x.stage) << ',' << FormatValue(x.ER_S) << ','
             << FormatValue(x.ER_T) << ',' << FormatValue(x.v_S) << ',' << FormatValue(x.v_T) << ','
             << FormatValue(x.z_tip) << ',' << FormatValue(x.z_shaft) << ',' << FormatValue(x.F_S_r) << ','
             << FormatValue(x.F_Tcyl_r) << ',' << FormatValue(x.Q_T) << ',' << FormatValue(x.Q_S) << ','
             << FormatValue(x.F_x) << ',' << FormatValue(x.W_tot) << '\n';
        };
      }
      RunSummary r = rom::RunCycles(s, opt, rec);
      summary = ToJson(r);
      if (!args->out.empty()) files.push_back({"timeseries.csv", ts.str()});
      report = StageTable(r) + "\n" + WorksText(r) + "IP: Q_T_end = " + Sig4(r.ip.Q_T_end) +
               " N, Q_S_max = " + Sig4(r.ip.Q_S_max) + " N; F_S,r,peak = " + Sig4(r.F_S_r_peak) +
               " N, F_S,r,target = " + Sig4(r.F_S_r_target) + " N, F_Tcyl,r,target = " + Sig4(r.F_Tcyl_r_target) +
               " N\n" + "advance per cycle " + Sig4(100 * r.advance_per_cycle) + " cm, depth reached " +
               Sig4(r.depth_reached) + " m, status " + RunStatusName(r.status) +
               (r.message.empty() ? "" : " (" + r.message + ")") + ", wall time " + Sig4(r.solver.wall_time_s * 1e3) +
               " ms\n";
      // stage boundaries for the time-series figures: every stage start, named while they stay legible
      const bool name_all = r.stages.size() <= 18;
      for (const auto& st : r.stages)
        markers.push_back({st.t_start, name_all || st.cycle == 1 ? std::string(StageName(st.stage)) : std::string()});
    }
    if (!s.gravity.body.empty()) summary["gravity"]["body"] = s.gravity.body;

    if (!args->out.empty()) {
      EnsureDirectory(args->out);
      WriteFileAtomic(args->out + "/scene.toml", SceneToToml(loaded));
      for (const auto& f : files) WriteFileAtomic(args->out + "/" + f.name, f.content);
      WriteFileAtomic(args->out + "/summary.json", summary.dump(2) + "\n");
      if (!args->no_plots) {
        std::string why;
        bool ok = true;
        if (args->stage == "ip") {
          ok = Plot(args->out, {"ip_forces", "Initial penetration at N = " + FormatValue(s.gravity.N), "Q [N]",
                                "depth [m]", {{"Q_T", "ip.csv", "2:1"}, {"Q_S", "ip.csv", "3:1"}}, false, false,
                                "set yrange [*:*] reverse"}, &why);
        } else if (args->stage == "cycle") {
          const std::string stages = TimeMarkerCommands(markers);
          ok = Plot(args->out, {"forces", "Characteristic forces (cf. Fig. 4a)", "t [s]", "force [N]",
                                {{"F_S,r", "timeseries.csv", "1:10"}, {"F_Tcyl,r", "timeseries.csv", "1:11"},
                                 {"Q_T", "timeseries.csv", "1:12"}}, false, false, stages}, &why) &&
               Plot(args->out, {"displacements", "Tip and shaft depth (cf. Fig. 4b)", "t [s]", "depth [m]",
                                {{"cone point", "timeseries.csv", "1:8"}, {"shaft bottom", "timeseries.csv", "1:9"}},
                                false, false, stages}, &why) &&
               Plot(args->out, {"expansion", "Expansion ratios (cf. Fig. 4c)", "t [s]", "ER [-]",
                                {{"ER_S", "timeseries.csv", "1:4"}, {"ER_T", "timeseries.csv", "1:5"}}, false, false,
                                stages}, &why);
        }
        if (!ok) std::fprintf(stderr, "burrow: warning: figures skipped: %s\n", why.c_str());
      }
    }
    if (!args->json.empty()) WriteJson(summary, args->json);
    if (quiet) return;
    if (args->stage == "inputs") {
      PrintInputs(loaded, params, args->sets);
      PrintGravityAndSoil(s);
    } else {
      std::printf("scene %s at N = %.4g (g = %.4g m/s2)\n%s\n\n%s", loaded.path.c_str(), s.gravity.N, s.gravity.g,
                  ParamsLine(params).c_str(), report.c_str());
    }
  });
}

}  // namespace burrow::cli
