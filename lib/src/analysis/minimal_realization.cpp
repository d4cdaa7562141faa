#include "fdi/analysis/minimal_realization.h"

#include <Eigen/QR>
#include <algorithm>

#include "fdi/analysis/minimal_descriptor_realization.h"
#include "fdi/analysis/standardize.h"

namespace fdi {

StateSpace trailing_part(const StateSpace& s, Index k) {
  const Index o = s.order() - k;
  Signals st(s.states().begin() + o, s.states().end());
  const Matrix E = s.is_descriptor() ? Matrix(s.E().bottomRightCorner(k, k))
                                     : Matrix(Matrix::Identity(k, k));
  return s.with_matrices(s.A().bottomRightCorner(k, k), E, s.B().bottomRows(k),
                         s.C().rightCols(k), s.D(), std::move(st));
}

MinimalRealization minimal_realization(const StateSpace& sys, const StaircaseOptions& opt) {
  MinimalRealization r;
  if (sys.is_descriptor() && Eigen::ColPivHouseholderQR<Matrix>(sys.E()).rank() < sys.order()) {
    const MinimalDescriptorRealization m = minimal_descriptor_realization(sys, opt);
    r.uncontrollable = m.uncontrollable_finite + m.uncontrollable_infinite + m.nondynamic;
    r.unobservable = m.unobservable_finite + m.unobservable_infinite;
    r.tol = m.tol;
    r.system = m.system;
    if (m.proper && m.system.is_descriptor()) {
      const Standardized st = standardize(m.system, m.tol);
      if (usable(st.status)) r.system = st.system;
    }
    return r;
  }
  const Staircase c = controllability_staircase(sys, opt);
  r.uncontrollable = sys.order() - c.reduced_order;
  const StateSpace sc = trailing_part(c.system, c.reduced_order);
  StaircaseOptions o2 = opt;
  if (o2.tol <= 0) o2.tol = c.tol;  // the same absolute tolerance in both passes
  const Staircase ob = observability_staircase(sc, o2);
  r.unobservable = sc.order() - ob.reduced_order;
  r.system = trailing_part(ob.system, ob.reduced_order);
  r.tol = std::max(c.tol, ob.tol);
  r.margin = c.margin > 0 && ob.margin > 0 ? std::min(c.margin, ob.margin)
                                           : std::max(c.margin, ob.margin);
  return r;
}

}  // namespace fdi
