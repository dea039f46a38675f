#include "cli/plot.h"

#include <cstdlib>
#include <sstream>

#include "common/error.h"
#include "common/output.h"

namespace burrow::cli {
namespace {

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) out += (ch == '"' ? std::string("\\\"") : std::string(1, ch));
  return out + "\"";
}

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char ch : s) out += (ch == '\'' ? std::string("'\\''") : std::string(1, ch));
  return out + "'";
}

}  // namespace

std::string TimeMarkerCommands(const std::vector<TimeMarker>& markers) {
  std::ostringstream gp;
  if (!markers.empty()) gp << "set key outside right top\n";  // the labels take the top of the graph
  for (const auto& m : markers) {
    const std::string t = FormatValue(m.t);
    gp << "set arrow from first " << t << ", graph 0 to first " << t << ", graph 1 nohead dt 2 lw 1 lc rgb 'gray50' back\n";
    if (!m.label.empty())
      gp << "set label " << Quote(m.label) << " at first " << t << ", graph 0.99 rotate by 90 right offset 0.6,0 "
         << "font 'sans,8' tc rgb 'gray30' back\n";
  }
  return gp.str();
}

bool Plot(const std::string& dir, const PlotSpec& spec, std::string* why) {
  std::ostringstream gp;
  gp << "# " << spec.title << " (burrow; render with: gnuplot " << spec.name << ".gp)\n"
     << "set datafile separator ','\nset key autotitle columnhead\nset grid\nset key left top\n"
     << "set title " << Quote(spec.title) << "\nset xlabel " << Quote(spec.xlabel) << "\nset ylabel "
     << Quote(spec.ylabel) << "\n";
  if (spec.logx) gp << "set logscale x\n";
  if (spec.logy) gp << "set logscale y\n";
  gp << spec.extra << "\n";
  std::ostringstream plot;
  plot << "plot ";
  for (size_t i = 0; i < spec.series.size(); ++i) {
    const auto& s = spec.series[i];
    plot << (i ? ", \\\n     " : "") << Quote(s.csv) << " using " << s.using_expr << " " << s.filter << " with "
         << s.style << (s.style.rfind("labels", 0) == 0 ? "" : " lw 2")  // text labels take no line width
         << (s.title.empty() ? " notitle" : " title " + Quote(s.title));
  }
  const char* text = spec.enhanced ? "enhanced" : "noenhanced";
  gp << "set terminal pngcairo " << text << " size 900,600 font 'sans,11'\nset output " << Quote(spec.name + ".png") << "\n"
     << plot.str() << "\n"
     << "set terminal svg " << text << " size 900,600 dynamic font 'sans,11'\nset output " << Quote(spec.name + ".svg") << "\n"
     << "replot\nunset output\n";
  WriteFileAtomic(dir + "/" + spec.name + ".gp", gp.str());
  std::string cmd = "cd " + ShellQuote(dir) + " && gnuplot " + ShellQuote(spec.name + ".gp") + " 2>" +
                    ShellQuote(spec.name + ".gnuplot.log");
  int rc = std::system(cmd.c_str());
  if (rc != 0) {
    if (why) *why = "gnuplot failed or is missing (see " + dir + "/" + spec.name + ".gnuplot.log)";
    return false;
  }
  std::string log = dir + "/" + spec.name + ".gnuplot.log";
  std::remove(log.c_str());
  return true;
}

}  // namespace burrow::cli
