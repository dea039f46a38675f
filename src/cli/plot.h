// Figures with gnuplot (Debian package gnuplot-nox, installed by scripts/install-deps.sh).
// Each figure is a gnuplot script next to its CSV data in the output folder, rendered to PNG and
// SVG; the script stays, so a user can restyle and re-render a figure.
#pragma once

#include <string>
#include <vector>

#include "study/figure.h"

namespace burrow::cli {

// the figure data types live with the studies that build figures
using study::PlotSeries;
using study::PlotSpec;

/// A boundary on the time axis: where a stage starts, and its name.
struct TimeMarker {
  double t = 0.0;     ///< [s] on the figure's x axis
  std::string label;  ///< written along the line ("" for a line without a label)
};

/// gnuplot commands for PlotSpec::extra: a dashed vertical line at each marker, its label written
/// upwards along it at the top of the graph; the key moves outside, right of the graph, to leave
/// the labels room.
std::string TimeMarkerCommands(const std::vector<TimeMarker>& markers);

/// Writes DIR/NAME.gp and renders DIR/NAME.png and DIR/NAME.svg. Returns false (and the reason in
/// *why) when gnuplot is missing or fails; figures are a convenience, never a reason to fail a run.
bool Plot(const std::string& dir, const PlotSpec& spec, std::string* why = nullptr);

}  // namespace burrow::cli
