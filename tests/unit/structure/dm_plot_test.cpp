// The SVG of the DM decomposition: one dot per incidence, one mark per fault entry, names
// escaped for XML, labels only for small matrices, bounded size (binned) for large ones.
#include <gtest/gtest.h>

#include <random>

#include "brute_force.h"
#include "fdi/structure/dm_plot.h"
#include "fdi/structure/dulmage_mendelsohn.h"

namespace fdi {
namespace {

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(DmPlot, SmallModel) {
  std::mt19937_64 g(3);
  StructuralModel m = test::random_structure(g, 12, 10, 3, 3);
  const Index x = m.add_variable("x<&>\"'", VariableKind::unknown);
  m.add_equation("e<&>", {x, m.unknowns()[0]});
  const DmDecomposition d = dulmage_mendelsohn(m);
  const std::string svg = dm_svg(m, d);
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  EXPECT_EQ(count(svg, "<circle"), static_cast<std::size_t>(m.num_unknown_entries()));
  std::size_t faults = 0;
  for (Index e = 0; e < m.num_equations(); ++e) faults += m.faults_of(e).size();
  EXPECT_EQ(count(svg, "fill=\"#de2d26\"/>"), faults);
  EXPECT_NE(svg.find("x&lt;&amp;&gt;&quot;&apos;"), std::string::npos);
  EXPECT_NE(svg.find(">e&lt;&amp;&gt;</text>"), std::string::npos);
  EXPECT_EQ(svg.find("e<&>"), std::string::npos);
  EXPECT_EQ(count(svg, "stroke=\"#3182bd\""), d.hall.size());  // one square per Hall component
  EXPECT_NE(svg.find("redundancy " + std::to_string(d.redundancy)), std::string::npos);
}

TEST(DmPlot, LargeModelIsBinned) {
  std::mt19937_64 g(4);
  const StructuralModel m = test::random_structure(g, 20000, 19000, 3);
  const std::string svg = dm_svg(m, dulmage_mendelsohn(m));
  EXPECT_NE(svg.find("(binned 50 x 50)"), std::string::npos);
  EXPECT_LT(svg.size(), 8u << 20);
  EXPECT_EQ(count(svg, "<circle"), 0u);
  EXPECT_EQ(count(svg, "<text transform"), 0u);  // no labels
}

}  // namespace
}  // namespace fdi
