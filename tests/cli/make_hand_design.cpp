// Writes a hand-built design of tests/unit/evaluation/hand_designs.h as a design file
// (continuous time, no thresholds): the stand-in for `fdi design` / `fdi select` /
// `fdi reconstruct` in the CLI pipeline tests.
// Usage: fdi_test_hand_design vehicle|pendulum MODEL.toml OUT.json
#include <cstdio>
#include <string>

#include "fdi/export/design_file.h"
#include "hand_designs.h"

int main(int argc, char** argv) {
  const std::string kind = argc == 4 ? argv[1] : "";
  if (kind != "vehicle" && kind != "pendulum") {
    std::fprintf(stderr, "usage: %s vehicle|pendulum MODEL.toml OUT.json\n", argv[0]);
    return 2;
  }
  const fdi::Model model = fdi::Model::load(argv[2]);
  fdi::write_design(kind == "vehicle" ? fdi::test::vehicle_design(model) : fdi::test::pendulum_design(model), argv[3]);
  return 0;
}
