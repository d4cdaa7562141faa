// Transfer-function entries of a model file ([transfer], CONTRACTS.md section 9) and their exact
// realization as one descriptor system.
//
// An entry is an expression (expression.h) of the model's parameters and of the frequency
// variable (s in continuous time, z in discrete time). At a parameter point its postfix program
// is run over real polynomial fractions instead of numbers: the variable is s/1, a parameter or a
// constant c/1; + - * / act on fractions and ^ raises a fraction to an integer power (negative:
// of the inverse). Functions and comparisons take arguments free of the variable only. The
// fraction is not reduced: common factors stay, the minimal realization removes them
// (fdi/analysis/minimal_descriptor_realization.h). A leading coefficient of a sum or difference
// that is not above the rounding error of its terms, |c| <= 4 eps (|a| + |b|), is zero (so
// s/(s+1) - 1 + 1/(s+1) is exactly proper).
//
// Realization of the matrix G(lambda), entry by entry (exact, not minimal): with the monic
// denominator d of degree n and the polynomial division num = q d + r (deg r < n),
//   r/d   controller form (n states, E = I):  A = companion(d), B = e_n, C = [r_0 .. r_{n-1}];
//   q_0   into D;
//   q(l) - q_0 = q_1 l + .. + q_k l^k  a nilpotent block of k + 1 states:
//         E = N (ones on the superdiagonal), A = I, B = e_{k+1}, C = -[q_k .. q_1 0],
//         since (l N - I)^-1 = -(I + l N + .. + l^k N^k).
// The blocks are stacked block-diagonally (entry (i, j): its B in column j, its C in row i), so
// the system is exactly G; E = I when every entry is proper. Cost: the sum of the entries'
// degrees in states; a companion form is adequate for the low degrees of literature models.
#pragma once

#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "fdi/core/types.h"
#include "fdi/model/expression.h"

namespace fdi {

// A real polynomial, coefficients in ascending powers (c[0] + c[1] l + ...); {} is 0.
using Polynomial = std::vector<double>;

struct RationalFunction {
  Polynomial num{0.0}, den{1.0};
};

// A problem of one entry at a point: what() names it ("s inside sqrt", "division by zero").
class TransferError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Documented limits (docs/limits.md), so that a short entry cannot make a huge system: the
// realization has as many states as the entries' degrees and the cost of the analyses grows about
// as the fourth power of that order (measured on `fdi analyze` of one improper entry: order 64
// 0.12 s, 128 1.3 s, 192 5.8 s; 640 > 100 s).
struct TransferLimits {
  // The degree of a numerator or denominator of one entry, checked at each product as the
  // polynomials grow (so s^64*s^64*... stops at the first product above it). 64 is the largest
  // integer exponent of the variable an entry accepts, far above literature models (<= 10).
  static constexpr int max_degree = 64;
  // The order (number of states) of the exact realization of all entries, the sum below, checked
  // before it is built: 128 keeps `fdi analyze` near 1.3 s (the measurement above).
  static constexpr int max_realization_order = 128;
};

// The number of states realize_transfer gives entry `g`, at most: the degree n of its denominator, plus
// k + 1 for a polynomial part of degree k >= 1 (0 for the zero entry).
std::size_t realization_order(const RationalFunction& g);

// The value of `e` at `values` as a fraction: `variable` is the slot of the frequency variable
// (the other slots are parameters, values[slot]). Throws TransferError when the variable enters
// a function, a comparison or a non-integer power, on a division by the zero polynomial, on a
// power above 64, on a degree above TransferLimits::max_degree, or when a coefficient is not
// finite.
RationalFunction evaluate_rational(const Expression& e, std::span<const double> values,
                                   std::size_t variable);

// G(l) = num(l) / den(l) at a complex point (for the certificate tests and printing).
Complex evaluate_at(const RationalFunction& g, Complex l);

// The exact realization above of the rows x cols matrix `entries` (column-major: entry (i, j) at
// j * rows + i). ts as in StateSpace (0: continuous). States are named x1.. (group "x"); input and
// output signals are left to the caller. Throws TransferError when the order (the sum of
// realization_order) is above TransferLimits::max_realization_order.
struct ExactRealization {
  Matrix A, E, B, C, D;
  bool proper = true;  // no entry has a polynomial part: E = I
};
ExactRealization realize_transfer(const std::vector<RationalFunction>& entries, Index rows,
                                  Index cols);

}  // namespace fdi
