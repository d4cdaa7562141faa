// A validated Design together with its flat C description (fdi_design_desc of fdi_runtime.h):
// what the evaluator runs. The names of each generator's inputs are mapped here, once, to
// indices into the signal list, so step() never looks a name up.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "fdi/runtime/arr_unit.h"
#include "fdi/runtime/design.h"
#include "fdi_runtime.h"

namespace fdi::runtime {

class CompiledDesign {
 public:
  // Validates (DesignError) and builds the description.
  explicit CompiledDesign(Design d);
  CompiledDesign(const CompiledDesign&) = delete;  // the description points into this object
  CompiledDesign& operator=(const CompiledDesign&) = delete;

  const Design& design() const noexcept { return design_; }
  const fdi_design_desc& desc() const noexcept { return desc_; }

 private:
  Design design_;
  std::vector<std::string> signal_names_;
  std::vector<const char*> signal_ptrs_, fault_ptrs_;
  std::vector<std::vector<std::size_t>> gen_idx_, obs_idx_, obs_fault_, shared_idx_;
  std::vector<std::vector<unsigned char>> sig_;
  std::vector<fdi_generator_desc> gens_;
  std::vector<fdi_observer_desc> obs_;
  std::vector<fdi_shared_desc> shared_;
  fdi_design_desc desc_{};
};

std::unique_ptr<CompiledDesign> compile(Design d);

// The Design a description stands for (e.g. a generated C source), for inspection and round
// trips; informational parts that a description does not carry are empty. Throws DesignError
// when fdi_desc_check() rejects it.
Design from_desc(const fdi_design_desc& desc);

// A validated "arr" section together with its flat C description (fdi_arr_desc): what a
// generated C source holds, and what fdi_arr_get_desc() returns.
class CompiledArr {
 public:
  explicit CompiledArr(ArrDesign d);  // validates (DesignError)
  CompiledArr(const CompiledArr&) = delete;  // the description points into this object
  CompiledArr& operator=(const CompiledArr&) = delete;

  const ArrDesign& design() const noexcept { return design_; }
  const fdi_arr_desc& desc() const noexcept { return desc_; }

 private:
  ArrDesign design_;
  std::vector<const char*> signal_ptrs_, layout_ptrs_, row_ptrs_;
  std::vector<fdi_arr_relation_desc> rels_;
  fdi_arr_desc desc_{};
};

// The section a description stands for: equal (operator==) to the ArrDesign it was made from, so
// a unit built on it computes bit for bit what the JSON-loaded section computes. Throws
// DesignError (validate) for an invalid description, e.g. a NULL array the sizes need.
ArrDesign arr_from_desc(const fdi_arr_desc& desc);

}  // namespace fdi::runtime
