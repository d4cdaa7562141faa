// The structure file (TOML, format = "fdi-structure/1", CONTRACTS.md section 8; specified in
// docs/structure_file.md), and reading a structural model from either kind of file.
//
//     format   = "fdi-structure/1"
//     name     = "small example"
//     unknowns = ["x1", "x2", "x3"]
//     known    = ["u", "y1", "y2"]
//     faults   = ["f1", "f2"]
//     [equations]                 # equation name = the variables that appear in it
//     e1 = ["x1", "u", "f1"]
//     [differential]              # derivative = d/dt integral: [derivative, integral]
//     e6 = ["dx1", "x1"]
//
// Rules (each violation is an fdi::InputError naming the file and the key, 1-based indices:
// `equations.e1[2]` is the second variable of e1):
// - `format` is required; `name` defaults to the file name without directory and extension;
//   optional `description` (a string) and `sensors` (unknowns that could be measured, for
//   sensor placement; default every unknown that is not a derivative variable).
// - A variable is declared once, in one of unknowns / known / faults. Names are non-empty
//   strings without control characters.
// - Every variable of an equation must be declared, except derivative variables of
//   [differential], which are unknowns declared by their constraint. An equation lists each
//   variable once and at least one variable.
// - A differential constraint is [derivative, integral]: the derivative an unknown (declared or
//   not), the integral an unknown or known signal (or another constraint's derivative).
// - Equation names are unique over [equations] and [differential]; equations keep file order.
// - Unknown keys are errors (with a suggestion), as in the model file.
// Faults that enter several equations get an equation of their own (structural_model.h,
// split_faults) unless StructureFileOptions::split_faults is false.
#pragma once

#include <string>
#include <string_view>

#include "fdi/structure/model_structure.h"
#include "fdi/structure/structural_model.h"

namespace fdi {

struct StructureFileOptions {
  bool split_faults = true;  // see structural_model.h
};

// Reads a structure file. Throws InputError (also when the file cannot be read).
StructuralModel load_structure(const std::string& path, const StructureFileOptions& options = {});
// Parses structure-file text; `file_label` names it in messages (and gives the default name).
StructuralModel parse_structure(std::string_view toml, const std::string& file_label,
                                const StructureFileOptions& options = {});

// Either kind of file, told apart by its `format`: "fdi-structure/1" (load_structure) or
// "fdi-model/1" (Model::load, then model_structure()). For a model file, `linear` receives the
// model structure with its links to the state-space model (states, outputs, fault columns);
// it is left empty for a structure file.
struct AnyStructure {
  StructuralModel model;
  bool from_model_file = false;
  ModelStructure linear;  // filled when from_model_file
};
AnyStructure load_any_structure(const std::string& path, const StructureFileOptions& file_options = {},
                                const ModelStructureOptions& model_options = {});

}  // namespace fdi
