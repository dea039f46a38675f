// A figure as data: series of CSV columns with their gnuplot `using` expressions and styles. The
// study builds these next to the CSV files they read; the command line renders them (cli/plot.h).
#pragma once

#include <string>
#include <vector>

namespace burrow::study {

struct PlotSeries {
  std::string title;             ///< legend entry
  std::string csv;               ///< CSV file (in the output folder), header line first
  std::string using_expr;        ///< gnuplot "using" expression, e.g. "1:2" or "($1*100):3"
  std::string style = "lines";   ///< "lines", "points", "linespoints", "boxes", ...
  std::string filter;            ///< optional: "every" or condition suffix appended verbatim
};

struct PlotSpec {
  std::string name;    ///< file name without extension
  std::string title, xlabel, ylabel;
  std::vector<PlotSeries> series;
  bool logx = false, logy = false;
  std::string extra;   ///< more gnuplot commands before plotting
  bool enhanced = false;  ///< gnuplot enhanced text (W_{TO} subscripts); off: names print literally
};

/// A file of a study's output: its name in the output folder and its whole content. The caller
/// writes it.
struct OutputFile {
  std::string name, content;
};

}  // namespace burrow::study
