#include "fdi/analysis/h2_norm.h"

#include <cmath>
#include <limits>

#include "fdi/analysis/lyapunov.h"
#include "fdi/analysis/minimal_descriptor_realization.h"
#include "fdi/analysis/poles.h"
#include "fdi/analysis/standardize.h"

namespace fdi {

H2Result h2_norm(const StateSpace& sys0) {
  H2Result r;
  if (sys0.is_descriptor() && !is_proper(sys0)) {  // a polynomial part: not square integrable
    r.value = std::numeric_limits<double>::infinity();
    r.status = Status::solved;
    r.message = "improper: a pole at infinity";
    return r;
  }
  const Standardized st = standardize(sys0);
  if (!usable(st.status)) {
    r.status = st.status;
    r.message = st.message;
    r.value = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  const StateSpace& sys = st.system;
  if (!is_stable(sys) || (!sys.is_discrete() && sys.D().size() > 0 && sys.D().cwiseAbs().maxCoeff() > 0)) {
    r.value = std::numeric_limits<double>::infinity();
    r.status = Status::solved;  // the norm exists and is infinite
    r.message = is_stable(sys) ? "feedthrough in continuous time" : "unstable";
    return r;
  }
  // Use the smaller of the two Gramians' outer dimensions.
  const bool ctrb = sys.num_outputs() <= sys.num_inputs();
  const Matrix& A = sys.A();
  const Matrix Q = ctrb ? Matrix(sys.B() * sys.B().transpose()) : Matrix(sys.C().transpose() * sys.C());
  const Matrix At = ctrb ? A : Matrix(A.transpose());
  const LyapunovResult ly = sys.is_discrete() ? lyapunov_discrete(At, Q) : lyapunov_continuous(At, Q);
  if (!usable(ly.status)) {
    r.status = ly.status;
    r.value = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  double v = ctrb ? (sys.C() * ly.X * sys.C().transpose()).trace()
                  : (sys.B().transpose() * ly.X * sys.B()).trace();
  if (sys.is_discrete()) v += sys.D().squaredNorm();
  r.status = ly.status;
  r.value = std::sqrt(std::max(v, 0.0));
  return r;
}

}  // namespace fdi
