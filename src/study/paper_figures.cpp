// The data of `burrow paper`'s figures (Wang et al. 2024, Figs. 5-7, 9, 12, 14 and the Table 2
// scaling): the CSV files, from the levels' runs and curves and from the published dataset, and the
// figure specs that plot them (docs/paper.md lists the files).
#include "study/paper_figures.h"

#include <array>
#include <cmath>
#include <optional>
#include <sstream>

#include "calibration/quantities.h"
#include "common/error.h"
#include "common/output.h"
#include "common/scaling.h"
#include "study/comparison.h"

namespace burrow::study {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A CSV field: the round-trip number, or empty (gnuplot's and most readers' missing value).
std::string Csv(double v) { return std::isfinite(v) ? FormatValue(v) : ""; }

/// The most specific published statement of `quantity` at N: value, range or bound, as [mid, lo, hi].
std::optional<std::array<double, 3>> PublishedSpan(const Dataset& ds, const std::string& quantity, double N) {
  for (const auto* o : FindSorted(ds, quantity, N)) {
    if (o->kind == Observation::Kind::Value) return std::array<double, 3>{o->value, o->value, o->value};
    if (o->kind == Observation::Kind::Range)
      return std::array<double, 3>{0.5 * (o->lo + o->hi), o->lo, o->hi};
  }
  return std::nullopt;
}

}  // namespace

std::string TimeseriesHeader() {
  return "level,N,t_s,cycle,stage,ER_S,ER_T,v_S_m_s,v_T_m_s,z_tip_m,z_shaft_m,x_TO_m,F_S_r_N,F_Tcyl_r_N,Q_T_N,Q_S_N,"
         "F_x_N,W_tot_J\n";
}

std::string SampleRow(int level, double N, const CycleSample& x) {
  std::ostringstream s;
  s << level << ',' << FormatValue(N) << ',' << FormatValue(x.t) << ',' << x.cycle << ',' << StageName(x.stage) << ','
    << FormatValue(x.ER_S) << ',' << FormatValue(x.ER_T) << ',' << FormatValue(x.v_S) << ',' << FormatValue(x.v_T)
    << ',' << FormatValue(x.z_tip) << ',' << FormatValue(x.z_shaft) << ',' << FormatValue(x.x_TO) << ','
    << FormatValue(x.F_S_r) << ',' << FormatValue(x.F_Tcyl_r) << ',' << FormatValue(x.Q_T) << ','
    << FormatValue(x.Q_S) << ',' << FormatValue(x.F_x) << ',' << FormatValue(x.W_tot) << '\n';
  return s.str();
}

/// One row per gravity: every number the figures of the levels use, raw and Table 2-normalised.
std::string LevelsCsv(const std::vector<PaperLevel>& levels) {
  std::ostringstream csv;
  csv << "level,N,N_label,status,cycles_completed,Q_T_ip_end_N,Q_S_ip_end_N,F_S_r_peak_N,F_S_r_target_N,"
         "F_Tcyl_r_target_N,se_end,ER_S_after_SE,v_S_r_mean_SE_m_s,tpo_end,tpo_advance_m,tpo_duration_s,"
         "ER_S_after_TPO,v_S_r_mean_TPO_m_s,tae_end,ER_T_after_TAE,advance_per_cycle_m,W_SE_J,W_TP_J,W_TO_J,"
         "W_TAE_J,W_SC_J,W_SR_J,W_TAC_J,W_tot_J,W_other_J,share_TO,share_SE,share_other,efficiency_cm_per_J,"
         "Q_T_ip_end_over_N,Q_S_ip_end_over_N,F_S_r_target_over_N,v_S_r_mean_SE_over_sqrtN,"
         "v_S_r_mean_TPO_over_sqrtN,W_tot_over_N,efficiency_times_N,wall_time_s\n";
  for (size_t i = 0; i < levels.size(); ++i) {
    const PaperLevel& L = levels[i];
    std::string why;
    auto num = [&](const std::string& key) { return ModelNumber(L, key, &why).value_or(kNaN); };
    auto cat = [&](const std::string& key) { return ModelLabel(L, key, &why).value_or(""); };
    auto scaled = [&](const std::string& key) {  // Table 2-normalised to 1 g
      return ScaleQuantity(num(key), *calibration::ObservableNamed(key).dimension, L.N, 1.0);
    };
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
        << ',' << Csv(num("efficiency")) << ',' << Csv(scaled("Q_T_ip_end")) << ','
        << Csv(scaled("Q_S_ip_end")) << ',' << Csv(scaled("F_S_r_target")) << ','
        << Csv(scaled("v_S_r_mean_SE")) << ','
        << Csv(scaled("v_S_r_mean_TPO")) << ',' << Csv(scaled("W_tot"))
        << ',' << Csv(scaled("efficiency")) << ',' << Csv(L.run.solver.wall_time_s) << '\n';
  }
  return csv.str();
}

/// Figs. 5 and 6: Q_T and Q_S against depth at every gravity, raw and divided by N (wide format).
std::string IpCsv(const std::vector<PaperLevel>& levels) {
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
std::string AnchorCsv(const std::vector<PaperLevel>& levels) {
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
std::string TpoCsv(const std::vector<PaperLevel>& levels) {
  std::ostringstream csv;
  csv << "level,N,t_s,tip_advance_cm,ER_S,v_S_m_s\n";
  for (size_t i = 0; i < levels.size(); ++i) {
    const PaperLevel& L = levels[i];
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
std::string PublishedCsv(const Dataset& ds, const std::string& quantity) {
  const Dimension d = *calibration::ObservableNamed(quantity).dimension;
  std::ostringstream csv;
  csv << "N," << quantity << ',' << quantity << "_scaled\n";
  for (const auto* o : FindAll(ds, quantity))
    if (o->kind == Observation::Kind::Value && o->N.size() == 1)
      csv << FormatValue(o->N[0]) << ',' << FormatValue(o->value) << ','
          << FormatValue(ScaleQuantity(o->value, d, o->N[0], 1.0)) << '\n';
  return csv.str();
}

/// Fig. 7 overlay: the published target forces at the published ER_S after SE (range as x error bars).
std::string PublishedFig7Csv(const Dataset& ds, const std::vector<PaperLevel>& levels) {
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
std::string PublishedFig9Csv(const Dataset& ds, const std::vector<PaperLevel>& levels) {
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
std::string PublishedFig12Csv(const Dataset& ds, const std::vector<PaperLevel>& levels) {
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

std::vector<PlotSpec> Figures(const std::vector<PaperLevel>& levels) {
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

  // one colour per gravity: the model's curve and the published end of TPO at that gravity alike
  static const char* kGravityColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                                          "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  auto colour = [](size_t i) { return std::string(kGravityColours[i % std::size(kGravityColours)]); };
  std::vector<PlotSeries> fig9;
  for (size_t i = 0; i < levels.size(); ++i)
    fig9.push_back({"N = " + levels[i].label, "fig9_tpo.csv",
                    "(column(\"level\") == " + std::to_string(i) + " ? column(\"tip_advance_cm\") : 1/0):" +
                        col("ER_S"),
                    "lines lc rgb '" + colour(i) + "'"});
  // published points that coincide (the same advance and ER_S at several gravities) nest as open
  // squares of three sizes
  for (size_t i = 0; i < levels.size(); ++i)
    fig9.push_back({"", "published_fig9.csv",
                    "(abs(column(\"N\") - " + FormatValue(levels[i].N) + ") < 0.02 * " + FormatValue(levels[i].N) +
                        " ? column(\"tpo_advance_cm\") : 1/0):" + col("ER_S_after_TPO"),
                    "points pt 4 ps " + FormatValue(3.0 - 0.8 * static_cast<double>(i % 3)) + " lc rgb '" + colour(i) + "'"});
  figs.push_back({"fig9_tpo_ER_S", "Shaft expansion during tip penetration with oscillation (cf. Fig. 9)",
                  "tip advance [cm]", "ER_S [-]", fig9, false, false,
                  "set key right bottom\nset xrange [0:*]\nset offsets 0, graph 0.08, graph 0.05, 0\n"
                  "set yrange [0:*]\n"
                  "# the key: lines are the model, squares the published end of TPO, colours the gravity\n"
                  "set key title 'model (lines); published end of TPO (squares)'\n"});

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

}  // namespace burrow::study
