// Internal: step 1 of the approximate designs of this layer (approximate_detection.cpp,
// model_matching.cpp): the left nullspace N of the decoupled columns [Gu Gd (Gf,dec); I 0 (0)] of
// the plant's reads and, on the same state matrix, its products with the noise and fault columns,
// [N, Gw~, Gf~] = N [G_dec, Gw, Gf; I, 0, 0] (nullspace_products.h).
#pragma once

#include <vector>

#include "fdi/synthesis/nullspace_products.h"
#include "fdi/synthesis/residual_generator.h"

namespace fdi::detail {

inline NullspaceProducts decoupled_products(const FaultPlant& fp, const std::vector<Index>& decoupled,
                                            const std::vector<Index>& noise, const std::vector<Index>& faults,
                                            double tol) {
  std::vector<Index> cols = decoupled;
  cols.insert(cols.end(), noise.begin(), noise.end());
  cols.insert(cols.end(), faults.begin(), faults.end());
  NullspaceProductsOptions no;
  no.tol = tol;
  return left_nullspace_products(plant_to_reads(fp, cols), static_cast<Index>(decoupled.size()), no);
}

}  // namespace fdi::detail
