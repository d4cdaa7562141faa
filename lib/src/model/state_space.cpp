#include "fdi/model/state_space.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fdi {
namespace {

std::string dims(const Matrix& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

void check_signals(const Signals& s, Index n, const char* what) {
  if (static_cast<Index>(s.size()) != n)
    throw std::invalid_argument(std::string("StateSpace: ") + what + " has " +
                                std::to_string(s.size()) + " signals, expected " +
                                std::to_string(n));
}

Index find_name(const Signals& s, std::string_view name) {
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s[i].name == name) return static_cast<Index>(i);
  return -1;
}

std::vector<Index> find_group(const Signals& s, std::string_view group) {
  std::vector<Index> idx;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s[i].group == group) idx.push_back(static_cast<Index>(i));
  return idx;
}

std::vector<std::string> names_of(const Signals& s) {
  std::vector<std::string> n;
  n.reserve(s.size());
  for (const auto& x : s) n.push_back(x.name);
  return n;
}

}  // namespace

Signals numbered_signals(std::string_view prefix, Index n, std::string_view group) {
  Signals s;
  s.reserve(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i)
    s.push_back({std::string(prefix) + std::to_string(i + 1), std::string(group), ""});
  return s;
}

StateSpace::StateSpace(Matrix A, Matrix B, Matrix C, Matrix D, double ts)
    : a_(std::move(A)), b_(std::move(B)), c_(std::move(C)), d_(std::move(D)), ts_(ts) {
  e_ = Matrix::Identity(a_.rows(), a_.cols());
  check();
  states_ = numbered_signals("x", order());
  inputs_ = numbered_signals("u", num_inputs());
  outputs_ = numbered_signals("y", num_outputs());
}

StateSpace::StateSpace(Matrix A, Matrix E, Matrix B, Matrix C, Matrix D, double ts)
    : a_(std::move(A)), e_(std::move(E)), b_(std::move(B)), c_(std::move(C)), d_(std::move(D)),
      ts_(ts), descriptor_(true) {
  if (e_.size() == 0 && a_.size() != 0) e_ = Matrix::Identity(a_.rows(), a_.cols());
  check();
  descriptor_ = !(e_.rows() == e_.cols() && e_.isIdentity(0.0));
  states_ = numbered_signals("x", order());
  inputs_ = numbered_signals("u", num_inputs());
  outputs_ = numbered_signals("y", num_outputs());
}

StateSpace StateSpace::gain(Matrix D, double ts) {
  const Index p = D.rows(), m = D.cols();
  return StateSpace(Matrix(0, 0), Matrix(0, m), Matrix(p, 0), std::move(D), ts);
}

void StateSpace::check() const {
  const Index n = a_.rows();
  if (a_.cols() != n) throw std::invalid_argument("StateSpace: A is " + dims(a_) + ", not square");
  if (e_.rows() != n || e_.cols() != n)
    throw std::invalid_argument("StateSpace: E is " + dims(e_) + ", A is " + dims(a_));
  if (b_.rows() != n)
    throw std::invalid_argument("StateSpace: B is " + dims(b_) + ", A is " + dims(a_));
  if (c_.cols() != n)
    throw std::invalid_argument("StateSpace: C is " + dims(c_) + ", A is " + dims(a_));
  if (d_.rows() != c_.rows() || d_.cols() != b_.cols())
    throw std::invalid_argument("StateSpace: D is " + dims(d_) + ", expected " +
                                std::to_string(c_.rows()) + "x" + std::to_string(b_.cols()));
  if (!(ts_ >= 0.0) || !std::isfinite(ts_))
    throw std::invalid_argument("StateSpace: sample time must be finite and >= 0");
}

void StateSpace::set_states(Signals s) {
  check_signals(s, order(), "states");
  states_ = std::move(s);
}
void StateSpace::set_inputs(Signals s) {
  check_signals(s, num_inputs(), "inputs");
  inputs_ = std::move(s);
}
void StateSpace::set_outputs(Signals s) {
  check_signals(s, num_outputs(), "outputs");
  outputs_ = std::move(s);
}
void StateSpace::set_input_group(std::string_view group) {
  for (auto& s : inputs_) s.group = group;
}
void StateSpace::set_output_group(std::string_view group) {
  for (auto& s : outputs_) s.group = group;
}

std::vector<Index> StateSpace::input_indices(std::string_view g) const { return find_group(inputs_, g); }
std::vector<Index> StateSpace::output_indices(std::string_view g) const { return find_group(outputs_, g); }
Index StateSpace::input_index(std::string_view n) const { return find_name(inputs_, n); }
Index StateSpace::output_index(std::string_view n) const { return find_name(outputs_, n); }
Index StateSpace::state_index(std::string_view n) const { return find_name(states_, n); }
std::vector<std::string> StateSpace::input_names() const { return names_of(inputs_); }
std::vector<std::string> StateSpace::output_names() const { return names_of(outputs_); }
std::vector<std::string> StateSpace::state_names() const { return names_of(states_); }

StateSpace StateSpace::subsystem(const std::vector<Index>& outputs,
                                 const std::vector<Index>& inputs) const {
  for (Index i : outputs)
    if (i < 0 || i >= num_outputs()) throw std::invalid_argument("subsystem: output index out of range");
  for (Index j : inputs)
    if (j < 0 || j >= num_inputs()) throw std::invalid_argument("subsystem: input index out of range");
  const Index n = order(), p = static_cast<Index>(outputs.size()), m = static_cast<Index>(inputs.size());
  Matrix B(n, m), C(p, n), D(p, m);
  Signals in, out;
  for (Index j = 0; j < m; ++j) {
    B.col(j) = b_.col(inputs[j]);
    in.push_back(inputs_[inputs[j]]);
  }
  for (Index i = 0; i < p; ++i) {
    C.row(i) = c_.row(outputs[i]);
    out.push_back(outputs_[outputs[i]]);
    for (Index j = 0; j < m; ++j) D(i, j) = d_(outputs[i], inputs[j]);
  }
  StateSpace s = *this;
  s.b_ = std::move(B);
  s.c_ = std::move(C);
  s.d_ = std::move(D);
  s.inputs_ = std::move(in);
  s.outputs_ = std::move(out);
  return s;
}

StateSpace StateSpace::input_group(std::string_view group) const {
  std::vector<Index> all(static_cast<std::size_t>(num_outputs()));
  for (Index i = 0; i < num_outputs(); ++i) all[i] = i;
  return subsystem(all, input_indices(group));
}

StateSpace StateSpace::with_matrices(Matrix A, Matrix E, Matrix B, Matrix C, Matrix D) const {
  if (A.rows() != order())
    throw std::invalid_argument("with_matrices: the order changed; give the new states");
  return with_matrices(std::move(A), std::move(E), std::move(B), std::move(C), std::move(D), states_);
}

StateSpace StateSpace::with_matrices(Matrix A, Matrix E, Matrix B, Matrix C, Matrix D,
                                     Signals states) const {
  StateSpace s(std::move(A), std::move(E), std::move(B), std::move(C), std::move(D), ts_);
  if (s.num_inputs() != num_inputs() || s.num_outputs() != num_outputs())
    throw std::invalid_argument("with_matrices: input or output count changed");
  s.set_states(std::move(states));
  s.inputs_ = inputs_;
  s.outputs_ = outputs_;
  return s;
}

bool same_domain(const StateSpace& a, const StateSpace& b) {
  if (a.is_discrete() != b.is_discrete()) return false;
  if (!a.is_discrete()) return true;
  return std::abs(a.ts() - b.ts()) <= 1e-12 * std::max(a.ts(), b.ts());
}

}  // namespace fdi
