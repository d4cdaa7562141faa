// Plots: the SVG has a panel per row with its threshold and the fault intervals, the heatmaps
// one cell per matrix entry with the right fill; a PNG comes out when a converter works.
#include "fdi/evaluation/plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "fdi/evaluation/replay.h"

namespace fdi {
namespace {

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

Log trace() {
  Log l;
  l.file = "trace.csv";
  l.names = {"r1", "J_r1", "threshold_r1", "J_r2", "threshold_r2", "obs.f1"};
  const Index N = 3000;  // more samples than pixels: decimated
  l.time = Vector::LinSpaced(N, 0.0, 30.0);
  l.values.resize(N, 6);
  for (Index k = 0; k < N; ++k) {
    const double t = l.time(k);
    const double f = t >= 10 && t <= 12 ? 1.0 : 0.0;
    l.values.row(k) << f, f + 0.01 * std::sin(t), 0.5, 0.1, std::nan(""), 0.9 * f;
  }
  return l;
}

TEST(Plot, ResidualPanelsThresholdsAndFaults) {
  ScenarioFault f;
  f.name = "f1";
  f.start = 10;
  f.end = 12;
  f.size = 1;
  const std::string svg = residual_plot_svg(trace(), {f});
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_EQ(count(svg, ">J_r1</text>"), 1u);
  EXPECT_EQ(count(svg, ">J_r2</text>"), 1u);
  EXPECT_EQ(count(svg, "stroke-dasharray"), 1u);  // r2 has no threshold
  EXPECT_EQ(count(svg, ">f1</text>"), 1u);        // the interval is named once
  EXPECT_EQ(count(svg, "fill-opacity=\"0.7\""), 2u);  // and shaded in both panels
  // Decimation: at most a few points per pixel column.
  // (The attribute by find, not std::regex: libstdc++'s regex executor recurses once per matched
  // character and overflows the stack on a long points list under ASan.)
  const std::string first = svg.substr(svg.find("<polyline"));
  const std::size_t open = first.find("points=\"");
  ASSERT_NE(open, std::string::npos);
  const std::size_t close = first.find('"', open + 8);
  ASSERT_NE(close, std::string::npos);
  EXPECT_LT(count(first.substr(open + 8, close - open - 8), ","), 3 * 960u);
  // An observer column gets the injected profile overlaid.
  PlotOptions o;
  o.columns = {"obs.f1"};
  o.title = "reconstruction";
  const std::string rec = residual_plot_svg(trace(), {f}, o);
  EXPECT_NE(rec.find("injected fault"), std::string::npos);
  // The estimate, the injected fault and the error band f +- 2 RMS(f_hat - f) (two dashed lines).
  EXPECT_EQ(count(rec, "<polyline"), 4u);
  EXPECT_EQ(count(rec, "stroke-dasharray=\"3,3\""), 2u);
  const Log tr = trace();
  double sum = 0.0;
  for (Index k = 0; k < tr.samples(); ++k) {
    const double e = tr.values(k, 5) - f.at(tr.time(k));
    sum += e * e;
  }
  char band[64];
  std::snprintf(band, sizeof band, "= \u00b1 %.4g<", 2.0 * std::sqrt(sum / static_cast<double>(tr.samples())));
  EXPECT_NE(rec.find(band), std::string::npos) << band;
  // By default an observer's row J_<obs.f> brings its raw estimate obs.f beside it.
  Log with_row = trace();
  with_row.names[3] = "J_obs.f1";
  const std::string def = residual_plot_svg(with_row, {f});
  EXPECT_EQ(count(def, ">obs.f1</text>"), 1u);
  EXPECT_EQ(count(residual_plot_svg(with_row, {}), ">obs.f1</text>"), 0u);  // no scenario: no truth to compare
  o.columns = {"nope"};
  EXPECT_THROW(residual_plot_svg(trace(), {f}, o), std::invalid_argument);
}

// The statistical rows' notes (issue 19): a design's chi2 / cusum / glr rows name their test after
// the J_<row> panel's name, with their parameters (chi2: N p degrees of freedom); other rows none.
TEST(Plot, StatisticalRowsNameTheirTest) {
  DesignSpec d;
  d.faults = {"f1"};
  const ResidualEvaluation kinds[] = {ResidualEvaluation::chi_square(10), ResidualEvaluation::cusum(0.5),
                                      ResidualEvaluation::glr(20), ResidualEvaluation::moving_rms(5)};
  for (int i = 0; i < 4; ++i) {
    ResidualGeneratorSpec g;
    g.name = "r" + std::to_string(i + 1);
    g.signature = {1};
    g.system = StateSpace::gain(Matrix::Ones(2, 1), 0.1);
    g.evaluation = kinds[i];
    d.generators.push_back(g);
  }
  const auto notes = statistic_notes(d);
  ASSERT_EQ(notes.size(), 3u);
  EXPECT_EQ(notes[0], std::make_pair(std::string("r1"), std::string("chi-square window sum |r|^2, 10 samples (20 dof)")));
  EXPECT_EQ(notes[1], std::make_pair(std::string("r2"), std::string("two-sided CUSUM max(g+, g-), nu 0.5")));
  EXPECT_EQ(notes[2], std::make_pair(std::string("r3"), std::string("GLR of a mean change, window 20")));
  PlotOptions o;
  o.row_notes = notes;
  const std::string svg = residual_plot_svg(trace(), {}, o);
  EXPECT_EQ(count(svg, ">J_r1<tspan font-weight=\"normal\" fill=\"#333\">: chi-square window sum |r|^2, 10 samples (20 dof)</tspan></text>"), 1u);
  EXPECT_EQ(count(svg, ">J_r2<tspan font-weight=\"normal\" fill=\"#333\">: two-sided CUSUM max(g+, g-), nu 0.5</tspan></text>"), 1u);
  EXPECT_EQ(count(svg, "threshold 0.5 (dashed)"), 1u);  // J_r1's threshold stays drawn
}

TEST(Plot, HeatmapsOfSignatureAndIsolationMatrices) {
  DesignSpec d;
  d.faults = {"f1", "f2", "f3"};
  for (int i = 0; i < 2; ++i) {
    ResidualGeneratorSpec g;
    g.name = "r" + std::to_string(i);
    g.signature = {1, i, 0};
    d.generators.push_back(g);
  }
  d.decision.isolation_matrix = {{1, 1, 0}, {0, 1, 0}, {0, 0, 1}};
  const std::string svg = matrices_svg(d);
  EXPECT_EQ(count(svg, "fill=\"#08519c\""), 3u + 4u);  // ones: 3 in the signatures, 4 in the isolation matrix
  EXPECT_EQ(count(svg, "fill=\"#f7fbff\""), 3u + 5u);
  EXPECT_NE(svg.find("isolation matrix"), std::string::npos);
}

TEST(Plot, PngWhenAConverterWorks) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string svg = (dir / "fdi_plot_test.svg").string(), png = (dir / "fdi_plot_test.png").string();
  std::ofstream(svg) << residual_plot_svg(trace(), {});
  const std::string tool = svg_to_png(svg, png);
  if (tool.empty()) {
    EXPECT_FALSE(std::filesystem::exists(png));
    GTEST_SKIP() << "no SVG to PNG converter works here";
  }
  std::ifstream f(png, std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG") << tool;
  std::filesystem::remove(svg);
  std::filesystem::remove(png);
}

}  // namespace
}  // namespace fdi
