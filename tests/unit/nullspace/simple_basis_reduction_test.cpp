// simple_basis on a basis realization that is observable as a descriptor pencil but whose
// standard form (E^-1 of an ill-conditioned E) has modes unobservable at the rank tolerance: the
// basis is reduced to its observable part and both methods finish, where they refused it
// before ("the basis realization is not observable"). The system is a fault column R_j of the
// signature search (achievable_signatures.h) at a depth-3 node of a 20-zone thermal network
// (bench/selection/generate_problem --zones 20 --faults 16 --actuators 6 --disturbances 6
// --uncertain 10 --seed 3: the column of the fourth fault at the depth-2 node of signature
// 0101111111111111), printed with 17 digits. Its 10 poles cluster at -1 (the parents' default poles, a nearly defective
// multiple eigenvalue), its left nullspace has one row of degree 5 and an E with singular value
// 7e-4. The staircase drops 3 of the 5 states of that degree-5 row, so the reduced basis may be an
// approximation: certified by the definition, its annihilation N G at random points (relative),
// computed here, decides the status it must carry; it is stable, has full row rank, and its order
// accounts for every state.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cstdio>
#include <numeric>
#include <string>

#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/poles.h"
#include "fdi/core/tolerance.h"
#include "fdi/nullspace/left_nullspace.h"
#include "fdi/nullspace/simple_basis.h"
#include "nullspace_cases.h"

namespace fdi {
namespace {

Matrix from_rows(Index r, Index c, std::initializer_list<double> v) {
  Matrix m(r, c);
  auto it = v.begin();
  for (Index i = 0; i < r; ++i)
    for (Index j = 0; j < c; ++j) m(i, j) = *it++;
  return m;
}

StateSpace thermal_fault_column() {
  const Matrix A = from_rows(10, 10, {
      -0.82911829579448781, -0.49895011813296208, -0.084067535381021075, 0.76448907942911726, 0.019773677387398769, -0.022108018467356605, 0.0021955393701315468, 0.058985588051709649, 0.0087799643028479146, 0.0087696219560634836,
      0.11374421582800465, -1.4221335988558932, -0.076832479736171133, 0.46081350118007713, 0.046059540843769398, -0.014123007251295436, -0.015482582286284137, 0.021108346844098486, -0.01337347186377442, 0.010749637953755119,
      0.0099583636893822783, 1.1665133721742569, -0.61902824896810582, 0.043189601159105168, -0.43972658593264768, -0.035639342209827937, 0.036201565809302852, -0.02631804686683531, 0.019985995300160979, -0.013961432700526953,
      -0.3506864020211537, 0.033125220543733125, -0.11973283489152864, -1.0744152652338754, 0.2063725685401685, -0.012920435100567312, -0.018940147723736436, -0.05494137090673834, -0.03793384847392986, 0.004662391375124756,
      0, 0, 0.017271999872329573, 1.1268963242162477, -1.0887159467912817, -0.065287668342131788, 0.015278079329411807, 0.032683311900491431, 0.00064961074185999022, 0.0070256766851281675,
      0, 0, 0.19473655367793091, -0.099949150790571234, -0.073299703489509122, -1.0762210277913953, -0.28593141141418121, -0.15753374387358521, -0.27676284843488347, 0.10004324556943041,
      0, 0, 0, 0, -0.025721247787530713, 0.29802940294318431, -0.99427232080621397, 2.1676520363659582, 0.80822581247092662, 0.061511373015888264,
      0, 0, 0, 0, 0.049801609894102178, 0.15392450439597699, 0.11199833393061118, -0.15917652088946116, 0.39581340310460383, -0.018153326907316886,
      0, 0, 0, 0, 0, 0, -0.49433901862114449, -1.3644361706465007, -1.9749057406686199, -0.0049902486482808553,
      0, 0, 0, 0, 0, 0, -0.58164551377722407, 1.1596307744014018, -0.015208770058557031, -0.76201303419985156});
  const Matrix B = from_rows(10, 1, {
      0.0098992399318511559,
      0.13610000254210569,
      -0.29215533468226651,
      0.4576596507083196,
      0.52284496340273456,
      -0.098635195373980689,
      -0.012182531319046119,
      0.0050072575820208076,
      -8.2089910159597029e-05,
      0.0014759198349269943});
  const Matrix C = from_rows(2, 10, {
      0, 0, 0, 0, 0, 0, 0, 0, 0.11957580818438583, -0.003996646636428694,
      0, 0, 0, 0, 0, 0, 0, 0, -0.0023487762117403903, -0.20346861875966282});
  const Matrix D = from_rows(2, 1, {
      0,
      0});
  return StateSpace(A, B, C, D);
}

class SimpleBasisReduction : public ::testing::TestWithParam<SimpleBasisMethod> {};

TEST_P(SimpleBasisReduction, AnIllConditionedDescriptorBasisIsReducedNotRefused) {
  const StateSpace g = thermal_fault_column();
  const LeftNullspace ln = left_nullspace(g);
  ASSERT_EQ(ln.basis.num_outputs(), 1);
  ASSERT_EQ(ln.degrees, std::vector<Index>{5});
  const Vector se = Eigen::JacobiSVD<Matrix>(ln.basis.E()).singularValues();
  EXPECT_LT(se(se.size() - 1), 1e-3);  // the case: E^-1 scales the standard form by > 1e3

  const SimpleBasis sb = simple_basis(ln.basis, PoleSpec{}, 0.0, GetParam());
  ASSERT_TRUE(usable(sb.status)) << sb.message;
  EXPECT_GT(sb.removed_unobservable, 0);
  EXPECT_EQ(std::accumulate(sb.orders.begin(), sb.orders.end(), Index{0}) + sb.removed_unobservable,
            ln.basis.order());
  EXPECT_EQ(sb.basis.order(), std::accumulate(sb.orders.begin(), sb.orders.end(), Index{0}));
  // The status the annihilation implies, computed here independently of simple_basis (other
  // points, ||N G|| / (||N|| ||G||)): above the rounding level tol::simple_basis_reduction the
  // reduced basis is an approximation and must say so (solved_inaccurate, message naming the
  // removed states and the residual); at it, the reduction cost nothing.
  test::Rng rng(24);
  const double before = test::annihilation(ln.basis, g, rng);
  const double after = test::annihilation(sb.basis, g, rng);
  EXPECT_LT(before, tol::simple_basis_reduction);  // the descriptor basis is exact
  EXPECT_GT(sb.reduction_residual, 0.0);
  if (after > 10 * tol::simple_basis_reduction) {
    EXPECT_EQ(sb.status, Status::solved_inaccurate) << "annihilation " << after << ", " << sb.message;
    EXPECT_GT(sb.reduction_residual, tol::simple_basis_reduction);
    EXPECT_NE(sb.message.find(std::to_string(sb.removed_unobservable) + " modes"), std::string::npos) << sb.message;
    EXPECT_NE(sb.message.find("approximation"), std::string::npos) << sb.message;
  } else if (after < 0.1 * tol::simple_basis_reduction) {
    EXPECT_LE(sb.reduction_residual, tol::simple_basis_reduction) << "annihilation " << after;
    EXPECT_EQ(sb.message.find("approximation"), std::string::npos) << sb.message;
  }
  std::printf("removed %d states, annihilation %.3g (descriptor basis %.3g), reduction_residual %.3g, %s\n",
              static_cast<int>(sb.removed_unobservable), after, before, sb.reduction_residual, sb.message.c_str());
  for (const Complex& z : poles(sb.basis).finite) EXPECT_LT(z.real(), 0.0);
  EXPECT_GT(FrequencyResponse(sb.basis).at(Complex(0.3, 1.7)).norm(), 0.5);  // D = [1 ...]: full row rank
}

INSTANTIATE_TEST_SUITE_P(Methods, SimpleBasisReduction,
                         ::testing::Values(SimpleBasisMethod::automatic, SimpleBasisMethod::chains,
                                           SimpleBasisMethod::deflation));

}  // namespace
}  // namespace fdi
