// fdi design --minimal-bank (CONTRACTS.md section 9): the global minimal realization of the bank
// the command designed (fdi/synthesis/bank_realization.h: the generators stacked as one system,
// reduced by the orthogonal minimal realization, certified), its order reported with the sum of
// the generators' orders, in text and in --json, and written to the design file as its one
// shared realization (docs/design_file.md, "shared_realizations"): the runtime then steps one
// system of that order for the whole bank, each generator being its rows.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "cli.h"
#include "fdi/export/design_file.h"
#include "fdi/synthesis/bank_realization.h"
#include "fdi/synthesis/residual_generator.h"

namespace fdi::cli {

// --minimal-bank against the other options: a bank of exact nullspace generators (--spec or
// --all), UsageError naming the option otherwise.
void check_minimal_bank_options(const std::string& method, bool spec_or_all);

// The bank's global minimal realization; NumericalFailure (exit 1) when it is not certified.
BankRealization minimal_bank(const std::vector<ResidualGenerator>& gens);

// The spec's generators (those of the bank, in order) as rows of the one shared realization.
void attach_minimal_bank(DesignSpec& spec, const BankRealization& b);

// --json: "minimal_bank_order", "generator_orders_sum" and "minimal_bank" (the certificate).
void minimal_bank_json(json& j, const BankRealization& b);
// The text report's line.
void print_minimal_bank(std::ostream& os, const BankRealization& b);

}  // namespace fdi::cli
