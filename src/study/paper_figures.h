// The data of `burrow paper`'s figures: CSV files from the levels' runs and curves and from the
// published dataset, and the figure specs that plot them (docs/paper.md, "Output folder" and
// "Figures"). Every CSV starts with a header line; a number that does not exist is an empty field.
#pragma once

#include <string>
#include <vector>

#include "common/dataset.h"
#include "rom/cycle.h"
#include "study/figure.h"
#include "study/paper_level.h"

namespace burrow::study {

/// The header line of timeseries.csv.
std::string TimeseriesHeader();
/// One row of timeseries.csv: level index, its N and the sample.
std::string SampleRow(int level, double N, const CycleSample& x);

/// levels.csv: one row per gravity, every number the figures use, raw and Table 2-normalised.
std::string LevelsCsv(const std::vector<PaperLevel>& levels);
/// fig5_6_ip.csv: Q_T and Q_S against depth at every gravity, raw and / N (wide format).
std::string IpCsv(const std::vector<PaperLevel>& levels);
/// fig7_anchor.csv: the quasi-static shaft force against ER_S after IP, raw and / N.
std::string AnchorCsv(const std::vector<PaperLevel>& levels);
/// fig9_tpo.csv: ER_S against tip advance in the first TPO, ending at the stage's end values.
std::string TpoCsv(const std::vector<PaperLevel>& levels);

/// published_<quantity>.csv: the single-gravity published values of an observable with a Table 2
/// dimension: N, value, value scaled to 1 g.
std::string PublishedCsv(const Dataset& ds, const std::string& quantity);
/// published_fig7.csv: the published target forces at the published ER_S after SE.
std::string PublishedFig7Csv(const Dataset& ds, const std::vector<PaperLevel>& levels);
/// published_fig9.csv: published ER_S at the end of TPO against the published TPO advance.
std::string PublishedFig9Csv(const Dataset& ds, const std::vector<PaperLevel>& levels);
/// published_fig12.csv: the published work-share ranges at each gravity's bar position.
std::string PublishedFig12Csv(const Dataset& ds, const std::vector<PaperLevel>& levels);

/// The figure specs (Figs. 5-7, 9, 12, 14a/b, the Table 2 scaling), reading the CSVs above.
std::vector<PlotSpec> Figures(const std::vector<PaperLevel>& levels);

}  // namespace burrow::study
