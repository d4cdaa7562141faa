// A plot of the Dulmage-Mendelsohn decomposition: the incidence matrix with rows (equations)
// and columns (unknowns) in DM order, as SVG text written by hand (no dependency).
//
// The under-determined part is shaded at the top left, each Hall component of the
// just-determined part is a square on the diagonal, the over-determined part is shaded at the
// bottom right; a dot is an incidence (filled: the matched unknown of the equation), and the
// faults are marked in extra columns at the right. Names label the axes up to `max_labels`
// rows or columns. Matrices larger than `max_cells` are drawn binned: one square per
// bin x bin block of entries, darker with more entries, so a 10^5-equation model gives a file
// of bounded size.
#pragma once

#include <string>

#include "fdi/structure/dulmage_mendelsohn.h"
#include "fdi/structure/structural_model.h"

namespace fdi {

struct DmPlotOptions {
  std::string title;       // default: "<model name>: Dulmage-Mendelsohn decomposition"
  int max_labels = 80;     // axes are labelled with names up to this many rows / columns
  int max_cells = 400;     // larger matrices are binned to at most this many cells per side
  bool faults = true;      // fault columns at the right
};

// `dm` must be the decomposition of `model` (all equations, dulmage_mendelsohn(model)) or of
// a subset of its equations.
std::string dm_svg(const StructuralModel& model, const DmDecomposition& dm, const DmPlotOptions& options = {});

}  // namespace fdi
