// A document with residual generators and an "arr" section for the runner tests: the
// three-sensor design (data/three_sensors.json) with two relations of its plant added.
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "fdi/runtime/arr_unit.h"
#include "file_text.h"

namespace fdi::runtime::test {

inline const std::string kDesign = FDI_SOURCE_DIR "/tests/unit/runtime/data/three_sensors.json";

// Two relations of the three-sensor plant (y1 = u + f3 + f1, y2 = 2 (u + f3) + f2), discrete,
// order 1: ra = y2 - 2 u (sees f2, f3), rb = y1 - u (sees f1, f3), bounds 0.1.
inline ArrDesign three_sensor_relations(std::vector<std::string> layout) {
  ArrDesign d;
  d.name = "three sensors ARR";
  d.domain = "discrete";
  d.sample_time = 0.01;
  d.order = 1;
  d.signals = {"y1", "y2", "u"};
  d.layout = std::move(layout);
  d.faults = {"f1", "f2", "f3"};
  d.parametric = {0, 0, 0};
  d.vertices = 1;
  d.skip_samples = 1;
  // terms: o * 3 + s, o = 0 the previous sample, o = 1 the current one
  d.relations.push_back({"ra", "y2 - 2 u", true, {0, 0, 0, 0, 1, -2}, kArrBoundVertex, {0, 0, 0, 0, 0, 0}, 0, {}, {}, 0.1,
                         {0, 1, 1}, {0, 1, 2}});
  d.relations.push_back({"rb", "y1 - u", true, {0, 0, 0, 1, 0, -1}, kArrBoundVertex, {0, 0, 0, 0, 0, 0}, 0, {}, {}, 0.1,
                         {1, 0, 1}, {1, 0, 1}});
  validate(d);
  return d;
}

// The three-sensor design with the "arr" section added.
inline std::string combined_document() {
  std::string text = file_text(kDesign);
  const std::size_t end = text.rfind('}');
  return text.substr(0, end) + ",\n  \"arr\": " + arr_to_json(three_sensor_relations({"y1", "y2", "u"})) + "\n}\n";
}

inline void fill(double* s, int k) {
  const double u = std::sin(0.01 * k), f1 = (k >= 300 && k < 500) ? 0.5 : 0.0, f3 = (k >= 800 && k < 900) ? 0.3 : 0.0;
  s[0] = u + f3 + f1;
  s[1] = 2 * (u + f3);
  s[2] = u;
  if (k % 97 == 0) s[1] = std::numeric_limits<double>::quiet_NaN();
}

}  // namespace fdi::runtime::test
