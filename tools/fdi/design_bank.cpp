#include "design_bank.h"

#include <cstdio>
#include <ostream>
#include <stdexcept>

namespace fdi::cli {

void check_minimal_bank_options(const std::string& method, bool spec_or_all) {
  for (const auto& item : split_list(method))
    if (item != "nullspace" && item != "zoh" && item != "tustin")
      throw UsageError("--minimal-bank: only with --method nullspace (found '" + item + "')");
  if (!spec_or_all) throw UsageError("--minimal-bank: a bank needs --spec or --all");
}

BankRealization minimal_bank(const std::vector<ResidualGenerator>& gens) {
  std::vector<StateSpace> q;
  for (const auto& g : gens) {
    StateSpace s = g.Q;
    Signals out = s.outputs();
    for (std::size_t k = 0; k < out.size(); ++k)
      out[k].name = out.size() == 1 ? g.name : g.name + "[" + std::to_string(k) + "]";
    s.set_outputs(out);
    q.push_back(std::move(s));
  }
  BankRealization b = bank_realization(q);
  if (b.status != Status::solved) throw NumericalFailure("--minimal-bank: " + b.message);
  return b;
}

void attach_minimal_bank(DesignSpec& spec, const BankRealization& b) {
  if (spec.generators.size() != b.row_first.size())
    throw std::logic_error("attach_minimal_bank: the spec has another number of generators than the bank");
  spec.shared_realizations = {SharedRealizationSpec{"minimal_bank", b.system}};
  for (std::size_t i = 0; i < spec.generators.size(); ++i) {
    spec.generators[i].realization = 0;
    spec.generators[i].row_first = static_cast<std::size_t>(b.row_first[i]);
  }
}

void minimal_bank_json(json& j, const BankRealization& b) {
  j["minimal_bank_order"] = b.order();
  j["generator_orders_sum"] = b.stacked_order;
  json rows = json::array();
  for (std::size_t i = 0; i < b.row_first.size(); ++i) rows.push_back({b.row_first[i], b.row_count[i]});
  j["minimal_bank"] = {{"order", b.order()},
                       {"stacked_order", b.stacked_order},
                       {"rows", rows},
                       {"mismatch", number(b.mismatch)},
                       {"points", b.points},
                       {"controllable_order", b.controllable_order},
                       {"observable_order", b.observable_order},
                       {"tol", number(b.tol)},
                       {"margin", number(b.margin)},
                       {"status", std::string(to_string(b.status))}};
}

void print_minimal_bank(std::ostream& os, const BankRealization& b) {
  char line[320];
  std::snprintf(line, sizeof line,
                "  minimal bank: order %ld (the generators' orders sum to %ld); transfer matrices equal to %.1e "
                "relative at %ld points, %ld controllable and %ld observable states\n",
                static_cast<long>(b.order()), static_cast<long>(b.stacked_order), b.mismatch,
                static_cast<long>(b.points), static_cast<long>(b.controllable_order),
                static_cast<long>(b.observable_order));
  os << line;
}

}  // namespace fdi::cli
