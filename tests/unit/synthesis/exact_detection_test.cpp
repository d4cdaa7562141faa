// Exact residual synthesis and achievable signatures: certificates that do not use the
// synthesis code (decoupling at random points, stability, the structure of Q [Gf; 0] at random
// points, an independent generic-rank computation of the achievable signatures), known least
// orders from a system built with known row degrees, and the vehicle of Ho & Ossmann 2014 (67 signatures).
#include "fdi/synthesis/exact_detection.h"

#include <gtest/gtest.h>

#include <numeric>
#include <set>

#include "fdi/analysis/frequency_response.h"
#include "fdi/analysis/minimal_realization.h"
#include "fdi/analysis/poles.h"
#include "fdi/core/tolerance.h"
#include "fdi/model/model_file.h"
#include "fdi/synthesis/achievable_signatures.h"
#include "fdi/synthesis/isolation_bank.h"
#include "matrix_compare.h"
#include "random_systems.h"

namespace fdi {
namespace {

FaultPlant vehicle() {
  return fault_plant(Model::load(std::string(FDI_SOURCE_DIR "/designs/vehicle/model.toml")).evaluate());
}

// The 67 signatures of the vehicle (column order f_deltaF f_deltaR f_TML
// f_TMR f_DB f_beta f_r f_ay f_axbar), which reproduce the paper's count of 67.
const char* const kVehicle67 =
    "111111111 111111101 111111011 111111001 111110111 111110101 111110011 111101110 "
    "111101100 111101010 111101000 111100110 111100100 111100010 111011111 111011101 "
    "111011011 111011001 111010111 111010101 111010011 110111111 110111101 110111011 "
    "110111001 110110111 110110101 110110011 110001110 110001100 110001010 110000110 "
    "101111111 101111101 101111011 101110111 101101110 101101100 101101010 101100110 "
    "101011111 101011101 101011011 101010111 100111111 100111101 100111011 100110111 "
    "011111111 011111101 011111011 011110111 011101110 011101100 011101010 011100110 "
    "011011111 011011101 011011011 011010111 010111111 010111101 010111011 010110111 "
    "001111111 001110001 000001110";

std::set<std::string> parse_list(const std::string& s) {
  std::set<std::string> out;
  std::string cur;
  for (char c : s + " ") {
    if (c == '0' || c == '1') cur += c;
    else if (!cur.empty()) { out.insert(cur); cur.clear(); }
  }
  return out;
}

std::string bits(const std::vector<int>& v) {
  std::string s;
  for (int b : v) s += b ? '1' : '0';
  return s;
}

// Independent generic-rank check: at a random point s0, the signature of
// "decouple the faults outside S" is the set of faults j with N(s0) Gf_j(s0) != 0, N(s0) a basis
// of the left nullspace of the evaluated [Gu Gf_out; I 0] (an SVD of a constant complex matrix).
std::string generic_signature(const FaultPlant& fp, const std::vector<int>& decouple_mask, Complex s0) {
  std::vector<Index> dec = fp.plant.input_indices("u");
  const std::vector<Index> f = fp.plant.input_indices("f");
  for (std::size_t j = 0; j < f.size(); ++j)
    if (decouple_mask[j]) dec.push_back(f[j]);
  const CMatrix G1 = FrequencyResponse(plant_to_reads(fp, dec)).at(s0);
  const CMatrix Gf = FrequencyResponse(plant_to_reads(fp, f)).at(s0);
  Eigen::JacobiSVD<CMatrix> svd(G1, Eigen::ComputeFullU);
  const Vector& sv = svd.singularValues();
  Index r = 0;
  while (r < sv.size() && sv(r) > 1e-10 * sv(0)) ++r;
  const CMatrix N = svd.matrixU().rightCols(G1.rows() - r).adjoint();
  std::string sig;
  for (Index j = 0; j < Gf.cols(); ++j)
    sig += (N.rows() > 0 && (N * Gf.col(j)).norm() > 1e-8 * Gf.col(j).norm()) ? '1' : '0';
  return sig;
}

TEST(AchievableSignatures, VehicleHasThe67OfThePaper) {
  const FaultPlant fp = vehicle();
  const AchievableSignatures s = achievable_signatures(fp);
  std::set<std::string> got;
  for (const auto& v : s.signatures) got.insert(bits(v));
  EXPECT_EQ(got.size(), s.signatures.size()) << "duplicates";
  EXPECT_EQ(got, parse_list(kVehicle67));
  EXPECT_EQ(s.signatures.size(), 67u);
  // Each one is confirmed by the independent generic-rank computation.
  for (const auto& v : s.signatures) {
    std::vector<int> dec(v.size());
    for (std::size_t j = 0; j < v.size(); ++j) dec[j] = 1 - v[j];
    EXPECT_EQ(generic_signature(fp, dec, Complex(0.31, 1.7)), bits(v));
  }
}

TEST(ExactDetection, VehicleGeneratorsAreExactStableAndHaveTheSignature) {
  const FaultPlant fp = vehicle();
  const AchievableSignatures s = achievable_signatures(fp);
  const StateSpace G1 = plant_to_reads(fp, fp.plant.input_indices("u"));
  const StateSpace Gf = plant_to_reads(fp, fp.plant.input_indices("f"));
  int n = 0;
  for (const auto& sig : s.signatures) {
    DetectionOptions o;
    for (std::size_t j = 0; j < sig.size(); ++j) (sig[j] ? o.detect : o.decouple).push_back(fp.faults[j]);
    o.strong = false;
    const DetectionResult r = exact_fault_detection(fp, o);
    ASSERT_EQ(r.status, Status::solved) << bits(sig) << ": " << r.message;
    const ResidualGenerator& g = r.generator;
    SCOPED_TRACE(bits(sig));
    // (i) decoupling of u, independently of the synthesis: Q(s) G1(s) at random points.
    test::Rng rng(static_cast<std::uint64_t>(++n));
    for (const Complex& pt : test::test_points(rng, 4)) {
      const CMatrix q = FrequencyResponse(g.Q).at(pt), G = FrequencyResponse(G1).at(pt);
      EXPECT_LT((q * G).norm(), 1e-11 * q.norm() * G.norm());
      // (ii) the structure: Q Gf nonzero exactly on the signature.
      const CMatrix F = FrequencyResponse(Gf).at(pt);
      const CMatrix R = q * F;
      for (Index j = 0; j < R.cols(); ++j) {
        const double rel = R.col(j).norm() / (q.norm() * F.col(j).norm());
        if (sig[static_cast<std::size_t>(j)]) EXPECT_GT(rel, 1e-6) << "fault " << j;
        else EXPECT_LT(rel, 1e-11) << "fault " << j;
      }
    }
    EXPECT_TRUE(is_stable(g.Q));
    EXPECT_EQ(g.signature, sig);
    EXPECT_EQ(g.order(), r.least_order);
    EXPECT_LE(g.order(), 2);  // the plant has two states
  }
}

TEST(ExactDetection, LeastOrderOfABasisWithKnownRowDegrees) {
  // y = [I; H] v + faults: rows h_1 (degree 1) and h_2 (degree 3) of H; fault f1 enters only the
  // output of row 2's equation, f2 only row 1's. Detecting f2 alone needs order 1, f1 order 3,
  // both together order 3 (the combination of a degree-1 and a degree-3 row).
  test::Rng rng(8);
  const Index m = 1;
  Matrix A = Matrix::Zero(4, 4), B = Matrix::Zero(4, m), C = Matrix::Zero(3, 4), D = Matrix::Zero(3, m);
  A.block(0, 0, 1, 1) = test::chain_block(rng, 1, -0.5, -0.4);
  A.block(1, 1, 3, 3) = test::chain_block(rng, 3, -0.9, -0.6);
  B(0, 0) = 1.0;
  B(1, 0) = 1.0;
  C(1, 0) = 1.0;
  C(2, 3) = 1.0;
  D(0, 0) = 1.0;  // y1 = v (measured input image)
  Matrix Bf = Matrix::Zero(4, 2), Df = Matrix::Zero(3, 2);
  Df(2, 0) = 1.0;  // f1 on y3 (row of h_2)
  Df(1, 1) = 1.0;  // f2 on y2 (row of h_1)
  Matrix Bt(4, 3), Dt(3, 3);
  Bt << B, Bf;
  Dt << D, Df;
  StateSpace P(A, Bt, C, Dt);
  P.set_inputs({{"v", "d", ""}, {"f1", "f", ""}, {"f2", "f", ""}});
  const FaultPlant fp = fault_plant(P);
  DetectionOptions o;
  o.detect = {"f2"};
  EXPECT_EQ(exact_fault_detection(fp, o).least_order, 1);
  o.detect = {"f1"};
  EXPECT_EQ(exact_fault_detection(fp, o).least_order, 3);
  o.detect = {"f1", "f2"};
  const DetectionResult both = exact_fault_detection(fp, o);
  EXPECT_EQ(both.least_order, 3);
  EXPECT_EQ(both.generator.order(), 3);
  EXPECT_EQ(both.generator.signature, (std::vector<int>{1, 1}));
}

// The plant of LeastOrderOfABasisWithKnownRowDegrees: a nullspace basis with rows of degrees 1 and 3.
FaultPlant known_degrees_plant() {
  test::Rng rng(8);
  Matrix A = Matrix::Zero(4, 4), C = Matrix::Zero(3, 4);
  A.block(0, 0, 1, 1) = test::chain_block(rng, 1, -0.5, -0.4);
  A.block(1, 1, 3, 3) = test::chain_block(rng, 3, -0.9, -0.6);
  C(1, 0) = 1.0;
  C(2, 3) = 1.0;
  Matrix Bt = Matrix::Zero(4, 3), Dt = Matrix::Zero(3, 3);
  Bt(0, 0) = 1.0;
  Bt(1, 0) = 1.0;
  Dt(0, 0) = 1.0;
  Dt(2, 1) = 1.0;  // f1 on the row of degree 3
  Dt(1, 2) = 1.0;  // f2 on the row of degree 1
  StateSpace P(A, Bt, C, Dt);
  P.set_inputs({{"v", "d", ""}, {"f1", "f", ""}, {"f2", "f", ""}});
  return fault_plant(P);
}

TEST(ExactDetection, HDesignCombinesTheBasisRowsByAscendingDegree) {
  // efdsyn's HDesign: the columns of H weigh the basis rows of degrees 1 and 3, in that order.
  // H = [1 0]: the row of degree 1 alone (order 1, f2 only); [0 1]: the row of degree 3 (order 3,
  // f1 only); a 2 x 2 H: both residuals. The H a default design reports designs it again.
  const FaultPlant fp = known_degrees_plant();
  DetectionOptions o;
  o.detect = {"f2"};
  o.hdesign = Matrix{{1.0, 0.0}};
  const DetectionResult r1 = exact_fault_detection(fp, o);
  ASSERT_TRUE(usable(r1.status)) << r1.message;
  EXPECT_EQ(r1.generator.order(), 1);
  EXPECT_EQ(r1.generator.signature, (std::vector<int>{0, 1}));
  EXPECT_LT(r1.generator.decoupling_residual, 1e-8);
  o.detect = {"f1"};
  o.hdesign = Matrix{{0.0, 1.0}};
  const DetectionResult r3 = exact_fault_detection(fp, o);
  ASSERT_TRUE(usable(r3.status)) << r3.message;
  EXPECT_EQ(r3.generator.order(), 3);
  EXPECT_EQ(r3.generator.signature, (std::vector<int>{1, 0}));
  o.detect = {"f1", "f2"};
  o.hdesign = Matrix{{1.0, 0.5}, {0.0, 1.0}};
  const DetectionResult both = exact_fault_detection(fp, o);
  ASSERT_TRUE(usable(both.status)) << both.message;
  EXPECT_EQ(both.generator.Q.num_outputs(), 2);
  EXPECT_EQ(both.generator.order(), 4);  // the whole basis: 1 + 3
  o.hdesign = Matrix{{1.0, 0.0, 0.0}};
  EXPECT_THROW(exact_fault_detection(fp, o), std::invalid_argument);
  // Round trip: the default least-order design's H gives the same Q.
  DetectionOptions d;
  d.detect = {"f1", "f2"};
  const DetectionResult first = exact_fault_detection(fp, d);
  ASSERT_TRUE(usable(first.status)) << first.message;
  ASSERT_EQ(first.hdesign.rows(), 1);
  ASSERT_EQ(first.hdesign.cols(), 2);
  d.hdesign = first.hdesign;
  const DetectionResult again = exact_fault_detection(fp, d);
  ASSERT_TRUE(usable(again.status)) << again.message;
  for (const Complex s : {Complex(0.0, 0.4), Complex(1.0, 2.0), Complex(0.0, 7.0)}) {
    const CMatrix q1 = frequency_response(first.generator.Q, s), q2 = frequency_response(again.generator.Q, s);
    EXPECT_LE((q1 - q2).norm(), 1e-9 * q1.norm());
  }
}

TEST(ExactDetection, RankToleranceDecidesAWeakCoupling) {
  // d reaches y2 through 1e-7 (plant scale 2): the default rule sees it (nullspace dimension 1),
  // max(atol, rtol * 2) = 2e-6 treats it as zero (dimension 2, then f2 is detectable).
  Matrix A{{-1.0, 0.0}, {0.0, -2.0}}, C{{1.0, 0.0}, {1.0, 1e-7}};
  Matrix B{{1.0, 0.0, 0.0, 0.0}, {0.0, 1.0, 0.0, 0.0}}, D{{0.0, 0.0, 1.0, 0.0}, {0.0, 0.0, 0.0, 1.0}};
  StateSpace P(A, B, C, D);
  P.set_inputs({{"u", "u", ""}, {"d", "d", ""}, {"f1", "f", ""}, {"f2", "f", ""}});
  const FaultPlant fp = fault_plant(P);
  DetectionOptions o;
  o.detect = {"f1"};
  EXPECT_EQ(exact_fault_detection(fp, o).basis_degrees.size(), 1u);
  o.rtol = 1e-6;
  EXPECT_EQ(exact_fault_detection(fp, o).basis_degrees.size(), 2u);
  o.rtol = 1e-9;
  EXPECT_EQ(exact_fault_detection(fp, o).basis_degrees.size(), 1u);
  o.rtol = 0.0;
  o.tol = 1e-6;  // atol alone
  EXPECT_EQ(exact_fault_detection(fp, o).basis_degrees.size(), 2u);
  o.detect = {"f1", "f2"};
  o.tol = 0.0;
  EXPECT_EQ(exact_fault_detection(fp, o).status, Status::no_solution);
  o.rtol = 1e-6;
  EXPECT_TRUE(usable(exact_fault_detection(fp, o).status));
  EXPECT_DOUBLE_EQ(tol::user_rank_tolerance(1e-3, 1e-6, 2.0), 1e-3);
  EXPECT_DOUBLE_EQ(tol::user_rank_tolerance(0.0, 1e-6, 2.0), 2e-6);
  EXPECT_EQ(tol::user_rank_tolerance(0.0, 0.0, 2.0), 0.0);
}

TEST(ExactDetection, NoSolutionWhenAFaultIsNotDetectable) {
  // f_DB and f_axbar enter through parallel columns: decoupling one decouples the other.
  const FaultPlant fp = vehicle();
  DetectionOptions o;
  o.detect = {"f_DB"};
  o.decouple = {"f_axbar"};
  const DetectionResult r = exact_fault_detection(fp, o);
  EXPECT_EQ(r.status, Status::no_solution);
  EXPECT_EQ(r.undetectable, std::vector<std::string>{"f_DB"});
  EXPECT_NE(r.message.find("f_DB"), std::string::npos);
}

TEST(ExactDetection, PolesAreThoseAsked) {
  const FaultPlant fp = vehicle();
  DetectionOptions o;
  o.detect = {"f_r"};
  o.decouple = {"f_deltaF", "f_deltaR", "f_TML", "f_TMR", "f_DB", "f_axbar"};
  o.poles.poles = {Complex(-3.0, 0.0), Complex(-5.0, 0.0)};
  const DetectionResult r = exact_fault_detection(fp, o);
  ASSERT_EQ(r.status, Status::solved) << r.message;
  const CVector p = poles(r.generator.Q).finite;
  ASSERT_EQ(p.size(), r.generator.order());
  for (Index i = 0; i < p.size(); ++i) EXPECT_TRUE(std::abs(p(i) + 3.0) < 1e-8 || std::abs(p(i) + 5.0) < 1e-8) << p(i);
}

TEST(IsolationBank, OneGeneratorPerRow) {
  const FaultPlant fp = vehicle();
  // The kinematic residual a_y - v (beta' + r) sees f_beta only through a derivative (no DC
  // gain): design for weak detectability.
  const std::vector<std::vector<int>> S = {{0, 0, 0, 0, 0, 1, 1, 1, 0}, {1, 1, 0, 0, 0, 1, 1, 1, 0}};
  DetectionOptions weak;
  weak.strong = false;
  const IsolationBank b = isolation_bank(fp, S, weak);
  ASSERT_EQ(b.generators.size(), 2u);
  for (std::size_t i = 0; i < S.size(); ++i) {
    ASSERT_TRUE(usable(b.generators[i].status)) << b.generators[i].message;
    EXPECT_EQ(b.generators[i].generator.signature, S[i]);
  }
}

// Touati et al. (bond-graph detectability and isolability, 2012): with the tyre torque phi known (a control input), the three ARRs of
// the wheel drive have the signatures r1: {U, i, omega_e}, r2: {i, omega_e, omega_s},
// r3: {omega_e, omega_s} over the faults [f_U, f_i, f_omega_e, f_omega_s]; each
// must be among the achievable signatures.
TEST(AchievableSignatures, WheelDriveContainsThePublishedArrSignatures) {
  StateSpace p = Model::load(std::string(FDI_SOURCE_DIR "/designs/wheel_drive/model.toml")).evaluate();
  Signals in = p.inputs();
  for (auto& s : in)
    if (s.name == "phi") s.group = "u";
  p.set_inputs(in);
  const AchievableSignatures s = achievable_signatures(fault_plant(p));
  std::set<std::string> got;
  for (const auto& v : s.signatures) got.insert(bits(v));
  for (const char* arr : {"1110", "0111", "0011"}) EXPECT_TRUE(got.count(arr)) << arr;
}

}  // namespace
}  // namespace fdi
