// fdi plot REPLAY.csv [--scenario SCEN.toml] -o plot.svg [--png plot.png]: the residuals of a
// replay (the -o output of fdi replay) with their thresholds, the scenario's fault intervals
// shaded; fdi plot DESIGN.json -o matrices.svg: heatmaps of the signature and isolation
// matrices. SVG written by hand; PNG through rsvg-convert, inkscape or ImageMagick when one works.
#include <cstdio>
#include <sstream>

#include "cli.h"
#include "fdi/evaluation/plot.h"

namespace fdi::cli {
namespace {

struct Args {
  std::string input, scenario, out, png, title, columns;
  double width = 960, panel_height = 150;
};

void run(const Args& a) {
  PlotOptions opt;
  opt.title = a.title;
  opt.width = a.width;
  opt.panel_height = a.panel_height;
  std::stringstream ss(a.columns);
  for (std::string c; std::getline(ss, c, ',');)
    if (!c.empty()) opt.columns.push_back(c);
  const bool design = a.input.size() >= 5 && a.input.compare(a.input.size() - 5, 5, ".json") == 0;
  std::string svg;
  if (design) {
    if (!a.scenario.empty()) throw UsageError("plot: --scenario is for a replay trace, not a design");
    svg = matrices_svg(read_design(a.input), opt);
  } else {
    const Log trace = read_log(a.input);
    std::vector<ScenarioFault> faults;
    if (!a.scenario.empty()) faults = load_scenario(a.scenario).faults;
    svg = residual_plot_svg(trace, faults, opt);
  }
  write_file_atomic(a.out, svg);
  commit_pending_outputs();  // the converter reads the SVG from its file
  std::printf("wrote %s\n", a.out.c_str());
  if (!a.png.empty()) {
    const std::string tool = svg_to_png(a.out, a.png);
    if (tool.empty())
      throw NumericalFailure("no SVG to PNG converter worked (rsvg-convert, inkscape, convert); the SVG is " + a.out);
    std::printf("wrote %s (%s)\n", a.png.c_str(), tool.c_str());
  }
}

void add_plot(CLI::App& app) {
  auto* cmd = app.add_subcommand("plot", "SVG plots: residuals of a replay with thresholds and faults, or a design's matrices");
  auto a = std::make_shared<Args>();
  cmd->add_option("INPUT", a->input, "replay trace (CSV, fdi replay -o) or design file (.json)")->required();
  cmd->add_option("-o,--output", a->out, "SVG file to write")->required();
  cmd->add_option("--scenario", a->scenario, "scenario whose fault intervals are shaded (and profiles overlaid)");
  cmd->add_option("--png", a->png, "also write a PNG (needs rsvg-convert, inkscape or ImageMagick)");
  cmd->add_option("--columns", a->columns, "trace columns to plot, comma-separated (default: every J_<row>)");
  cmd->add_option("--title", a->title, "title");
  cmd->add_option("--width", a->width, "width in pixels (default 960)");
  cmd->add_option("--panel-height", a->panel_height, "height of a panel in pixels (default 150)");
  cmd->callback([a] { run(*a); });
}
const bool registered = register_command(90, add_plot);

}  // namespace
}  // namespace fdi::cli
