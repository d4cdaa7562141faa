// Writes the hand-built vehicle bank of tests/unit/evaluation/hand_designs.h as a design file
// (continuous time, no thresholds): the stand-in for `fdi design`/`fdi select` in the CLI
// pipeline test. Usage: fdi_test_vehicle_design MODEL.toml OUT.json
#include <cstdio>

#include "fdi/export/design_file.h"
#include "hand_designs.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s MODEL.toml OUT.json\n", argv[0]);
    return 2;
  }
  const fdi::Model model = fdi::Model::load(argv[1]);
  fdi::write_design(fdi::test::vehicle_design(model), argv[2]);
  return 0;
}
